"""Projected Newton that crawls along a soft mode hands over to the shifted exact tangent.

A two-DOF energy whose exact tangent is indefinite along d = (q1 - q2)/sqrt(2) on the
way to the minimum, and whose convexified tangent (as a Gauss-point projection can be)
is far stiffer along d than the exact one is anywhere: projected Newton's steps are then
~1/1000 of the way, each accepted at full length (the crawl of a very soft cell pinched
at its rim, issue 20). After ``crawl_steps`` such steps the solver takes the exact
tangent shifted just enough to be positive definite.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import scipy.sparse as sp

from confiner.solver import NewtonSettings, make_linear_solver, newton_solve

ROTATION = np.array([[1.0, 1.0], [1.0, -1.0]]) / np.sqrt(2.0)  # q = ROTATION @ (s, d)


@dataclass
class _Energy:
    total: float


class _SoftModeProblem:
    """E = s^2 + d^4 / 4 - 0.025 d^2 - 0.01 d, in q = ROTATION (s, d)."""

    roundoff_floor = 0.0

    def displacement(self, q: np.ndarray, load: float) -> np.ndarray:
        return q.copy()

    def min_jacobian(self, u: np.ndarray) -> float:
        return 1.0

    def _sd(self, u: np.ndarray) -> tuple[float, float]:
        s, d = ROTATION.T @ u
        return float(s), float(d)

    def energy(self, u: np.ndarray) -> _Energy:
        s, d = self._sd(u)
        return _Energy(s**2 + d**4 / 4 - 0.025 * d**2 - 0.01 * d)

    def gradient(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        s, d = self._sd(u)
        return ROTATION @ np.array([2 * s, d**3 - 0.05 * d - 0.01]), np.array([1.0, 1.0])

    def tangent(self, u: np.ndarray, geometric: bool = True, convex: bool = False):
        _, d = self._sd(u)
        curvature = 3 * d**2 - 0.05
        if convex and curvature < 0:
            curvature = 1e3  # the over-stiff projection
        return sp.csr_matrix(ROTATION @ np.diag([2.0, curvature]) @ ROTATION.T)


def _solve(settings: NewtonSettings):  # type: ignore[no-untyped-def]
    return newton_solve(
        _SoftModeProblem(),  # type: ignore[arg-type]
        np.zeros(2),
        1.0,
        make_linear_solver("superlu"),
        settings,
    )


def test_the_shifted_exact_tangent_ends_the_crawl() -> None:
    result = _solve(NewtonSettings(residual_atol=1e-10, max_iterations=50))
    assert result.converged
    assert result.iterations <= 20
    assert result.convexified == 5  # the crawl it detected, then shifted exact steps
    s, d = ROTATION.T @ result.q
    assert s == pytest.approx(0.0, abs=1e-10)
    assert d**3 - 0.05 * d - 0.01 == pytest.approx(0.0, abs=1e-10)


def test_projected_newton_alone_crawls() -> None:
    result = _solve(NewtonSettings(residual_atol=1e-10, max_iterations=50, crawl_steps=0))
    assert not result.converged
    assert result.reason == "too many iterations"
    assert result.convexified == 50
