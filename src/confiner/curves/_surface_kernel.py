"""The inverse of a master surface, one query at a time, compiled with numba.

The same arithmetic as :meth:`confiner.curves._surface_interpolate.SurfaceCore.inverse`
(its numpy form, which runs without numba and which a unit test compares with this
one to round-off): the lambda_d of every ratio node at the query's second-axis
coordinate (the cubic of its interval), then the 1D inverse PCHIP through them
(Fritsch-Carlson slopes, scipy's end slopes), evaluated on the query's piece.
"""

from __future__ import annotations

import math

import numpy as np

from confiner._jit import jit


@jit
def _sign(a: float) -> float:
    if a > 0.0:
        return 1.0
    if a < 0.0:
        return -1.0
    return 0.0


@jit
def _edge(h0: float, h1: float, m0: float, m1: float) -> float:
    d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    if _sign(d) != _sign(m0):
        return 0.0
    if _sign(m0) != _sign(m1) and abs(d) > 3.0 * abs(m0):
        return 3.0 * m0
    return d


@jit
def _slope(u: np.ndarray, v: np.ndarray, p: int) -> float:
    """PCHIP slope at node ``p`` of the nodes ``(u, v)``, ``u`` ascending."""
    n = len(u)
    if n == 2:
        return (v[1] - v[0]) / (u[1] - u[0])
    if p == 0:
        h0, h1 = u[1] - u[0], u[2] - u[1]
        return _edge(h0, h1, (v[1] - v[0]) / h0, (v[2] - v[1]) / h1)
    if p == n - 1:
        h0, h1 = u[n - 1] - u[n - 2], u[n - 2] - u[n - 3]
        return _edge(h0, h1, (v[n - 1] - v[n - 2]) / h0, (v[n - 2] - v[n - 3]) / h1)
    hl, hr = u[p] - u[p - 1], u[p + 1] - u[p]
    ml, mr = (v[p] - v[p - 1]) / hl, (v[p + 1] - v[p]) / hr
    if _sign(mr) != _sign(ml) or mr == 0.0 or ml == 0.0:
        return 0.0
    w1, w2 = 2.0 * hr + hl, hr + 2.0 * hl
    return (w1 + w2) / (w1 / ml + w2 / mr)


@jit
def inverse_kernel(
    lam: np.ndarray,
    yq: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    coef: np.ndarray,
    extrapolate: bool,
    out_x: np.ndarray,
    out_slope: np.ndarray,
    out_inside: np.ndarray,
    out_y_inside: np.ndarray,
    out_lo: np.ndarray,
    out_hi: np.ndarray,
    out_no_widening: np.ndarray,
    no_widening: float,
) -> None:
    """Fill the outputs for every query (see ``SurfaceCore.inverse`` for their meaning).

    ``coef[j, power, i]`` is the cubic in ``t`` of ratio node ``i`` on axis interval
    ``j``; ``x`` ascending log10 ratios, ``y`` ascending axis coordinates. Nodes with
    lambda_d <= 1 + ``no_widening`` are a foot: the inverse uses the nodes down to the
    first of them, and a lambda_d in the foot is out of range.
    """
    n_x, n_y = len(x), len(y)
    u = np.empty(n_x)  # lambda_d at the nodes, ascending (soft node last)
    v = np.empty(n_x)
    for i in range(n_x):
        v[i] = x[n_x - 1 - i]
    for q in range(len(lam)):
        yy, ll = yq[q], lam[q]
        out_no_widening[q] = False
        if not (yy >= y[0] and yy <= y[n_y - 1]):
            out_x[q] = out_slope[q] = out_lo[q] = out_hi[q] = math.nan
            out_inside[q] = out_y_inside[q] = False
            continue
        j = 0
        while j < n_y - 2 and yy >= y[j + 1]:
            j += 1
        t = (yy - y[j]) / (y[j + 1] - y[j])
        for i in range(n_x):
            u[n_x - 1 - i] = ((coef[j, 3, i] * t + coef[j, 2, i]) * t + coef[j, 1, i]) * t + coef[
                j, 0, i
            ]
        n_foot = 0
        while n_foot < n_x and u[n_foot] <= 1.0 + no_widening:
            n_foot += 1
        foot = n_foot > 0
        start = min(max(n_foot - 1, 0), n_x - 2)
        us, vs = u[start:], v[start:]
        n_use = n_x - start
        lo, hi = us[0], us[n_use - 1]
        out_lo[q], out_hi[q], out_y_inside[q] = lo, hi, True
        if ll != ll:  # NaN lambda_d
            out_x[q] = out_slope[q] = math.nan
            out_inside[q] = False
            continue
        in_foot = foot and ll <= 1.0 + no_widening
        out_no_widening[q] = in_foot
        p = 0
        while p < n_use - 2 and ll >= us[p + 1]:
            p += 1
        inside = lo <= ll <= hi and not in_foot
        out_inside[q] = inside
        if inside:
            h = us[p + 1] - us[p]
            tt = (ll - us[p]) / h
            d0, d1 = _slope(us, vs, p), _slope(us, vs, p + 1)
            t2, t3 = tt * tt, tt * tt * tt
            out_x[q] = (
                (2 * t3 - 3 * t2 + 1) * vs[p]
                + (t3 - 2 * t2 + tt) * h * d0
                + (-2 * t3 + 3 * t2) * vs[p + 1]
                + (t3 - t2) * h * d1
            )
            out_slope[q] = (
                (6 * t2 - 6 * tt) / h * vs[p]
                + (3 * t2 - 4 * tt + 1) * d0
                + (-6 * t2 + 6 * tt) / h * vs[p + 1]
                + (3 * t2 - 2 * tt) * d1
            )
        else:
            stiff = ll < lo or in_foot
            end = 0 if stiff else n_use - 1
            d = _slope(us, vs, end)
            out_slope[q] = d
            beyond = extrapolate and not (stiff and foot)  # never beyond a foot
            out_x[q] = vs[end] + d * (ll - us[end]) if beyond else math.nan
