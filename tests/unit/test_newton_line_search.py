"""Newton's line search never evaluates forces at a state whose energy is infinite."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from confiner.solver import NewtonSettings, make_linear_solver, newton_solve


@dataclass
class _Energy:
    total: float


class _OneDofProblem:
    """E(q) = (q - 0.3)^2 + 0.1 (q - 0.3)^4 for q < 0.6 and +inf beyond, as for an element
    inverted at a Gauss point between the 5x5 validity samples (J <= 0 there, J > 0 at
    every sample). The tangent is a quarter of the true one, so the first full Newton
    step from q = 0 lands at q ~ 0.75, where the energy is infinite."""

    roundoff_floor = 0.0

    def __init__(self) -> None:
        self.forces_at_infinite_energy = 0

    def displacement(self, q: np.ndarray, load: float) -> np.ndarray:
        return q.copy()

    def min_jacobian(self, u: np.ndarray) -> float:
        return 1.0  # the sample grid sees nothing wrong

    def energy(self, u: np.ndarray) -> _Energy:
        d = float(u[0]) - 0.3
        return _Energy(d**2 + 0.1 * d**4 if d < 0.3 else np.inf)

    def gradient(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if not np.isfinite(self.energy(u).total):
            self.forces_at_infinite_energy += 1
        d = float(u[0]) - 0.3
        return np.array([2.0 * d + 0.4 * d**3]), np.array([1.0])

    def tangent(self, u: np.ndarray, geometric: bool = True) -> sp.csr_matrix:
        d = float(u[0]) - 0.3
        return sp.csr_matrix(np.array([[0.4 * (2.0 + 1.2 * d**2)]]))


def test_trials_with_infinite_energy_are_rejected_before_forces_are_evaluated() -> None:
    problem = _OneDofProblem()
    result = newton_solve(
        problem,  # type: ignore[arg-type]
        np.zeros(1),
        1.0,
        make_linear_solver("superlu"),
        # Loose tolerances: the deliberately wrong tangent converges only linearly, and
        # near E = 0 the line search's round-off allowance (1e-12) would let it wander.
        NewtonSettings(residual_atol=1e-4, increment_atol=1e-4, max_iterations=60),
    )
    assert result.converged, result.reason
    assert abs(result.q[0] - 0.3) < 1e-4
    # The trial at q ~ 0.75 (infinite energy) was halved away without a force
    # evaluation: the old line search computed the residual there (NaN stresses).
    assert problem.forces_at_infinite_energy == 0
