"""The numpy PCHIP against scipy's PchipInterpolator (same algorithm: round-off)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from confiner.curves._pchip import Pchip


@pytest.mark.parametrize(
    "y",
    [
        lambda x: 1.0 + 1.2 / (1.0 + 3.0 * (10.0**x) ** 0.6),  # a master curve's shape
        lambda x: np.sin(3 * x),  # non-monotone: flat slopes at the extrema
        lambda x: np.where(x < 0.3, 0.0, x),  # zero secant slopes
    ],
)
def test_values_and_slopes_equal_scipy(y):
    rng = np.random.default_rng(3)
    x = np.sort(np.concatenate([[-2.0, 2.0], rng.uniform(-2, 2, 25)]))
    ref = PchipInterpolator(x, y(x), extrapolate=False)
    ours = Pchip(x, y(x))
    q = np.concatenate([x, rng.uniform(-2, 2, 500)])
    scale = np.abs(y(x)).max() + 1.0
    # Algebraic identity of two implementations of one formula: round-off only.
    np.testing.assert_allclose(ours(q), ref(q), rtol=0, atol=1e-13 * scale)
    np.testing.assert_allclose(ours.slope(q), ref.derivative()(q), rtol=0, atol=1e-11 * scale)


def test_two_nodes_and_outside():
    f = Pchip([0.0, 2.0], [1.0, 3.0])
    assert f(1.0) == pytest.approx(2.0) and f.slope(0.5) == pytest.approx(1.0)
    assert np.isnan(f(-0.1)) and np.isnan(f.slope(2.1))
    with pytest.raises(ValueError, match="increasing"):
        Pchip([0.0, 0.0], [1.0, 2.0])
