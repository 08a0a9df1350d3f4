"""The core's objects: element, region, DOF map, kinematics registry, piston program."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem import (
    ELEMENTS,
    KINEMATICS,
    QUAD9,
    Axisymmetric,
    DofMap,
    PlaneStrain,
    Region,
    SolidBody,
    kinematics_from_name,
)
from confiner.materials import NeoHooke
from confiner.mesh import CELL_SHAPES, MESH_PRESETS, CellMesh, register_cell_shape
from confiner.solver import PistonProgram
from tests.verification._patch import distorted_block


def test_quad9_partition_of_unity_and_exact_derivatives() -> None:
    xi = np.random.default_rng(0).uniform(-1, 1, size=(20, 2))
    N, dN = QUAD9.shape_functions(xi)
    assert np.allclose(N.sum(axis=1), 1.0) and np.allclose(dN.sum(axis=1), 0.0)
    # Reproduces any biquadratic: x^2 y at the nodes, interpolated.
    nodes = QUAD9.node_coordinates
    f = nodes[:, 0] ** 2 * nodes[:, 1]
    assert np.allclose(N @ f, xi[:, 0] ** 2 * xi[:, 1])
    assert np.allclose(dN[:, :, 0] @ f, 2 * xi[:, 0] * xi[:, 1])
    # Central finite differences of the shape functions.
    h = 1e-6
    step = np.array([h, 0.0])
    fd = (QUAD9.shape_functions(xi + step)[0] - QUAD9.shape_functions(xi - step)[0]) / 2 / h
    assert np.allclose(fd, dN[:, :, 0], atol=1e-8)
    assert QUAD9.facets.shape == (4, 3) and ELEMENTS["quad9"] is QUAD9
    assert len(QUAD9.sample_points(5)) == 25


def test_region_precomputes_the_reference_geometry() -> None:
    points, cells = distorted_block(n=3, seed=2)
    region = Region(points, cells, name="block")
    assert region.n_cells == 9 and region.dim == 2
    assert np.sum(region.det * region.weights) == pytest.approx(1.0, rel=1e-12)  # unit square
    # dN/dX of the coordinates themselves is the identity.
    grad = np.einsum("eqaI,eaj->eqjI", region.dNdX, region.reference)
    assert np.allclose(grad, np.eye(2))
    with pytest.raises(ValueError, match="shape"):
        Region(points, cells[:, :4])
    flipped = cells[:, [0, 3, 2, 1, 7, 6, 5, 4, 8]]
    with pytest.raises(ValueError, match="non-positive reference Jacobian"):
        Region(points, flipped)


def test_dof_map_is_node_major_of_any_dimension() -> None:
    dofs = DofMap(n_points=5, dim=3)
    assert dofs.n_dofs == 15
    assert dofs.node_dofs(np.array([0, 4])).tolist() == [0, 1, 2, 12, 13, 14]
    assert dofs.node_dofs(np.array([2]), component=2).tolist() == [8]
    assert dofs.element_dofs(np.array([[1, 2]])).tolist() == [[3, 4, 5, 6, 7, 8]]
    with pytest.raises(ValueError):
        dofs.node_dofs(np.array([0]), component=3)


def test_body_dofs_follow_the_kinematics_dimension() -> None:
    points, cells = distorted_block(n=2)
    body = SolidBody(Region(points, cells), PlaneStrain(), NeoHooke.from_youngs(1.0, 0.3))
    assert np.array_equal(body.dofs, DofMap(len(points), 2).element_dofs(cells))
    assert body.name == "region"


def test_kinematics_by_name() -> None:
    assert isinstance(kinematics_from_name("axisymmetric"), Axisymmetric)
    assert set(KINEMATICS) == {"axisymmetric", "plane_strain", "3d"}
    assert Axisymmetric().hoop and not PlaneStrain().hoop
    assert kinematics_from_name("3d").dim == 3 and not kinematics_from_name("3d").hoop
    with pytest.raises(ValueError, match="unknown kinematics"):
        kinematics_from_name("4d")


def test_cell_shapes_are_registered_builders() -> None:
    assert {"attached_hemisphere", "suspended_sphere"} <= set(CELL_SHAPES)
    cell = CELL_SHAPES["suspended_sphere"](MESH_PRESETS["coarse"])
    assert isinstance(cell, CellMesh) and cell.top == pytest.approx(1.0) and len(cell.base) == 0
    with pytest.raises(ValueError, match="registered already"):
        register_cell_shape("suspended_sphere")(CELL_SHAPES["suspended_sphere"])


def test_piston_program() -> None:
    ramp = PistonProgram.ramp(0.5)
    assert [ramp.value(t) for t in (0.0, 0.3, 1.0, 2.0)] == [0.0, 0.3 * 0.5, 0.5, 0.5]
    program = PistonProgram((0.0, 1.0, 3.0, 4.0), (0.0, 0.5, 0.5, 0.0))
    assert program.value(2.0) == 0.5 and program.value(3.5) == pytest.approx(0.25)
    assert program.segments() == [(0.0, 1.0), (1.0, 3.0), (3.0, 4.0)]
    assert program.end_time == 4.0 and program.final_value == 0.0
    for bad in ((0.0, 0.0), (1.0, 2.0)):
        with pytest.raises(ValueError, match="start at 0"):
            PistonProgram(bad, (0.0, 1.0))
    with pytest.raises(ValueError, match="unloaded"):
        PistonProgram((0.0, 1.0), (0.1, 1.0))
    with pytest.raises(ValueError, match="kind"):
        PistonProgram((0.0, 1.0), (0.0, 1.0), kind="force")
