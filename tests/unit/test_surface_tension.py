"""The surface-tension term T A(u): area of known surfaces, exact derivatives (FD)."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem import Axisymmetric, PlaneStrain
from confiner.fem._surface_tension import SurfaceTension
from confiner.mesh import CELL_SHAPES, MESH_PRESETS


def _sphere(kinematics):
    cell = CELL_SHAPES["suspended_sphere"](MESH_PRESETS["coarse"])
    edges = np.column_stack([cell.surface[0:-1:2], cell.surface[1::2], cell.surface[2::2]])
    return SurfaceTension(cell.points, edges, kinematics, 0.7), cell


@pytest.mark.parametrize(
    ("kinematics", "exact"),
    [(Axisymmetric(), 4 * np.pi * 0.25), (PlaneStrain(), np.pi * 0.5)],
    ids=["axisymmetric", "plane_strain"],
)
def test_area_of_the_sphere(kinematics, exact, record) -> None:
    term, cell = _sphere(kinematics)
    area = term.area(np.zeros(2 * len(cell.points)))
    error = abs(area / exact - 1.0)
    record(
        f"surface tension: sphere's area ({kinematics.name}, coarse)",
        f"{error:.1e}",
        "4 pi R^2 / pi R",
        "1e-5",
        "quadratic arcs of 1/8 to 1/16 of a half circle",
    )
    assert error < 1e-5
    assert term.energy(np.zeros(2 * len(cell.points))) == pytest.approx(0.7 * area, rel=1e-14)


@pytest.mark.parametrize("kinematics", [Axisymmetric(), PlaneStrain()], ids=lambda k: k.name)
def test_gradient_and_hessian_against_finite_differences(kinematics) -> None:
    term, cell = _sphere(kinematics)
    rng = np.random.default_rng(4)
    u = 0.03 * rng.normal(size=2 * len(cell.points))
    g = term.gradient(u)
    h = 1e-6
    dofs = np.unique(term.dofs)[::3]
    fd = np.array(
        [
            (
                term.energy(u + h * np.eye(1, len(u), k)[0])
                - term.energy(u - h * np.eye(1, len(u), k)[0])
            )
            / (2 * h)
            for k in dofs
        ]
    )
    assert np.max(np.abs(fd - g[dofs])) < 1e-8 * np.max(np.abs(g))
    hess = term.hessian(u)
    H = np.zeros((len(u), len(u)))
    for d, b in zip(hess.dofs, hess.blocks, strict=True):
        H[np.ix_(d, d)] += b
    fdh = np.column_stack(
        [
            (
                term.gradient(u + h * np.eye(1, len(u), k)[0])
                - term.gradient(u - h * np.eye(1, len(u), k)[0])
            )
            / (2 * h)
            for k in dofs
        ]
    )
    assert np.max(np.abs(fdh - H[:, dofs])) < 1e-6 * np.max(np.abs(H))
    assert np.allclose(H, H.T, atol=1e-12)
    convex = term.hessian(u, convex=True)
    assert np.all(np.linalg.eigvalsh(convex.blocks) > -1e-12)


def test_a_uniform_scaling_changes_the_energy_by_the_area_ratio() -> None:
    """A(lambda x) = lambda^2 A(x) axisymmetric, lambda A(x) plane strain (exact for the rule)."""
    for kinematics, power in ((Axisymmetric(), 2), (PlaneStrain(), 1)):
        term, cell = _sphere(kinematics)
        u = (0.1 * cell.points).ravel()
        ratio = term.area(u) / term.area(np.zeros_like(u))
        assert ratio == pytest.approx(1.1**power, rel=1e-13)


def test_a_negative_tension_is_refused() -> None:
    cell = CELL_SHAPES["suspended_sphere"](MESH_PRESETS["coarse"])
    with pytest.raises(ValueError, match="tension must be >= 0"):
        SurfaceTension(cell.points, np.zeros((0, 3), dtype=np.int64), Axisymmetric(), -1.0)
