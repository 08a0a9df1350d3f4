"""The history-dependent-law protocol, driven through a small test law.

``_ViscousNeoHooke`` is a Kelvin-Voigt-type law written as an incremental potential:
within a step of duration dt from the committed F_n,

    W_inc(F) = W_neo-Hooke(F) + eta / (2 dt) |F - F_n|^2,

so P = P_e + eta (F - F_n) / dt (backward Euler on a dashpot in F) and the tangent
is symmetric. Its state is F at the last committed step. It is not objective under
large rotations and is no model of a cell; it exists to test the machinery: the
state per Gauss point, its commit at the start of the next step, cut-back restore,
steps carrying their time, and a ramp-hold program.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from scipy.optimize import brentq

from confiner.fem import PlaneStrain, Region, SolidBody
from confiner.materials import Hyperelastic, NeoHooke, StatefulLaw
from confiner.model import Problem
from confiner.solver import (
    NewtonSettings,
    PistonProgram,
    SteppingSettings,
    make_linear_solver,
    ramp,
)
from tests.verification._patch import distorted_block

ETA = 0.5


@dataclass(frozen=True)
class _Incremental:
    """The step's incremental potential: elastic law plus the dashpot around F_n."""

    elastic: NeoHooke
    previous: np.ndarray  # (E, Q, 3, 3)
    rate: float  # eta / dt

    def energy(self, F: np.ndarray) -> np.ndarray:
        d = F - self.previous
        return self.elastic.energy(F) + 0.5 * self.rate * np.einsum("...ij,...ij->...", d, d)

    def stress(self, F: np.ndarray) -> np.ndarray:
        return self.elastic.stress(F) + self.rate * (F - self.previous)

    def tangent(self, F: np.ndarray) -> np.ndarray:
        eye = np.einsum("ik,JL->iJkL", np.eye(3), np.eye(3))
        return self.elastic.tangent(F) + self.rate * eye

    def scaled(self, factor: float) -> Hyperelastic:
        return _Incremental(self.elastic.scaled(factor), self.previous, factor * self.rate)


@dataclass(frozen=True)
class _ViscousNeoHooke:
    elastic: NeoHooke
    viscosity: float

    def energy(self, F: np.ndarray) -> np.ndarray:
        return self.elastic.energy(F)

    def stress(self, F: np.ndarray) -> np.ndarray:
        return self.elastic.stress(F)

    def tangent(self, F: np.ndarray) -> np.ndarray:
        return self.elastic.tangent(F)

    def scaled(self, factor: float) -> Hyperelastic:
        return _ViscousNeoHooke(self.elastic.scaled(factor), factor * self.viscosity)

    def initial_state(self, shape: tuple[int, ...]) -> np.ndarray:
        return np.broadcast_to(np.eye(3), (*shape, 3, 3)).copy()

    def incremental(self, state: np.ndarray, dt: float) -> Hyperelastic:
        return _Incremental(self.elastic, state, self.viscosity / dt)

    def updated_state(self, F: np.ndarray, state: np.ndarray, dt: float) -> np.ndarray:
        return np.array(F, copy=True)


def _block_problem(law: Hyperelastic) -> tuple[Problem, SolidBody, np.ndarray]:
    """Plane-strain unit square: roller on x = 0 and y = 0, the top pulled, x = 1 free."""
    points, cells = distorted_block(n=2, seed=3)
    body = SolidBody(Region(points, cells), PlaneStrain(), law)
    x, y = points[:, 0], points[:, 1]
    prescribed = np.zeros(2 * len(points), dtype=bool)
    prescribed[0::2] = np.isclose(x, 0.0)
    prescribed[1::2] = np.isclose(y, 0.0) | np.isclose(y, 1.0)
    pattern = np.zeros(2 * len(points))
    pattern[1::2] = np.where(np.isclose(y, 1.0), 1.0, 0.0)
    problem = Problem(points, [body], [], prescribed, pattern, np.zeros(0, dtype=np.int64))
    return problem, body, np.flatnonzero(np.isclose(x, 1.0))


def _run(law: Hyperelastic, program: PistonProgram):
    problem, body, right = _block_problem(law)
    settings = NewtonSettings(residual_rtol=1e-12, residual_atol=1e-13, increment_atol=1e-12)
    stepping = SteppingSettings(initial_step=0.1, max_step=0.1)
    result = ramp(problem, program, make_linear_solver("superlu"), settings, stepping)
    assert result.converged, result.reason
    lateral = [1.0 + float(np.mean(rec.u[2 * right])) for rec in result.steps]
    return result, body, lateral


def _reference(elastic: NeoHooke, eta: float, times, loads) -> list[float]:
    """Backward Euler on the homogeneous state F = diag(a, 1 + load, 1): the root of the
    free side's traction P_11 + eta (a - a_n) / dt = 0 (a root, not an energy minimum,
    so that the reference is good to round-off, not to its square root)."""
    a_prev, out, t_prev = 1.0, [], 0.0
    for t, load in zip(times, loads, strict=True):
        dt, stretch = t - t_prev, 1.0 + load

        def traction(a: float, stretch: float = stretch, a_prev=a_prev, dt=dt) -> float:
            F = np.diag([a, stretch, 1.0])
            return float(elastic.stress(F)[0, 0]) + eta / dt * (a - a_prev)

        a = brentq(traction, 0.5, 1.5, xtol=1e-15, rtol=1e-15)
        out.append(a)
        a_prev, t_prev = a, t
    return out


def test_the_test_law_follows_the_protocol() -> None:
    law = _ViscousNeoHooke(NeoHooke.from_youngs(1.0, 0.3), ETA)
    assert isinstance(law, StatefulLaw)
    assert not isinstance(NeoHooke.from_youngs(1.0, 0.3), StatefulLaw)


def test_ramp_and_hold_match_backward_euler_of_the_homogeneous_state(record) -> None:
    """Each committed step's lateral stretch equals the 1D backward-Euler minimiser at the
    step's own time and duration (homogeneous: exact on a distorted quad9 mesh)."""
    elastic = NeoHooke.from_youngs(1.0, 0.3)
    program = PistonProgram((0.0, 1.0, 4.0), (0.0, 0.2, 0.2))
    result, _, lateral = _run(_ViscousNeoHooke(elastic, ETA), program)
    times = [rec.time for rec in result.steps]
    loads = [rec.load for rec in result.steps]
    assert times == sorted(times) and times[-1] == pytest.approx(4.0, abs=1e-12)
    assert any(t > 1.0 for t in times), "the hold was stepped"
    expected = _reference(elastic, ETA, times, loads)
    error = max(abs(a - b) for a, b in zip(lateral, expected, strict=True))
    record("stateful law: ramp-hold against 1D backward Euler", f"{error:.1e}",
           "homogeneous root", "1e-9", "exact on a patch; Newton tolerance 1e-12")  # fmt: skip
    assert error < 1e-9
    # The lateral contraction creeps during the hold towards the elastic one.
    elastic_only = _run(elastic, PistonProgram.ramp(0.2))[2][-1]
    hold = [a for a, t in zip(lateral, times, strict=True) if t >= 1.0]
    assert hold[0] > hold[-1] > elastic_only
    assert np.all(np.diff(hold) < 0.0)


def test_without_viscosity_the_law_is_the_elastic_one() -> None:
    elastic = NeoHooke.from_youngs(1.0, 0.3)
    program = PistonProgram((0.0, 1.0, 2.0), (0.0, 0.2, 0.2))
    viscous = _run(_ViscousNeoHooke(elastic, 0.0), program)[2][-1]
    plain = _run(elastic, program)[2][-1]
    assert viscous == pytest.approx(plain, abs=1e-12)


def test_state_is_committed_at_the_next_step_and_restored_with_a_snapshot() -> None:
    law = _ViscousNeoHooke(NeoHooke.from_youngs(1.0, 0.3), ETA)
    problem, body, _ = _block_problem(law)
    assert body.stateful and problem.stateful
    u1 = np.zeros(problem.n_dofs)
    u1[problem.free_dofs] = 1e-2 * np.random.default_rng(1).normal(size=problem.n_free)
    problem.begin_step(np.zeros(problem.n_dofs), 0.1)  # first step: nothing to commit
    assert np.allclose(body.state, np.eye(3))
    saved = problem.snapshot()
    problem.begin_step(u1, 0.3)  # commits the state reached at u1
    assert problem.time == pytest.approx(0.3)
    assert np.allclose(body.state, body.deformation_gradient(u1))
    problem.restore(saved)  # a cut-back
    assert problem.time == pytest.approx(0.1)
    assert np.allclose(body.state, np.eye(3))


def test_a_stateless_body_has_no_state() -> None:
    problem, body, _ = _block_problem(NeoHooke.from_youngs(1.0, 0.3))
    assert not body.stateful and body.state is None and not problem.stateful
    problem.begin_step(np.zeros(problem.n_dofs), 1.0)
    assert body.save_state() is None


def test_mixed_formulation_refuses_a_stateful_law() -> None:
    points, cells = distorted_block(n=1)
    law = _ViscousNeoHooke(NeoHooke.from_youngs(1.0, 0.3), ETA)
    with pytest.raises(TypeError, match="history-dependent"):
        SolidBody(Region(points, cells), PlaneStrain(), law, formulation="mixed")


def test_nodal_stress_of_a_stateful_body_is_its_gauss_point_stress() -> None:
    """Homogeneous state: every node gets the (uniform) stress of the incremental law."""
    law = _ViscousNeoHooke(NeoHooke.from_youngs(1.0, 0.3), ETA)
    problem, body, _ = _block_problem(law)
    points = problem.points
    u = np.zeros(problem.n_dofs)
    u[0::2], u[1::2] = -0.02 * points[:, 0], 0.1 * points[:, 1]
    problem.begin_step(np.zeros(problem.n_dofs), 0.5)
    sigma = body.cauchy_stress_at_nodes(u, len(points))
    F = np.diag([0.98, 1.1, 1.0])
    P = NeoHooke.from_youngs(1.0, 0.3).stress(F) + ETA / 0.5 * (F - np.eye(3))
    expected = P @ F.T / np.linalg.det(F)
    assert np.allclose(sigma, expected, atol=1e-12)
