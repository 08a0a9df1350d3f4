"""3D patch tests: distorted hexahedron27 meshes reproduce homogeneous states exactly.

Every case solves the full nonlinear FE problem; a homogeneous deformation lies
in the hex27 space (isoparametric: any linear field), so the error is round-off:
tolerance 1e-8 as in 2D (verification.md 5.1).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from confiner.fem import HEX27, Region, SolidBody, ThreeD
from confiner.materials import Hyperelastic, NeoHooke
from confiner.model import Problem
from confiner.solver import NewtonSettings, SteppingSettings, make_linear_solver, ramp

from ..unit.test_hex27 import LAWS, distorted_cube

TOL = 1e-8


def _solve(
    points: np.ndarray,
    cells: np.ndarray,
    law: Hyperelastic,
    prescribed: np.ndarray,
    values: np.ndarray,
    formulation: str = "displacement",
) -> tuple[np.ndarray, SolidBody]:
    body = SolidBody(Region(points, cells, HEX27), ThreeD(), law, formulation=formulation)
    problem = Problem(points, [body], [], prescribed, values, loaded_dofs=np.array([], dtype=int))
    return solve_tightly(problem), body


def solve_tightly(problem: Problem) -> np.ndarray:
    """The displacement at load 1, one step, Newton to round-off (the patch tests')."""
    result = ramp(
        problem,
        1.0,
        make_linear_solver("superlu"),
        NewtonSettings(residual_rtol=1e-12, residual_atol=1e-13, increment_atol=1e-12),
        SteppingSettings(initial_step=1.0, max_step=1.0),
    )
    assert result.converged, result.reason
    return problem.displacement(result.q, 1.0)


def uniaxial_supports(points: np.ndarray, stretch: float) -> tuple[np.ndarray, np.ndarray]:
    """[0, 1]^3 stretched to ``stretch`` along z: symmetry planes x = 0, y = 0, z = 0,
    the top moved by stretch - 1, the sides free (prescribed DOFs and their values)."""
    x, y, z = points.T
    prescribed = np.zeros((len(points), 3), dtype=bool)
    prescribed[:, 0] = np.abs(x) < 1e-12
    prescribed[:, 1] = np.abs(y) < 1e-12
    prescribed[:, 2] = (np.abs(z) < 1e-12) | (np.abs(z - 1.0) < 1e-12)
    values = np.zeros((len(points), 3))
    values[:, 2] = np.where(np.abs(z - 1.0) < 1e-12, stretch - 1.0, 0.0)
    return prescribed.ravel(), values.ravel()


def _on_boundary(points: np.ndarray) -> np.ndarray:
    return np.any((np.abs(points) < 1e-12) | (np.abs(points - 1.0) < 1e-12), axis=1)


@pytest.mark.parametrize("name", list(LAWS))
@pytest.mark.parametrize("scale", [1e-4, 1.0], ids=["linear", "finite"])
def test_homogeneous_deformation_on_a_distorted_hex27_patch(
    name: str, scale: float, record
) -> None:
    """Boundary nodes at u = (F0 - I) X; interior nodes (all moved by up to 15 % of h)
    must follow it, with the law's P(F0) at every Gauss point and W(F0) V as energy."""
    law = LAWS[name]
    points, cells = distorted_cube(n=2, seed=7)
    G = scale * np.array([[0.15, 0.1, -0.05], [0.05, -0.1, 0.12], [-0.08, 0.04, 0.1]])
    F0 = np.eye(3) + G
    exact = (points @ G.T).ravel()
    prescribed = np.repeat(_on_boundary(points), 3)
    u, body = _solve(points, cells, law, prescribed, exact)
    err = np.abs(u - exact).max()
    P = law.stress(body.deformation_gradient(u))
    err_p = np.abs(P - law.stress(F0)).max()
    energy = body.energy(u)
    err_w = abs(energy - float(law.energy(F0))) / abs(float(law.energy(F0)))
    record(f"3D patch, homogeneous F, {name}, {'finite' if scale == 1 else 'linear'}",
           f"u {err:.1e}, P {err_p:.1e}, W {err_w:.1e}", "u = (F0 - I) X exactly",
           "1e-8 (W relative; 1e-5 at strain 1e-4)", "round-off")  # fmt: skip
    assert err < TOL * scale
    assert err_p < TOL * scale
    # At strains of 1e-4 the energy (~1e-8) is a difference of O(1) terms: its
    # round-off is eps / 1e-8 ~ 1e-8 relative per term, summed over 729 points.
    assert err_w < (1e-8 if scale == 1.0 else 1e-5)
    # The nodal Cauchy stress (VTU output) is sigma(F0) = P F0^T / J at every node.
    sigma = body.cauchy_stress_at_nodes(u, len(points))
    expected = law.stress(F0) @ F0.T / np.linalg.det(F0)
    assert np.abs(sigma - expected).max() < TOL * scale
    # Interior nodes carry no net force (equilibrium of the homogeneous state).
    f = np.zeros_like(u)
    np.add.at(f, body.dofs, body.element_forces(u))
    assert np.abs(f[~prescribed]).max() < 1e-10


@pytest.mark.parametrize("s", [0.7, 1.3])
def test_uniaxial_stress_of_a_block_against_closed_form_neo_hooke(s: float, record) -> None:
    """[0, 1]^3 stretched to s along z, symmetry planes x = 0, y = 0, z = 0 and free
    sides: the lateral stretch a solves mu (a^2 - 1) + lambda ln(a^2 s) = 0, and
    P_zz = mu (s - 1/s) + lambda ln(a^2 s) / s."""
    law = NeoHooke.from_youngs(1.0, 0.45)
    mu, lam = law.mu, law.lmbda
    a = brentq(lambda x: mu * (x * x - 1.0) + lam * np.log(x * x * s), 0.5, 2.0, xtol=1e-15)
    pzz = mu * (s - 1.0 / s) + lam * np.log(a * a * s) / s
    points, cells = distorted_cube(n=2, seed=8)
    x, y, z = points.T
    prescribed, values = uniaxial_supports(points, s)
    u, body = _solve(points, cells, law, prescribed, values)
    exact = np.column_stack([(a - 1.0) * x, (a - 1.0) * y, (s - 1.0) * z]).ravel()
    err = np.abs(u - exact).max()
    P = law.stress(body.deformation_gradient(u))
    err_p = np.abs(P[..., 2, 2] - pzz).max()
    # The top's reaction is the force P_zz times the unit reference area.
    f = np.zeros_like(u)
    np.add.at(f, body.dofs, body.element_forces(u))
    top = np.flatnonzero(np.abs(z - 1.0) < 1e-12)
    reaction = f[3 * top + 2].sum()
    record(f"3D block, uniaxial stress s = {s}, neo-Hooke nu 0.45",
           f"u {err:.1e}, P_zz {err_p:.1e}, force {abs(reaction - pzz):.1e}",
           f"a = {a:.10f}, P_zz = {pzz:.10f} (closed form)", "1e-8", "round-off")  # fmt: skip
    assert err < TOL
    assert err_p < TOL
    assert abs(reaction - pzz) < TOL
    assert np.abs(P[..., 0, 0]).max() < TOL and np.abs(P[..., 1, 1]).max() < TOL


def test_a_history_dependent_law_in_3d_matches_backward_euler(record) -> None:
    """The test law of tests/unit/test_stateful_law.py on the distorted hex27 cube:
    rollers on x = 0, y = 0, z = 0, the top pulled to 1.2 then held; F = diag(a, a, s)
    and each committed step's a is the backward-Euler root of the free sides' traction
    P_11 + eta (a - a_n) / dt = 0 at that step's time and duration."""
    from confiner.solver import PistonProgram
    from tests.unit.test_stateful_law import ETA, _ViscousNeoHooke

    elastic = NeoHooke.from_youngs(1.0, 0.3)
    points, cells = distorted_cube(n=2, seed=12)
    body = SolidBody(Region(points, cells, HEX27), ThreeD(), _ViscousNeoHooke(elastic, ETA))
    x, y, z = points.T
    prescribed = np.column_stack([np.abs(x) < 1e-12, np.abs(y) < 1e-12,
                                  (np.abs(z) < 1e-12) | (np.abs(z - 1) < 1e-12)])  # fmt: skip
    pattern = np.zeros((len(points), 3))
    pattern[:, 2] = np.where(np.abs(z - 1.0) < 1e-12, 1.0, 0.0)
    problem = Problem(points, [body], [], prescribed.ravel(), pattern.ravel(), np.zeros(0, int))
    result = ramp(
        problem,
        PistonProgram((0.0, 1.0, 3.0), (0.0, 0.2, 0.2)),
        make_linear_solver("auto"),
        NewtonSettings(residual_rtol=1e-12, residual_atol=1e-13, increment_atol=1e-12),
        SteppingSettings(initial_step=0.25, max_step=0.25),
    )
    assert result.converged, result.reason
    side = np.flatnonzero(np.abs(x - 1.0) < 1e-12)
    a_prev, t_prev, error, stretches = 1.0, 0.0, 0.0, []
    for rec in result.steps:
        dt, s = rec.time - t_prev, 1.0 + rec.load

        def traction(a: float, s: float = s, a_prev: float = a_prev, dt: float = dt) -> float:
            return float(elastic.stress(np.diag([a, a, s]))[0, 0]) + ETA / dt * (a - a_prev)

        a = brentq(traction, 0.5, 1.5, xtol=1e-15, rtol=1e-15)
        error = max(error, float(np.abs(1.0 + rec.u.reshape(-1, 3)[side, 0] - a).max()))
        a_prev, t_prev = a, rec.time
        stretches.append(a)
    record("3D stateful law: ramp-hold against backward Euler (hex27 patch)", f"{error:.1e}",
           "homogeneous root", "1e-9", "exact on a patch; Newton tolerance 1e-12")  # fmt: skip
    assert any(rec.time > 1.0 for rec in result.steps)
    assert error < 1e-9
    held = [a for a, rec in zip(stretches, result.steps, strict=True) if rec.time >= 1.0]
    assert held[0] - held[-1] > 1e-3  # the sides creep inwards during the hold
