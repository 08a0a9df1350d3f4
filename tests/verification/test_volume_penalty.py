"""The volume penalty on a homogeneous block: FE against the closed-form minimiser.

A block [0, 1]^2 of compressible neo-Hooke (E = 1, nu = 0.3) on a distorted quad9 mesh
is stretched to s = 0.7 axially (u_z prescribed on top and bottom, u_r = 0 on the axis,
the side free) with (p / 2) E V0 (V/V0 - 1)^2 on the volume its whole closed boundary
encloses. The exact field is homogeneous, F = diag(a, s, a) axisymmetric (diag(a, s, 1)
plane strain), with the lateral stretch a the root of the homogeneous energy's
derivative: P_rr + P_thth + p E (J - 1) dJ/da = 0 (J = a^2 s), or P_xx + p E (J - 1) s
= 0 (J = a s). The FE field lies in the quad9 space, so the error is round-off.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import brentq

from confiner.fem import Axisymmetric, PlaneStrain, Region, SolidBody
from confiner.fem._enclosed_volume import EnclosedVolume, closed_boundary_edges
from confiner.fem._kinematics import Kinematics
from confiner.fem._volume_penalty import VolumePenalty
from confiner.materials import NeoHooke
from confiner.model import Problem
from confiner.solver import NewtonSettings, SteppingSettings, SuperLUSolver, newton_solve, ramp
from confiner.solver._low_rank import LowRankSolver, LowRankTangent

from ._patch import distorted_block

NU = 0.3
STRETCH = 0.7
PENALTIES = (1.0, 10.0, 100.0, 1000.0)
TOL = 1e-8  # round-off, as the patch tests (verification.md 5.1)


def _closed_form(kin: Kinematics, p: float) -> float:
    law = NeoHooke.from_youngs(1.0, NU)
    axisymmetric = isinstance(kin, Axisymmetric)

    def derivative(a: float) -> float:
        F = np.diag([a, STRETCH, a if axisymmetric else 1.0])[None]
        P = law.stress(F)[0]
        if axisymmetric:
            J = a * a * STRETCH
            return float(P[0, 0] + P[2, 2] + p * (J - 1.0) * 2.0 * a * STRETCH)
        J = a * STRETCH
        return float(P[0, 0] + p * (J - 1.0) * STRETCH)

    return float(brentq(derivative, 1.0, 2.0, xtol=1e-15, rtol=1e-15))


def _block_problem(kin: Kinematics, p: float):
    points, cells = distorted_block()
    x, y = points[:, 0], points[:, 1]
    top, bottom, axis = np.abs(y - 1) < 1e-12, np.abs(y) < 1e-12, np.abs(x) < 1e-12
    prescribed = np.zeros(2 * len(points), dtype=bool)
    prescribed[0::2] = axis
    prescribed[1::2] = top | bottom
    values = np.zeros(2 * len(points))
    values[1::2] = np.where(top, STRETCH - 1.0, 0.0)
    body = SolidBody(Region(points, cells), kin, NeoHooke.from_youngs(1.0, NU))
    enclosed = EnclosedVolume(points, closed_boundary_edges(cells), kin)
    term = VolumePenalty(enclosed, p, 1.0, "block")
    problem = Problem(
        points, [body], [], prescribed, values, loaded_dofs=np.array([], dtype=int), terms=[term]
    )
    return problem, term, points


NEWTON = NewtonSettings(residual_rtol=1e-12, residual_atol=1e-13, increment_atol=1e-12)


@pytest.mark.parametrize("kin", [Axisymmetric(), PlaneStrain()], ids=lambda k: k.name)
def test_homogeneous_block_with_penalty_matches_the_closed_form(kin, record) -> None:
    strains = []
    worst = 0.0
    for p in PENALTIES:
        problem, term, points = _block_problem(kin, p)
        assert isinstance(problem.tangent(np.zeros(problem.n_dofs)), LowRankTangent)
        result = ramp(problem, 1.0, LowRankSolver(SuperLUSolver()), NEWTON,
                      SteppingSettings(initial_step=0.25))  # fmt: skip
        assert result.converged, result.reason
        u = problem.displacement(result.q, 1.0)
        a = _closed_form(kin, p)
        exact = np.column_stack([(a - 1.0) * points[:, 0], (STRETCH - 1.0) * points[:, 1]])
        worst = max(worst, float(np.abs(u - exact.ravel()).max()))
        J = a * a * STRETCH if isinstance(kin, Axisymmetric) else a * STRETCH
        assert term.volume_ratio(u) == pytest.approx(J, abs=1e-10)
        strains.append(1.0 - J)
    slope = np.polyfit(np.log(PENALTIES[1:]), np.log(strains[1:]), 1)[0]
    record(
        f"volume penalty, homogeneous block (nu 0.3, s 0.7), {kin.name}: max |u - u_exact|",
        worst,
        "lateral stretch from the homogeneous energy's 1D root, p = 1 to 1000",
        "1e-8",
        "the exact field is in the quad9 space: round-off",
    )
    record(
        f"volume penalty, homogeneous block, {kin.name}: 1 - V/V0 at p = 1, 10, 100, 1000",
        ", ".join(f"{s:.3g}" for s in strains) + f" (slope {slope:.3f})",
        "falls like 1/p",
        "log-log slope -1 +- 0.05 over p = 10 to 1000",
        "1 - V/V0 = (bulk stress) / (p E) once p E dominates the bulk modulus",
    )
    assert worst < TOL
    assert abs(slope + 1.0) < 0.05
    assert all(later < earlier for earlier, later in itertools.pairwise(strains))


@pytest.mark.parametrize("kin", [Axisymmetric(), PlaneStrain()], ids=lambda k: k.name)
def test_newton_converges_quadratically_with_the_penalty(kin, record) -> None:
    """The last load step (stretch 0.715 -> 0.7) from a converged state: with the penalty
    on, Newton ends quadratically, |R_k+1| <= C |R_k|^2 (the exact sparse + rank-one
    tangent), in a few more iterations than without (the penalty's forces are stiff)."""
    counts = {}
    constants = {}
    for p in (0.0, 100.0, 1000.0):
        problem, _, _ = _block_problem(kin, p)
        solver = LowRankSolver(SuperLUSolver())
        start = ramp(problem, 0.95, solver, NEWTON, SteppingSettings(initial_step=0.25))
        assert start.converged, start.reason
        residuals: list[float] = []

        def log(line: str, out: list[float] = residuals) -> None:
            out.append(float(line.split("|R| ")[1].split()[0]))

        result = newton_solve(problem, start.q, 1.0, solver, NEWTON, log)
        assert result.converged, result.reason
        counts[p] = result.iterations
        # the last pair above the round-off floor (1e-12) measures C
        pairs = [(r0, r1) for r0, r1 in itertools.pairwise(residuals) if r1 > 1e-12]
        constants[p] = pairs[-1][1] / pairs[-1][0] ** 2
    record(
        f"Newton, last load step of the block, {kin.name}: iterations at p = 0, 100, 1000",
        ", ".join(str(counts[p]) for p in counts)
        + "; C = |R_k+1| / |R_k|^2: "
        + ", ".join(f"{constants[p]:.2g}" for p in constants),
        "quadratic convergence at the end",
        "<= 10 iterations; C <= 1000",
        "exact tangent; C (last pair above round-off) grows with p: the penalty's third "
        "derivative scales with p E, the tangent's smallest eigenvalue with E",
    )
    assert max(counts.values()) <= 10
    assert max(constants.values()) <= 1000.0
