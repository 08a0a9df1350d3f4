"""Monotone piecewise-cubic Hermite interpolation (PCHIP) in plain numpy.

The same interpolant as :class:`scipy.interpolate.PchipInterpolator` (Fritsch and
Carlson's weighted-harmonic-mean slopes, scipy's one-sided three-point end slopes;
a unit test compares both to round-off), written here so that a look-up needs only
numpy: importing scipy.interpolate takes most of a single-cell identification's
start-up time.
"""

from __future__ import annotations

import numpy as np


def _edge_slope(h0: float, h1: float, m0: float, m1: float) -> float:
    d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if np.sign(d) != np.sign(m0):
        return 0.0
    if np.sign(m0) != np.sign(m1) and abs(d) > 3.0 * abs(m0):
        return 3.0 * m0
    return float(d)


def pchip_slopes(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Node slopes of the monotone interpolant through ``(x, y)``, ``x`` increasing."""
    h = np.diff(x)
    m = np.diff(y) / h
    if len(x) == 2:
        return np.full(2, m[0])
    d = np.zeros_like(y)
    w1, w2 = 2.0 * h[1:] + h[:-1], h[1:] + 2.0 * h[:-1]
    flat = (np.sign(m[1:]) != np.sign(m[:-1])) | (m[1:] == 0.0) | (m[:-1] == 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        harmonic = (w1 / m[:-1] + w2 / m[1:]) / (w1 + w2)
        d[1:-1] = np.where(flat, 0.0, 1.0 / harmonic)
    d[0] = _edge_slope(h[0], h[1], m[0], m[1])
    d[-1] = _edge_slope(h[-1], h[-2], m[-1], m[-2])
    return d


class Pchip:
    """A PCHIP interpolant; NaN outside ``[x[0], x[-1]]``.

    Parameters
    ----------
    x, y : array_like
        Nodes (strictly increasing ``x``, at least two) and values.

    Examples
    --------
    >>> f = Pchip([0.0, 1.0, 2.0], [0.0, 1.0, 1.5])
    >>> float(f(1.0)), bool(np.isnan(f(3.0)))
    (1.0, True)
    """

    def __init__(self, x: np.ndarray | list[float], y: np.ndarray | list[float]) -> None:
        self.x = np.asarray(x, dtype=float)
        self.y = np.asarray(y, dtype=float)
        if self.x.ndim != 1 or len(self.x) < 2 or not np.all(np.diff(self.x) > 0):
            raise ValueError("PCHIP needs at least two nodes with strictly increasing x")
        self.d = pchip_slopes(self.x, self.y)

    def _locate(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        inside = (q >= self.x[0]) & (q <= self.x[-1])
        k = np.clip(np.searchsorted(self.x, q, side="right") - 1, 0, len(self.x) - 2)
        h = self.x[k + 1] - self.x[k]
        t = (q - self.x[k]) / h
        return inside, k, h, t

    def __call__(self, q: np.ndarray | float) -> np.ndarray:
        """Values at ``q`` (NaN outside the nodes' range)."""
        q = np.asarray(q, dtype=float)
        inside, k, h, t = self._locate(q)
        t2, t3 = t * t, t * t * t
        value = (
            (2 * t3 - 3 * t2 + 1) * self.y[k]
            + (t3 - 2 * t2 + t) * h * self.d[k]
            + (-2 * t3 + 3 * t2) * self.y[k + 1]
            + (t3 - t2) * h * self.d[k + 1]
        )
        return np.where(inside, value, np.nan)

    def slope(self, q: np.ndarray | float) -> np.ndarray:
        """First derivative at ``q`` (NaN outside the nodes' range)."""
        q = np.asarray(q, dtype=float)
        inside, k, h, t = self._locate(q)
        t2 = t * t
        value = (
            (6 * t2 - 6 * t) / h * self.y[k]
            + (3 * t2 - 4 * t + 1) * self.d[k]
            + (-6 * t2 + 6 * t) / h * self.y[k + 1]
            + (3 * t2 - 2 * t) * self.d[k + 1]
        )
        return np.where(inside, value, np.nan)
