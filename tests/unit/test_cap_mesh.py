"""The spherical-cap cell mesh (geometry.cell_height): geometry, volume, element shape."""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config
from confiner._errors import ConfigError
from confiner.fem import Region
from confiner.fem._quad9 import edge_shape_functions, gauss_legendre_1d
from confiner.mesh import (
    CELL_SHAPES,
    MESH_PRESETS,
    cap_radius,
    cap_volume,
    cell_shape_for,
    contact_angle,
    spherical_cap,
)
from confiner.model import config_mesh

HEIGHTS = (0.2, 0.3, 0.4)


def _volume(points, cells, kinematics: str) -> float:
    """The mesh's reference volume (axisymmetric, 2 pi r dA) or area (plane strain)."""
    region = Region(points, cells)
    r = np.einsum("eaI,qa->eqI", region.reference, region.N)[..., 0]
    factor = 2 * np.pi * r if kinematics == "axisymmetric" else 1.0
    return float(np.sum(region.det * region.weights * factor))


def _enclosed(points, surface, kinematics: str) -> float:
    """Volume (area) under the quadratic surface edges: int pi r^2 dz (int r dz).

    The integrand is a polynomial of degree <= 5 along an edge: 4 Gauss points are exact.
    """
    edges = np.column_stack([surface[:-2:2], surface[1:-1:2], surface[2::2]])
    s, w = gauss_legendre_1d(4)
    N, dN = edge_shape_functions(s)
    x = np.einsum("gk,mki->mgi", N, points[edges])
    dz = np.einsum("gk,mk->mg", dN, points[edges][..., 1])
    r = x[..., 0]
    integrand = np.pi * r**2 if kinematics == "axisymmetric" else r
    return float(np.sum(integrand * dz * w))


def _corner_angles(points, cells):
    p = points[cells[:, :4]]
    out = []
    for k in range(4):
        a, b = p[:, (k - 1) % 4] - p[:, k], p[:, (k + 1) % 4] - p[:, k]
        cos = np.sum(a * b, 1) / np.linalg.norm(a, axis=1) / np.linalg.norm(b, axis=1)
        out.append(np.degrees(np.arccos(cos)))
    return np.array(out).T


@pytest.mark.parametrize("preset", ["coarse", "default", "fine"])
def test_cap_of_half_height_is_the_hemisphere(preset):
    spec = MESH_PRESETS[preset]
    hemi = CELL_SHAPES["attached_hemisphere"](spec)
    cap = spherical_cap(spec, 0.5)
    # Same blocks through other formulas (the cap's arc angles): equal to round-off.
    assert np.abs(cap.points - hemi.points).max() < 1e-15
    for name in ("cells", "surface", "base", "axis"):
        assert np.array_equal(getattr(cap, name), getattr(hemi, name)), name
    assert cap.top == hemi.top == 0.5


def test_cap_closed_forms():
    assert cap_radius(0.5) == 0.5 and cap_radius(0.25) == pytest.approx(0.625, abs=1e-15)
    assert contact_angle(0.5) == pytest.approx(np.pi / 2, abs=1e-15)
    # tan(theta / 2) = h0 / a
    assert np.tan(contact_angle(0.3) / 2) == pytest.approx(0.6, abs=1e-15)
    # The plane-strain half segment against the integral of its chord height.
    h = 0.3
    R = cap_radius(h)
    r = np.linspace(0.0, 0.5, 200001)
    z = np.sqrt(R**2 - r**2) - (R - h)
    trapezoid = float(np.sum(0.5 * (z[1:] + z[:-1]) * np.diff(r)))
    assert cap_volume(h, "plane_strain") == pytest.approx(trapezoid, rel=1e-9)


@pytest.mark.parametrize("height", HEIGHTS)
def test_cap_boundaries(height):
    cap = spherical_cap(MESH_PRESETS["coarse"], height)
    p = cap.points
    R = cap_radius(height)
    surf = p[cap.surface]
    assert np.abs(np.hypot(surf[:, 0], surf[:, 1] - (height - R)) - R).max() < 1e-14
    assert surf[0] == pytest.approx([0.5, 0.0], abs=1e-15)
    assert surf[-1] == pytest.approx([0.0, height], abs=1e-15)
    assert np.all(np.diff(surf[:, 0]) < 0) and np.all(np.diff(surf[:, 1]) > 0)
    base = p[cap.base]
    assert np.all(base[:, 1] == 0.0) and np.all(np.diff(base[:, 0]) > 0)
    assert base[0, 0] == 0.0 and base[-1, 0] == 0.5
    assert np.all(p[cap.axis, 0] == 0.0) and np.all(np.diff(p[cap.axis, 1]) > 0)
    # Same counts as the hemisphere's lists: the same O-grid.
    hemi = CELL_SHAPES["attached_hemisphere"](MESH_PRESETS["coarse"])
    assert [len(cap.surface), len(cap.base), len(cap.axis), len(cap.cells)] == [
        len(hemi.surface), len(hemi.base), len(hemi.axis), len(hemi.cells)
    ]  # fmt: skip


@pytest.mark.parametrize("kinematics", ["axisymmetric", "plane_strain"])
@pytest.mark.parametrize("height", HEIGHTS)
def test_cap_volume_converges_at_rate_four(height, kinematics, record):
    errors = []
    for factor in (1.0, 2.0, 4.0):
        cap = spherical_cap(MESH_PRESETS["coarse"].refined(factor), height)
        volume = _volume(cap.points, cap.cells, kinematics)
        # The Gauss rule integrates the quad9 geometry exactly (det J r: degree 5):
        # the mesh's volume is the one under its quadratic surface, to round-off.
        assert volume == pytest.approx(_enclosed(cap.points, cap.surface, kinematics), rel=1e-13)
        errors.append(abs(volume / cap_volume(height, kinematics) - 1.0))
    rate = -np.polyfit(np.log([1.0, 2.0, 4.0]), np.log(errors), 1)[0]
    record(f"cap volume h0={height}, {kinematics}: coarse preset error, rate",
           f"{errors[0]:.1e}, {rate:.3f}", "pi h0 (3 a^2 + h0^2) / 6; half segment area",
           "error < 5e-6, rate 4 +- 0.05", "quadratic edges on a circle: error ~h^4")  # fmt: skip
    assert errors[0] < 5e-6
    assert rate == pytest.approx(4.0, abs=0.05)


def test_cap_elements_well_shaped_at_the_flattest_height(record):
    for preset in ("coarse", "default", "fine"):
        cap = spherical_cap(MESH_PRESETS[preset], 0.2)
        det = Region(cap.points, cap.cells).sample_det
        ratio = float((det.min(axis=1) / det.max(axis=1)).min())
        angles = _corner_angles(cap.points, cap.cells)
        record(f"cap mesh h0=0.2 ({preset}): min J ratio, min and max corner angle",
               f"{ratio:.3f}, {angles.min():.1f}, {angles.max():.1f}", "-",
               "ratio > 0.35, angles in [19, 158] deg",
               "contact angle 43.6 deg, two elements at the base corner")  # fmt: skip
        assert ratio > 0.35
        assert angles.min() > 19.0 and angles.max() < 158.0


def test_config_builds_the_cap_and_refines_it():
    config = Config().with_updates({"geometry.cell_height": 0.3, "mesh.preset": "coarse"})
    mesh = config_mesh(config)
    # The gel starts at the cap's top.
    assert np.all(mesh.points[mesh.gel_bottom, 1] == 0.3)
    assert mesh.points[mesh.cell_surface[-1]] == pytest.approx([0.0, 0.3])
    finer = config_mesh(config.with_updates({"mesh.refinement": 2.0}))
    assert len(finer.cell_cells) == 4 * len(mesh.cell_cells)
    # At 0.5 the config path is the hemisphere's own builder: today's mesh, bit for bit.
    hemi = config_mesh(Config().with_updates({"mesh.preset": "coarse"}))
    half = config_mesh(
        Config().with_updates({"geometry.cell_height": 0.5, "mesh.preset": "coarse"})
    )
    assert np.array_equal(hemi.points, half.points)


def test_cell_height_errors():
    with pytest.raises(ConfigError, match=r"geometry.cell_height = 0.1 is outside .*\[0.2, 0.5\]"):
        Config().with_updates({"geometry.cell_height": 0.1})
    with pytest.raises(ConfigError, match="applies to the attached cell only"):
        Config().with_updates(
            {"geometry.cell_shape": "suspended_sphere", "geometry.cell_height": 0.3}
        )
    with pytest.raises(ValueError, match="attached cell only"):
        cell_shape_for("suspended_sphere", 0.3)
    with pytest.raises(ValueError, match=r"height must be in \(0, 0.5\]"):
        spherical_cap(MESH_PRESETS["coarse"], 0.6)


def test_cell_height_keeps_the_default_digest():
    assert Config().digest() == "96275f7f5926e7d2"
    assert Config().with_updates({"geometry.cell_height": 0.5}).digest() == "96275f7f5926e7d2"
    assert Config().with_updates({"geometry.cell_height": 0.3}).digest() != "96275f7f5926e7d2"
