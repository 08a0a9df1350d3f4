"""Observed order of convergence and Richardson extrapolation from three meshes."""

from __future__ import annotations

import math
from collections.abc import Sequence


def richardson(h: Sequence[float], f: Sequence[float]) -> tuple[float, float]:
    """Observed order p and extrapolated value from three (h, f) pairs, h decreasing.

    Fits f(h) = f_inf + c h^p through the three points (p by bisection on
    (f1 - f2) / (f2 - f3) = (h1^p - h2^p) / (h2^p - h3^p), p in [0.2, 8]).
    Returns ``(nan, f3)`` when the sequence is not monotone (no such p): the
    finest value is then the best estimate and no order is claimed.

    Examples
    --------
    >>> p, f = richardson([0.4, 0.2, 0.1], [1 + 0.4**2, 1 + 0.2**2, 1 + 0.1**2])
    >>> round(p, 6), round(f, 9)
    (2.0, 1.0)
    """
    (h1, h2, h3), (f1, f2, f3) = h, f
    if f2 == f3 or (f1 - f2) * (f2 - f3) <= 0:
        return float("nan"), float(f3)
    target = (f1 - f2) / (f2 - f3)

    def g(p: float) -> float:
        return (h1**p - h2**p) / (h2**p - h3**p) - target

    lo, hi = 0.2, 8.0
    if g(lo) * g(hi) > 0:
        return float("nan"), float(f3)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(lo) * g(mid) <= 0:
            hi = mid
        else:
            lo = mid
    p = 0.5 * (lo + hi)
    c = (f2 - f3) / (h2**p - h3**p)
    return p, float(f3 - c * h3**p)


def mesh_size(n_nodes: int) -> float:
    """Representative element size of a 2D mesh, h ~ N^(-1/2)."""
    return 1.0 / math.sqrt(n_nodes)
