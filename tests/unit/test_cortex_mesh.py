"""The cortex layer (``mesh.with_cortex``): conformal, >= 2 layers, the exact shell
volume, the cell's outline kept, valid Jacobians, for every cell shape."""

from __future__ import annotations

from functools import partial

import numpy as np
import pytest

from confiner.fem import Axisymmetric, Region, SolidBody
from confiner.materials import NeoHooke
from confiner.mesh import (
    CELL_SHAPES,
    MESH_PRESETS,
    build_confiner_mesh,
    cap_radius,
    surface_circle,
    with_cortex,
)

SHAPES = [("attached_hemisphere", {}), ("suspended_sphere", {}), ("spherical_cap", {"height": 0.2})]


def _volume(mesh, name: str) -> float:
    body = SolidBody(
        Region(mesh.points, mesh.regions[name], name=name),
        Axisymmetric(),
        NeoHooke.from_youngs(1.0, 0.3),
    )
    return body.reference_volume()


@pytest.mark.parametrize(("shape", "parameters"), SHAPES, ids=[s for s, _ in SHAPES])
@pytest.mark.parametrize("t", [0.005, 0.013, 0.1])
def test_the_cortex_layer_of_every_shape(shape, parameters, t) -> None:
    spec = MESH_PRESETS["default"]
    plain = build_confiner_mesh(spec, cell_shape=shape, cell_parameters=parameters)
    mesh = build_confiner_mesh(
        spec,
        cell_shape=shape,
        cell_parameters=parameters,
        cell_parts=partial(with_cortex, thickness=t),
    )
    assert mesh.cell_regions == ("cortex", "interior")
    # Regions build (Region refuses a non-positive reference Jacobian at any Gauss point).
    for name in mesh.cell_regions:
        assert np.all(Region(mesh.points, mesh.regions[name]).det > 0.0)
    # The outline: the same free surface (a circle centred on the axis), the base on
    # the glass, the axis nodes on r = 0.
    zc, R = surface_circle(plain.points, plain.cell_surface)
    assert surface_circle(mesh.points, mesh.cell_surface) == pytest.approx((zc, R), abs=1e-12)
    assert len(mesh.cell_surface) == len(plain.cell_surface)
    assert np.allclose(mesh.points[mesh.cell_base, 1], 0.0, atol=0.0)
    assert np.allclose(mesh.points[mesh.cell_axis, 0], 0.0, atol=0.0)
    # Conformal and bonded: the cortex shares its inner nodes with the interior.
    cortex, interior = (np.unique(mesh.regions[n]) for n in ("cortex", "interior"))
    shared = np.intersect1d(cortex, interior)
    assert len(shared) == len(mesh.cell_surface)
    # Two quadratic elements through the thickness: 2 x (surface edges) elements.
    assert len(mesh.regions["cortex"]) == 2 * (len(mesh.cell_surface) - 1) // 2
    # Volumes: the whole cell's unchanged; the cortex between the concentric circles.
    total = _volume(mesh, "cortex") + _volume(mesh, "interior")
    assert total == pytest.approx(_volume(plain, "cell"), rel=1e-10)
    if shape != "spherical_cap":  # a spherical shell (or half of one)
        share = 1.0 if shape == "suspended_sphere" else 0.5
        exact = share * 4 / 3 * np.pi * (R**3 - (R - t) ** 3)
        # Quadratic arcs: the discrete shell volume is good to ~1e-6.
        assert _volume(mesh, "cortex") == pytest.approx(exact, rel=1e-5)
    else:
        assert pytest.approx(cap_radius(0.2)) == R


def test_a_cortex_that_does_not_fit_is_refused() -> None:
    cap = CELL_SHAPES["spherical_cap"](MESH_PRESETS["coarse"], height=0.2)
    with pytest.raises(ValueError, match=r"does not fit this cell: it must be in \(0, 0.2\)"):
        with_cortex(cap, 0.25)
    with pytest.raises(ValueError, match=">= 2 element layers"):
        with_cortex(cap, 0.01, layers=1)


def test_a_surface_off_a_circle_is_refused() -> None:
    cell = CELL_SHAPES["attached_hemisphere"](MESH_PRESETS["coarse"])
    points = cell.points * np.array([1.0, 0.8])  # a half ellipse
    with pytest.raises(ValueError, match="on a circle centred on the axis"):
        surface_circle(points, cell.surface)
