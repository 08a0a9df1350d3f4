"""Chord steps (the last factorisation reused) reach the same minimiser as Newton."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import scipy.sparse as sp

from confiner.solver import NewtonSettings, make_linear_solver, newton_solve


@dataclass
class _Energy:
    total: float


class _QuarticProblem:
    """E(q) = sum(q^2 / 2 + c q^4 / 4) - b.q on a chain of springs (a smooth convex energy)."""

    roundoff_floor = 0.0

    def __init__(self, n: int, b_scale: float) -> None:
        rng = np.random.default_rng(3)
        self.b = b_scale * rng.normal(size=n)
        self.c = 0.5 + rng.random(n)
        self.L = sp.diags([-0.5, 2.0, -0.5], [-1, 0, 1], shape=(n, n)).tocsr()
        self.tangents = 0

    def displacement(self, q: np.ndarray, load: float) -> np.ndarray:
        return q.copy()

    def min_jacobian(self, u: np.ndarray) -> float:
        return 1.0

    def energy(self, u: np.ndarray) -> _Energy:
        return _Energy(float(0.5 * u @ (self.L @ u) + np.sum(self.c * u**4) / 4 - self.b @ u))

    def gradient(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        R = self.L @ u + self.c * u**3 - self.b
        return R, self.L @ u + self.c * u**3

    def tangent(self, u: np.ndarray, geometric: bool = True) -> sp.csr_matrix:
        self.tangents += 1
        return (self.L + sp.diags(3.0 * self.c * u**2)).tocsr()


@pytest.mark.parametrize("name", ["superlu", "auto"])
def test_a_re_solve_after_a_small_change_uses_chord_steps(name: str) -> None:
    settings = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10)
    solver = make_linear_solver(name)
    first = _QuarticProblem(50, 1.0)
    start = newton_solve(first, np.zeros(50), 1.0, solver, settings)  # type: ignore[arg-type]
    assert start.converged and start.chord_steps == 0
    # A small change of the problem (as a multiplier update is), re-solved both ways.
    changed = _QuarticProblem(50, 1.0)
    changed.b = first.b * (1.0 + 1e-3)
    chord = newton_solve(changed, start.q, 1.0, solver, settings, chord=True)  # type: ignore[arg-type]
    fresh = _QuarticProblem(50, 1.0)
    fresh.b = changed.b
    newton = newton_solve(fresh, start.q, 1.0, make_linear_solver(name), settings)  # type: ignore[arg-type]
    assert chord.converged and newton.converged
    assert chord.chord_steps >= 1
    assert chord.iterations < newton.iterations  # fewer factorisations
    assert changed.tangents == chord.iterations
    assert np.allclose(chord.q, newton.q, rtol=0, atol=1e-10)


def test_chord_steps_stop_when_they_contract_slowly() -> None:
    """A big change: the old factorisation contracts poorly, so Newton takes over."""
    settings = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10)
    solver = make_linear_solver("superlu")
    first = _QuarticProblem(50, 0.1)
    start = newton_solve(first, np.zeros(50), 1.0, solver, settings)  # type: ignore[arg-type]
    changed = _QuarticProblem(50, 3.0)  # far stronger load: the tangent changes a lot
    chord = newton_solve(changed, start.q, 1.0, solver, settings, chord=True)  # type: ignore[arg-type]
    assert chord.converged
    assert chord.chord_steps <= 2
    R, _ = changed.gradient(chord.q)
    assert np.linalg.norm(R) < 1e-10
