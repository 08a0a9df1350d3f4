"""PCHIP pieces for many curves at once, elementwise in numpy: the node slopes (the
Fritsch-Carlson weighted harmonic mean, scipy's one-sided end slopes) and the cubic
Hermite piece and its derivative. The master surface's numpy inverse and forward
interpolation are made of these (:mod:`confiner.curves._surface_interpolate`)."""

from __future__ import annotations

import numpy as np


def edge_slopes(h0: np.ndarray, h1: np.ndarray, m0: np.ndarray, m1: np.ndarray) -> np.ndarray:
    """:func:`confiner.curves._pchip._edge_slope`, elementwise."""
    d = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    d = np.where(np.sign(d) != np.sign(m0), 0.0, d)
    clip = (np.sign(m0) != np.sign(m1)) & (np.abs(d) > 3.0 * np.abs(m0))
    return np.where(clip, 3.0 * m0, d)


def slopes_rows(h: np.ndarray, m: np.ndarray) -> np.ndarray:
    """PCHIP node slopes of many curves at once (one per row): spacings ``h`` and
    secants ``m`` of shape (n, N - 1) give slopes (n, N), as :func:`pchip_slopes`."""
    n, k = m.shape
    if k == 1:
        return np.repeat(m, 2, axis=1)
    d = np.empty((n, k + 1))
    w1, w2 = 2.0 * h[:, 1:] + h[:, :-1], h[:, 1:] + 2.0 * h[:, :-1]
    ma, mb = m[:, :-1], m[:, 1:]
    flat = (np.sign(mb) != np.sign(ma)) | (mb == 0.0) | (ma == 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        harmonic = (w1 / ma + w2 / mb) / (w1 + w2)
        d[:, 1:-1] = np.where(flat, 0.0, 1.0 / harmonic)
    d[:, 0] = edge_slopes(h[:, 0], h[:, 1], m[:, 0], m[:, 1])
    d[:, -1] = edge_slopes(h[:, -1], h[:, -2], m[:, -1], m[:, -2])
    return d


def hermite(
    t: np.ndarray, h: np.ndarray, y0: np.ndarray, y1: np.ndarray, d0: np.ndarray, d1: np.ndarray
) -> np.ndarray:
    t2, t3 = t * t, t * t * t
    return (
        (2 * t3 - 3 * t2 + 1) * y0
        + (t3 - 2 * t2 + t) * h * d0
        + (-2 * t3 + 3 * t2) * y1
        + (t3 - t2) * h * d1
    )


def hermite_slope(
    t: np.ndarray, h: np.ndarray, y0: np.ndarray, y1: np.ndarray, d0: np.ndarray, d1: np.ndarray
) -> np.ndarray:
    t2 = t * t
    return (
        (6 * t2 - 6 * t) / h * y0
        + (3 * t2 - 4 * t + 1) * d0
        + (-6 * t2 + 6 * t) / h * y1
        + (3 * t2 - 2 * t) * d1
    )


def node_slope(
    p: np.ndarray,
    n: int | np.ndarray,
    la: np.ndarray,
    lb: np.ndarray,
    lc: np.ndarray,
    ld: np.ndarray,
    xa: np.ndarray,
    xb: np.ndarray,
    xc: np.ndarray,
    xd: np.ndarray,
    *,
    left: bool,
) -> np.ndarray:
    """PCHIP slope d x / d lambda_d at node ``p`` of the inverse, from the nodes
    k-1, k, k+1, k+2 (``a, b, c, d``); ``p`` is k (``left``) or k+1.

    PCHIP's slopes do not depend on the direction the nodes are listed in, so the
    nodes are taken in ratio order (lambda_d decreasing, negative spacings). ``n`` is
    the number of nodes, one for all queries or one per query.
    """
    if left:  # neighbours of k: a (p-1), b (p), c (p+1), d (p+2)
        lm, l0, l1, xm, x0, x1 = la, lb, lc, xa, xb, xc
        l2, x2 = ld, xd
    else:  # neighbours of k+1: b (p-1), c (p), d (p+1); a is p-2
        lm, l0, l1, xm, x0, x1 = lb, lc, ld, xb, xc, xd
        l2, x2 = la, xa
    if isinstance(n, int | np.integer) and n == 2:
        return (xc - xb) / (lc - lb)
    hl, hr = l0 - lm, l1 - l0
    ml, mr = (x0 - xm) / hl, (x1 - x0) / hr
    w1, w2 = 2.0 * hr + hl, hr + 2.0 * hl
    flat = (np.sign(mr) != np.sign(ml)) | (mr == 0.0) | (ml == 0.0)
    interior = np.where(flat, 0.0, (w1 + w2) / (w1 / ml + w2 / mr))
    if left:  # node 0: the left edge, from nodes 0, 1, 2 = b, c, d
        h2 = l2 - l1
        edge = edge_slopes(hr, h2, mr, (x2 - x1) / h2)
        out = np.where(p == 0, edge, interior)
    else:
        h2 = lm - l2  # node n-1: the right edge, from nodes n-1, n-2, n-3 = c, b, a
        edge = edge_slopes(hl, h2, ml, (xm - x2) / h2)
        out = np.where(p == n - 1, edge, interior)
    # Two nodes (a query whose usable nodes end at a foot, see SurfaceCore): the secant.
    return np.where(n == 2, (xc - xb) / (lc - lb), out)
