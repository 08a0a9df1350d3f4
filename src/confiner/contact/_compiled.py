"""Compiled closest-point projection onto the C1 master curve (numba, optional).

Same algorithm as the numpy path of :func:`confiner.contact._curve._project`
(two nearest chords, six safeguarded Newton steps on (p - c(xi)) . c'(xi) = 0 on
each, the nearer result kept) and of the polyline distance of
:mod:`confiner.contact._mortar`, as one loop per point instead of ~40 numpy
passes over (points x candidates x 7) arrays per call.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from confiner._jit import jit

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@jit
def _weights_at(xi, has_prev, has_next, w, dw, d2w):
    """Weights of the 7 control nodes at xi and their xi-derivatives (see _edge_weights)."""
    L0 = 2.0 * (xi - 0.5) * (xi - 1.0)
    L1 = -4.0 * xi * (xi - 1.0)
    L2 = 2.0 * xi * (xi - 0.5)
    bub = xi * xi * xi - 1.5 * xi * xi + 0.5 * xi
    dbub = 3.0 * xi * xi - 3.0 * xi + 0.5
    d2bub = 6.0 * xi - 3.0
    pa = 2.0 * bub * (1.0 - xi) * has_prev
    dpa = 2.0 * (dbub * (1.0 - xi) - bub) * has_prev
    d2pa = 2.0 * (d2bub * (1.0 - xi) - 2.0 * dbub) * has_prev
    pb = 2.0 * bub * xi * has_next
    dpb = 2.0 * (dbub * xi + bub) * has_next
    d2pb = 2.0 * (d2bub * xi + 2.0 * dbub) * has_next
    _combine(L0, L1, L2, pa, pb, w)
    _combine(4.0 * xi - 3.0, -8.0 * xi + 4.0, 4.0 * xi - 1.0, dpa, dpb, dw)
    _combine(4.0, -8.0, 4.0, d2pa, d2pb, d2w)


@jit
def _combine(l0, l1, l2, a, b, out):
    out[0] = 0.5 * a
    out[1] = -2.0 * a
    out[2] = l0 + 3.0 * a - 0.5 * b
    out[3] = l1 - 2.0 * a + 2.0 * b
    out[4] = l2 + 0.5 * a - 3.0 * b
    out[5] = 2.0 * b
    out[6] = -0.5 * b


@jit
def _chord_parameter(px, py, ax, ay, ex, ey):
    """Clipped parameter of the closest point of the chord a + t e, and the squared distance."""
    t = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)
    t = min(max(t, 0.0), 1.0)
    dx = px - ax - t * ex
    dy = py - ay - t * ey
    return t, dx * dx + dy * dy


@jit
def _project_points(points, P_all, has_prev, has_next, seg_out, xi_out):
    n_s = P_all.shape[0]
    k = min(2, n_s)
    w = np.empty(7)
    dw = np.empty(7)
    d2w = np.empty(7)
    for i in range(points.shape[0]):
        px = points[i, 0]
        py = points[i, 1]
        best = np.full(2, math.inf)
        cand = np.zeros(2, dtype=np.int64)
        start = np.zeros(2)
        for s in range(n_s):
            ax = P_all[s, 2, 0]
            ay = P_all[s, 2, 1]
            t, d2 = _chord_parameter(px, py, ax, ay, P_all[s, 4, 0] - ax, P_all[s, 4, 1] - ay)
            if d2 < best[0]:
                best[1] = best[0]
                cand[1] = cand[0]
                start[1] = start[0]
                best[0] = d2
                cand[0] = s
                start[0] = t
            elif d2 < best[1]:
                best[1] = d2
                cand[1] = s
                start[1] = t
        nearest = math.inf
        for c in range(k):
            s = cand[c]
            xi = start[c]
            for _ in range(6):
                _weights_at(xi, has_prev[s], has_next[s], w, dw, d2w)
                cx = 0.0
                cy = 0.0
                dcx = 0.0
                dcy = 0.0
                d2cx = 0.0
                d2cy = 0.0
                for j in range(7):
                    cx += w[j] * P_all[s, j, 0]
                    cy += w[j] * P_all[s, j, 1]
                    dcx += dw[j] * P_all[s, j, 0]
                    dcy += dw[j] * P_all[s, j, 1]
                    d2cx += d2w[j] * P_all[s, j, 0]
                    d2cy += d2w[j] * P_all[s, j, 1]
                rx = px - cx
                ry = py - cy
                speed2 = dcx * dcx + dcy * dcy
                phi = rx * dcx + ry * dcy
                dphi = -speed2 + rx * d2cx + ry * d2cy
                if not dphi < 0.0:
                    dphi = -speed2
                xi = min(max(xi - phi / dphi, 0.0), 1.0)
            _weights_at(xi, has_prev[s], has_next[s], w, dw, d2w)
            cx = 0.0
            cy = 0.0
            for j in range(7):
                cx += w[j] * P_all[s, j, 0]
                cy += w[j] * P_all[s, j, 1]
            d2 = (px - cx) ** 2 + (py - cy) ** 2
            if d2 < nearest:
                nearest = d2
                seg_out[i] = s
                xi_out[i] = xi


def project_points(
    points: Array, P_all: Array, has_prev: Array, has_next: Array
) -> tuple[IntArray, Array]:
    """Closest segment and parameter of every point on the curve with control points ``P_all``.

    Parameters
    ----------
    points : ndarray, shape (n, 2)
    P_all : ndarray, shape (m, 7, 2)
        Control points (mapped) of every segment.
    has_prev, has_next : ndarray, shape (m,)
        Whether each segment has a neighbour at its ends.
    """
    seg = np.zeros(len(points), dtype=np.int64)
    xi = np.zeros(len(points))
    _project_points(
        np.ascontiguousarray(points, dtype=float),
        np.ascontiguousarray(P_all, dtype=float),
        np.ascontiguousarray(has_prev, dtype=float),
        np.ascontiguousarray(has_next, dtype=float),
        seg,
        xi,
    )
    return seg, xi


@jit
def _polyline_distance(points, chain, out):
    for i in range(points.shape[0]):
        px = points[i, 0]
        py = points[i, 1]
        best = math.inf
        for s in range(chain.shape[0] - 1):
            ax = chain[s, 0]
            ay = chain[s, 1]
            _, d2 = _chord_parameter(px, py, ax, ay, chain[s + 1, 0] - ax, chain[s + 1, 1] - ay)
            if d2 < best:
                best = d2
        out[i] = math.sqrt(best)


def polyline_distance(points: Array, chain: Array) -> Array:
    """Unsigned distance of every point to the polyline through ``chain`` (shape (c, 2))."""
    out = np.empty(len(points))
    _polyline_distance(
        np.ascontiguousarray(points, dtype=float), np.ascontiguousarray(chain, dtype=float), out
    )
    return out
