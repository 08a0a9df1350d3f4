"""Cell meshes of both shapes: boundaries, orientation, exact volumes (the volume integral)."""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config
from confiner.fem import Region, SolidBody, kinematics_from_name
from confiner.materials import NeoHooke
from confiner.mesh import MESH_PRESETS, build_confiner_mesh

# Quadratic elements on circular arcs integrate the volume with error ~h^4: at the
# coarse preset the relative error is below 1e-5 (measured ~1e-6).
VOLUME_RTOL = 1e-5


@pytest.mark.parametrize("shape", ["attached_hemisphere", "suspended_sphere"])
@pytest.mark.parametrize("kinematics", ["axisymmetric", "plane_strain"])
def test_cell_volume_is_exact(shape, kinematics, record):
    mesh = build_confiner_mesh(MESH_PRESETS["coarse"], cell_shape=shape)
    body = SolidBody(Region(mesh.points, mesh.cell_cells), kinematics_from_name(kinematics),
                     NeoHooke.from_youngs(1.0, 0.49))  # fmt: skip
    R = 0.5
    exact = {
        ("attached_hemisphere", "axisymmetric"): 2 / 3 * np.pi * R**3,
        ("attached_hemisphere", "plane_strain"): np.pi * R**2 / 4,  # half model x >= 0
        ("suspended_sphere", "axisymmetric"): 4 / 3 * np.pi * R**3,
        ("suspended_sphere", "plane_strain"): np.pi * R**2 / 2,
    }[shape, kinematics]
    record(f"volume integral: {shape}, {kinematics} (coarse mesh)",
           f"{abs(body.reference_volume() / exact - 1):.1e}", "closed-form volume / area",
           f"{VOLUME_RTOL:g}", "quadratic arc geometry, error ~h^4")  # fmt: skip
    assert body.reference_volume() == pytest.approx(exact, rel=VOLUME_RTOL)
    # Every element counter-clockwise (positive signed area of its corner polygon).
    c = mesh.points[mesh.cell_cells[:, :4]]
    area = 0.5 * np.sum(
        c[..., 0] * np.roll(c[..., 1], -1, 1) - np.roll(c[..., 0], -1, 1) * c[..., 1], 1
    )
    assert np.all(area > 0)


def test_sphere_boundaries():
    mesh = build_confiner_mesh(MESH_PRESETS["coarse"], cell_shape="suspended_sphere")
    p = mesh.points
    surf = p[mesh.cell_surface]
    assert np.allclose(np.hypot(surf[:, 0], surf[:, 1] - 0.5), 0.5)
    assert surf[0] == pytest.approx([0.0, 0.0]) and surf[-1] == pytest.approx([0.0, 1.0])
    assert np.all(np.diff(np.arctan2(surf[:, 1] - 0.5, surf[:, 0])) > 0)  # pole to pole
    assert len(mesh.cell_base) == 0
    assert np.allclose(p[mesh.gel_bottom, 1], 1.0)  # the gel starts at the sphere's top
    assert np.allclose(p[mesh.cell_axis, 0], 0.0) and len(mesh.cell_axis) > 10


def test_config_accepts_both_shapes():
    c = Config().with_updates({"geometry.cell_shape": "suspended_sphere"})
    assert c.geometry.cell_shape == "suspended_sphere"


def test_self_intersection_count():
    from confiner.results._validity import polyline_self_intersections

    t = np.linspace(0, np.pi, 50)
    arc = np.column_stack([np.cos(t), np.sin(t)])
    assert polyline_self_intersections(arc) == 0
    loop = np.array([[0, 0], [2, 0], [2, 1], [1, -1]], dtype=float)  # last segment crosses first
    assert polyline_self_intersections(loop) == 1
    s = np.linspace(-2.5, 2.5, 101)
    curl = np.column_stack([s - 2 * np.sin(s), 1 - 2 * np.cos(s)])  # prolate cycloid: one loop
    assert polyline_self_intersections(curl) == 1
