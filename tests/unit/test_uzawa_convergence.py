"""The final Uzawa loop: its two-sided stopping measure and its Anderson acceleration."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.contact._terms import kkt_residual
from confiner.solver._anderson import AndersonMixer


def test_kkt_residual_counts_penetration_and_pressure_on_open_gaps() -> None:
    penalty = np.full(5, 10.0)
    gap = np.array([0.3, -2e-3, 1e-3, -1e-3, 0.0])
    multiplier = np.array([0.0, 0.0, 5e-3, 0.2, 0.4])
    r = kkt_residual(gap, penalty, multiplier)
    # open and unloaded: fine; penetrating without pressure: its depth; a pressure on
    # an open gap: the smaller of the gap and lambda/p (the pressure's release step);
    # penetrating under pressure: its depth; closed under pressure: complementary.
    np.testing.assert_allclose(r, [0.0, 2e-3, 5e-4, 1e-3, 0.0])
    # It is the size of the next Uzawa step |<lambda - p g>_+ - lambda| / p.
    step = np.abs(np.maximum(multiplier - penalty * gap, 0.0) - multiplier) / penalty
    np.testing.assert_allclose(r, step, atol=1e-15)


def _contraction(n: int, rate: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """x <- M x + b with spectral radius ``rate`` (symmetric, eigenvalues in [-rate, rate])."""
    rng = np.random.default_rng(seed)
    Q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    eig = np.linspace(-0.3 * rate, rate, n)
    return Q @ np.diag(eig) @ Q.T, rng.normal(size=n)


def _iterations(depth: int, M: np.ndarray, b: np.ndarray, tol: float) -> int:
    exact = np.linalg.solve(np.eye(len(b)) - M, b)
    mixer = AndersonMixer(depth, np.ones(len(b)))
    x = np.zeros(len(b))
    for k in range(1, 2000):
        x = mixer.mix(x, M @ x + b)
        if np.abs(x - exact).max() < tol:
            return k
    raise AssertionError("no convergence")


def test_depth_zero_is_the_plain_iteration() -> None:
    M, b = _contraction(8, 0.5)
    mixer = AndersonMixer(0, np.ones(8))
    x = np.arange(8.0)
    for _ in range(3):
        expected = M @ x + b
        x = mixer.mix(x, expected)
        np.testing.assert_array_equal(x, expected)


@pytest.mark.parametrize("rate", [0.84, 0.97])
def test_anderson_beats_plain_uzawa_on_a_slow_linear_contraction(rate: float) -> None:
    """The final Uzawa loop is a linear contraction once the active set is fixed
    (measured 0.84 per update on the default model): a depth-5 history converges
    in a fraction of the plain iterations (12 modes, error 1e-10: measured 129 vs
    34 updates at 0.84, 789 vs 66 at 0.97)."""
    M, b = _contraction(12, rate)
    plain = _iterations(0, M, b, 1e-10)
    accelerated = _iterations(5, M, b, 1e-10)
    assert plain > 100
    assert accelerated < plain / 3


def test_scale_weights_the_least_squares_problem() -> None:
    """Rescaling the unknowns and the weights together leaves the iterates unchanged."""
    M, b = _contraction(6, 0.9, seed=3)
    s = np.array([1.0, 10.0, 100.0, 1.0, 0.1, 5.0])
    a = AndersonMixer(3, np.ones(6))
    c = AndersonMixer(3, 1.0 / s)
    x = np.zeros(6)
    y = np.zeros(6)
    S, Si = np.diag(s), np.diag(1.0 / s)
    for _ in range(6):
        x = a.mix(x, M @ x + b)
        y = c.mix(y, S @ (M @ (Si @ y) + b))
        np.testing.assert_allclose(y, s * x, rtol=1e-8, atol=1e-10)
