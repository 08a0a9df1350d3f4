"""The roller boundary and the dead piston load against confined compression's closed form.

A gel slab between the piston (bonded, u_r = 0) and a frictionless base (u_z = 0),
its outer side a roller (u_r = 0), under a piston pressure P, is in homogeneous
confined compression: F = diag(1, 1, s) (axisymmetric: r and theta unchanged).
For seed eq. 5, Psi = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2 with J = s, the
nominal stress is dPsi/ds = mu (s - 1/s) + lambda ln(s) / s = -P, so the strain
1 - s is P / M to first order (M = lambda + 2 mu, ~17 E at nu = 0.49) and exact
with the logarithm. The displacement field is linear in z: a quad9 mesh holds it
exactly, so the travel matches to round-off and the solver's tolerances, not only
to the mesh's accuracy (measured: 1.8e-13). The same slab with a free side is in uniaxial stress (a
smaller modulus, E): the roller is what makes the difference.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from confiner import Config
from confiner.fem import Region, SolidBody, kinematics_from_name
from confiner.materials import law_from_settings
from confiner.mesh._block import block_cells, line, merge_blocks, transfinite_block
from confiner.mesh._grading import geometric
from confiner.model import Problem
from confiner.model._piston import PistonForceProblem
from confiner.model._unit_cell import confined_modulus
from confiner.solver import NewtonSettings, SteppingSettings, make_linear_solver, ramp_to_force

NU = 0.49
RADIUS, HEIGHT = 1.5, 4.0


def _slab_problem(kinematics: str, roller: bool) -> Problem:
    """The gel alone: a 3 x 6 quad9 slab, graded, piston on top, frictionless base."""
    block = transfinite_block(
        line((0, 0), (RADIUS, 0)),
        line((RADIUS, 0), (RADIUS, HEIGHT)),
        line((0, HEIGHT), (RADIUS, HEIGHT)),
        line((0, 0), (0, HEIGHT)),
        geometric(3, 1.4),
        geometric(6, 1.3),
    )
    points, (grid,) = merge_blocks([block])
    law = law_from_settings(1.0, Config().gel)
    body = SolidBody(
        Region(points, block_cells(grid), name="gel"), kinematics_from_name(kinematics), law
    )
    n = 2 * len(points)
    prescribed, pattern = np.zeros(n, dtype=bool), np.zeros(n)
    axis, outer, bottom, top = grid[0, :], grid[-1, :], grid[:, 0], grid[:, -1]
    prescribed[2 * axis] = True
    prescribed[2 * bottom + 1] = True
    prescribed[2 * top] = prescribed[2 * top + 1] = True
    pattern[2 * top + 1] = -1.0
    if roller:
        prescribed[2 * outer] = True
    return Problem(points, [body], [], prescribed, pattern, loaded_dofs=2 * top + 1)


def _stretch(pressure: float) -> float:
    """Closed-form stretch s of confined compression (seed eq. 5) under ``pressure``/E."""
    mu = 1.0 / (2.0 * (1.0 + NU))
    lam = NU / ((1.0 + NU) * (1.0 - 2.0 * NU))
    return float(brentq(lambda s: mu * (s - 1 / s) + lam * np.log(s) / s + pressure, 0.2, 1.0))


def _travel(problem: Problem, force: float) -> float:
    result = ramp_to_force(
        PistonForceProblem(problem),
        force,
        HEIGHT,
        make_linear_solver("auto"),
        NewtonSettings(),
        SteppingSettings(),
    )
    assert result.converged, result.reason
    return result.load


@pytest.mark.parametrize("kinematics", ["axisymmetric", "plane_strain"])
def test_roller_slab_under_pressure_is_in_confined_compression(kinematics, record) -> None:
    pressure = 0.5  # P / E: a 3 % strain, beyond the linear range (P / M = 0.029)
    area = np.pi * RADIUS**2 if kinematics == "axisymmetric" else RADIUS
    travel = _travel(_slab_problem(kinematics, roller=True), pressure * area)
    strain = travel / HEIGHT
    exact = 1.0 - _stretch(pressure)
    record(
        f"confined compression under P = 0.5 E ({kinematics}): strain / closed form - 1",
        f"{strain / exact - 1:.1e}",
        f"1 - s, s from mu (s - 1/s) + lambda ln(s)/s = -P (P/M = {pressure / 17.1:.4f})",
        "1e-10",
        "a linear field, held exactly by quad9, so round-off (measured 1.8e-13)",
    )
    assert strain == pytest.approx(exact, rel=1e-10)
    # First order: P / M (the finite-strain correction at 3 % strain is ~3 %).
    assert strain == pytest.approx(pressure / confined_modulus(NU), rel=0.05)


def test_free_sided_slab_is_softer_than_the_confined_one() -> None:
    # A free side lets the slab bulge (uniaxial stress, modulus ~E instead of M ~ 17 E),
    # apart from the bonded piston's corner, which stiffens it: measured 15.3 times the
    # travel, below M / E = 17.1.
    force = 0.02 * np.pi * RADIUS**2
    confined = _travel(_slab_problem("axisymmetric", roller=True), force)
    free = _travel(_slab_problem("axisymmetric", roller=False), force)
    assert 12.0 * confined < free < confined_modulus(NU) * confined
