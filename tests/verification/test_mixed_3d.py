"""The mixed (projected-dilatation, Q27/P4-disc) formulation of 3D bodies: its forces
and tangent against finite differences, the homogeneous patch, the limit in which it
is the displacement formulation, and a 3D confiner solve with it."""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config
from confiner.fem import HEX27, Region, SolidBody, ThreeD
from confiner.materials import NeoHooke
from confiner.model import build_model, solve

from ..unit.test_hex27 import distorted_cube
from .test_patch_3d import _on_boundary, _solve
from .test_simulate_3d import SMALL

LAW = NeoHooke.from_youngs(1.0, 0.499)  # lambda / mu = 998: the mixed part matters


def _body(formulation: str = "mixed", stabilization: float | None = None) -> SolidBody:
    points, cells = distorted_cube(n=2, seed=7)
    options = {} if stabilization is None else {"mixed_stabilization": stabilization}
    return SolidBody(
        Region(points, cells, HEX27), ThreeD(), LAW, formulation=formulation, **options
    )


def _state(body: SolidBody) -> np.ndarray:
    """A smooth, inhomogeneous finite deformation (J varies within the elements)."""
    X, _ = distorted_cube(n=2, seed=7)
    G = np.array([[0.12, 0.05, -0.04], [0.03, -0.08, 0.1], [-0.06, 0.02, 0.09]])
    u = X @ G.T
    u[:, 0] += 0.05 * np.sin(2.0 * X[:, 1]) * X[:, 2]
    u[:, 1] += 0.04 * np.cos(1.5 * X[:, 0]) * X[:, 2]
    u[:, 2] += 0.06 * X[:, 0] * X[:, 1]
    return u.ravel()


def _forces(body: SolidBody, u: np.ndarray) -> np.ndarray:
    f = np.zeros_like(u)
    np.add.at(f, body.dofs, body.element_forces(u))
    return f


def test_forces_match_finite_differences_of_the_energy(record) -> None:
    """Central differences of the energy, step 1e-6, at a random state of the distorted
    patch: the assembled forces to 1e-7 of their largest entry."""
    body = _body()
    u = _state(body)
    f = _forces(body, u)
    rng = np.random.default_rng(5)
    h = 1e-6
    worst = 0.0
    for dof in rng.choice(u.size, 12, replace=False):
        e = np.zeros_like(u)
        e[dof] = h
        fd = (body.energy(u + e) - body.energy(u - e)) / (2 * h)
        worst = max(worst, abs(fd - f[dof]) / np.abs(f).max())
    record("3D mixed body: forces vs FD of the energy", worst, "0", "1e-7")
    assert worst < 1e-7


def test_element_tangent_matches_finite_differences_of_element_forces() -> None:
    """Element tangents against central differences of the element forces (step 1e-6)
    to 1e-6 of the element's largest entry: the d2U and the d2J terms both."""
    body = _body()
    u = _state(body)
    K = body.element_stiffness(u)
    h = 1e-6
    rng = np.random.default_rng(2)
    dofs = body.dofs
    for e_idx in (0, 3, 7):
        for local in rng.choice(dofs.shape[1], 4, replace=False):
            du = np.zeros_like(u)
            du[dofs[e_idx, local]] = h
            col = (body.element_forces(u + du)[e_idx] - body.element_forces(u - du)[e_idx]) / (
                2 * h
            )
            assert np.abs(col - K[e_idx, :, local]).max() < 1e-6 * np.abs(K[e_idx]).max()
    # Symmetric: the Hessian of an energy of u alone.
    assert np.abs(K - np.swapaxes(K, 1, 2)).max() < 1e-10 * np.abs(K).max()


def test_homogeneous_deformation_is_reproduced_exactly() -> None:
    """A homogeneous F has a constant J: its projection is exact, so the mixed patch
    reproduces u = (F0 - I) X and the energy W(F0) V to round-off."""
    points, cells = distorted_cube(n=2, seed=7)
    G = np.array([[0.15, 0.1, -0.05], [0.05, -0.1, 0.12], [-0.08, 0.04, 0.1]])
    exact = (points @ G.T).ravel()
    prescribed = np.repeat(_on_boundary(points), 3)
    u, body = _solve(points, cells, LAW, prescribed, exact, formulation="mixed")
    assert np.abs(u - exact).max() < 1e-8
    assert body.energy(u) == pytest.approx(float(LAW.energy(np.eye(3) + G)), rel=1e-8)


def test_with_all_of_lambda_at_the_gauss_points_it_is_the_displacement_formulation() -> None:
    """mixed_stabilization = lambda / mu keeps the whole volumetric stiffness at the
    Gauss points and projects nothing: energy, forces and tangent are the displacement
    formulation's to round-off (the limit that must reproduce an existing answer)."""
    mixed = _body("mixed", stabilization=LAW.lmbda / LAW.mu)
    plain = _body("displacement")
    u = _state(plain)
    assert mixed.energy(u) == pytest.approx(plain.energy(u), rel=1e-13)
    f_m, f_p = mixed.element_forces(u), plain.element_forces(u)
    assert np.abs(f_m - f_p).max() < 1e-12 * np.abs(f_p).max()
    K_m, K_p = mixed.element_stiffness(u), plain.element_stiffness(u)
    assert np.abs(K_m - K_p).max() < 1e-12 * np.abs(K_p).max()


def test_a_3d_confiner_solve_with_the_mixed_formulation() -> None:
    """The small 3D model at nu = 0.499 in both formulations: both converge, the cell's
    volume is kept to 1e-3 either way, and the mixed cell widens more (the displacement
    element locks): measured lambda_d - 1 ratio mixed/displacement > 1."""
    base = {**SMALL, "cell.nu": 0.499, "gel.nu": 0.499}
    out = {}
    for formulation in ("displacement", "mixed"):
        config = Config().with_updates(
            {**base, "cell.formulation": formulation, "gel.formulation": formulation}
        )
        out[formulation] = solve(build_model(config))
        assert out[formulation].steps, out[formulation].reason
        assert abs(out[formulation].volume_ratio - 1.0) < 1e-3
    widening = {k: r.lambda_d - 1.0 for k, r in out.items()}
    assert widening["mixed"] > widening["displacement"] > 0
