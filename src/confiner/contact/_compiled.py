"""Compiled closest-point projection onto the C1 master curve (numba, optional).

Same algorithm as the numpy path of :func:`confiner.contact._curve.project_curve`
(two nearest chords, six safeguarded Newton steps on (p - c(xi)) . c'(xi) = 0 on
each, the nearer result kept) and of the polyline distance of
:mod:`confiner.contact._mortar`, as one loop per point instead of ~40 numpy
passes over (points x candidates x 7) arrays per call.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from confiner._jit import jit

if TYPE_CHECKING:
    from confiner.contact._curve import SmoothMasterCurve

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: The tangent corrections' shapes phi_a = w g_a and phi_b = w g_b, w = xi (xi - 1/2)
#: (xi - 1), with cubics g (coefficients of 1, xi, xi^2, xi^3; g_b(xi) = g_a(1 - xi)):
#: ``QUARTIC_*`` by default, ``CORRECTION_*`` with ``contact.master_curve =
#: "consistent"``. g_a(0) = 2 and g_a(1) = 0 make phi_a' 1 at A and 0 at B (the curve's
#: tangent there is the corrected one); for ``CORRECTION_*`` the rest makes each
#: correction integrate to zero over the edge, so a uniform contact load reaches A, M, B
#: as on the quadratic edge, 1:4:1
#: (of the one-parameter family, the member with the least integral of phi''^2: no
#: more sign changes than the quartic). With confiner <= 0.3's g_a = 2 (1 - xi) (the
#: quartic) the corners took 0.467 of an edge's uniform load instead of 1/3 and the mid
#: nodes 0.533 instead of 2/3: that self-equilibrated difference pressed the corners in
#: and scalloped a soft master surface (12-14 degree slope kinks at every corner of the
#: small model's cell at E_cell/E_gel = 1), and at E_cell/E_gel = 0.1 the scallops were
#: a soft mode on which Newton stalled.
QUARTIC_A = (2.0, -2.0, 0.0, 0.0)
QUARTIC_B = (0.0, 2.0, 0.0, 0.0)
CORRECTION_A = (2.0, -9.0, 21.0, -14.0)
CORRECTION_B = (0.0, 9.0, -21.0, 14.0)
#: On the edge that ends on the axis (consistent curves) the corrections are
#: also orthogonal to xi: axisymmetry's 2 pi r makes the load there vary linearly from
#: zero, and the zero-mean shapes alone pulled the node on the axis outwards with 1/24
#: of the edge's load (the pole stood 0.003 D0 proud). Not everywhere: these bend more
#: inside an edge (4 sign changes, twice the integral of phi''^2), and at the rim of a
#: very soft cell, where the corrections are large, the cell's corner then poked 1.7e-3
#: D0 into the gel (E_cell/E_gel = 0.0147).
AXIS_CORRECTION_A = (2.0, -16.0, 28.0, -14.0)
AXIS_CORRECTION_B = (0.0, 2.0, -14.0, 14.0)

#: Newton iterations of the closest-point projection onto an edge, from the chord's
#: foot (numpy and compiled versions alike; converged to round-off on the FD test's
#: points: the same xi after 6 or 30).
PROJECTION_ITERATIONS = 6


@jit
def _cubic(c, xi):
    """Value, 1st and 2nd derivative of c[0] + c[1] xi + c[2] xi^2 + c[3] xi^3."""
    value = c[0] + xi * (c[1] + xi * (c[2] + xi * c[3]))
    slope = c[1] + xi * (2.0 * c[2] + 3.0 * xi * c[3])
    return value, slope, 2.0 * c[2] + 6.0 * xi * c[3]


@jit
def _weights_at(xi, has_prev, has_next, shape_a, shape_b, w, dw, d2w):
    """Weights of the 7 control nodes at xi and their xi-derivatives (see _edge_weights)."""
    L0 = 2.0 * (xi - 0.5) * (xi - 1.0)
    L1 = -4.0 * xi * (xi - 1.0)
    L2 = 2.0 * xi * (xi - 0.5)
    bub = xi * xi * xi - 1.5 * xi * xi + 0.5 * xi
    dbub = 3.0 * xi * xi - 3.0 * xi + 0.5
    d2bub = 6.0 * xi - 3.0
    ga, dga, d2ga = _cubic(shape_a, xi)
    gb, dgb, d2gb = _cubic(shape_b, xi)
    pa = bub * ga * has_prev
    dpa = (dbub * ga + bub * dga) * has_prev
    d2pa = (d2bub * ga + 2.0 * dbub * dga + bub * d2ga) * has_prev
    pb = bub * gb * has_next
    dpb = (dbub * gb + bub * dgb) * has_next
    d2pb = (d2bub * gb + 2.0 * dbub * dgb + bub * d2gb) * has_next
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
def _curve_sums(P, w, dw, d2w):
    """c, c', c'' (as cx, cy, dcx, dcy, d2cx, d2cy) from control points P (7, 2)."""
    cx = 0.0
    cy = 0.0
    dcx = 0.0
    dcy = 0.0
    d2cx = 0.0
    d2cy = 0.0
    for j in range(7):
        cx += w[j] * P[j, 0]
        cy += w[j] * P[j, 1]
        dcx += dw[j] * P[j, 0]
        dcy += dw[j] * P[j, 1]
        d2cx += d2w[j] * P[j, 0]
        d2cy += d2w[j] * P[j, 1]
    return cx, cy, dcx, dcy, d2cx, d2cy


@jit
def _chord_parameter(px, py, ax, ay, ex, ey):
    """Clipped parameter of the closest point of the chord a + t e, and the squared distance."""
    t = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey)
    t = min(max(t, 0.0), 1.0)
    dx = px - ax - t * ex
    dy = py - ay - t * ey
    return t, dx * dx + dy * dy


@jit
def _project_points(points, P_all, has_prev, has_next, shape_a, shape_b, seg_out, xi_out):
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
            for _ in range(PROJECTION_ITERATIONS):
                _weights_at(xi, has_prev[s], has_next[s], shape_a[s], shape_b[s], w, dw, d2w)
                cx, cy, dcx, dcy, d2cx, d2cy = _curve_sums(P_all[s], w, dw, d2w)
                rx = px - cx
                ry = py - cy
                speed2 = dcx * dcx + dcy * dcy
                phi = rx * dcx + ry * dcy
                dphi = -speed2 + rx * d2cx + ry * d2cy
                if not dphi < 0.0:
                    dphi = -speed2
                xi = min(max(xi - phi / dphi, 0.0), 1.0)
            _weights_at(xi, has_prev[s], has_next[s], shape_a[s], shape_b[s], w, dw, d2w)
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
    points: Array, P_all: Array, has_prev: Array, has_next: Array, shape_a: Array, shape_b: Array
) -> tuple[IntArray, Array]:
    """Closest segment and parameter of every point on the curve with control points ``P_all``.

    Parameters
    ----------
    points : ndarray, shape (n, 2)
    P_all : ndarray, shape (m, 7, 2)
        Control points (mapped) of every segment.
    has_prev, has_next : ndarray, shape (m,)
        Whether each segment has a neighbour at its ends.
    shape_a, shape_b : ndarray, shape (m, 4)
        The cubic coefficients of each segment's tangent corrections.
    """
    seg = np.zeros(len(points), dtype=np.int64)
    xi = np.zeros(len(points))
    _project_points(
        np.ascontiguousarray(points, dtype=float),
        np.ascontiguousarray(P_all, dtype=float),
        np.ascontiguousarray(has_prev, dtype=float),
        np.ascontiguousarray(has_next, dtype=float),
        np.ascontiguousarray(shape_a, dtype=float),
        np.ascontiguousarray(shape_b, dtype=float),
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


@jit
def _frame_at(px, py, s, t, x, ids, maps, has_prev, has_next, shape_a, shape_b, b, db, d2b, P):
    """The curve at (segment s, parameter t) seen from the point (px, py).

    Fills the weights b, db, d2b and the control points P (7, 2); returns
    (r, c', c'', |c'|^2, |c'|, n, r . n, end) as scalars, r = p - c and n the outward
    normal, ``end`` whether the point lies beyond an end of the curve. One routine for
    the gap and the distance kernels, so that their gaps agree bitwise.
    """
    _weights_at(t, has_prev[s], has_next[s], shape_a[s], shape_b[s], b, db, d2b)
    for k in range(7):
        node = ids[s, k]
        X = x[node, 0]
        Y = x[node, 1]
        P[k, 0] = maps[s, k, 0, 0] * X + maps[s, k, 0, 1] * Y
        P[k, 1] = maps[s, k, 1, 0] * X + maps[s, k, 1, 1] * Y
    cx, cy, dcx, dcy, d2cx, d2cy = _curve_sums(P, b, db, d2b)
    rx = px - cx
    ry = py - cy
    speed2 = dcx * dcx + dcy * dcy
    speed = math.sqrt(speed2)
    nx = dcy / speed
    ny = -dcx / speed
    end = (s == 0 and t <= 0.0) or (s == ids.shape[0] - 1 and t >= 1.0)
    return rx, ry, dcx, dcy, d2cx, d2cy, speed2, speed, nx, ny, rx * nx + ry * ny, end


@jit
def _mortar_point_gaps(points, shape, seg, xi, x, ids, maps, has_prev, has_next, shape_a,
                       shape_b, gap, grad, hess):  # fmt: skip
    """Signed gap of each quadrature point to the curve, with its exact gradient and
    Hessian in the point's 20-DOF stencil (3 slave edge nodes, 7 control nodes).

    Same formulas as :func:`confiner.contact._curve.point_curve_gap` followed by the
    chain rule of ``MortarContact._compute_point_gaps``, per point.
    """
    b = np.empty(7)
    db = np.empty(7)
    d2b = np.empty(7)
    P = np.empty((7, 2))
    N = np.zeros((2, 16))
    N_xi = np.zeros((2, 16))
    C_y = np.zeros((2, 16))
    g16 = np.empty(16)
    xi_y = np.empty(16)
    h16 = np.empty((16, 16))
    n_y = np.empty((2, 16))
    for i in range(points.shape[0]):
        s = seg[i]
        rx, ry, dcx, dcy, d2cx, d2cy, speed2, speed, nx, ny, line_gap, end = _frame_at(
            points[i, 0], points[i, 1], s, xi[i], x, ids, maps, has_prev, has_next, shape_a,
            shape_b, b, db, d2b, P,
        )  # fmt: skip
        # N = [I, -b_k M_k], its xi-derivative, and d c' / d y (2 x 16 each).
        N[0, 0] = 1.0
        N[1, 1] = 1.0
        for k in range(7):
            for r_ in range(2):
                for c_ in range(2):
                    m = maps[s, k, r_, c_]
                    N[r_, 2 + 2 * k + c_] = -b[k] * m
                    N_xi[r_, 2 + 2 * k + c_] = -db[k] * m
                    C_y[r_, 2 + 2 * k + c_] = db[k] * m
        if end:
            # Beyond an end of the curve: the distance to the end node itself.
            dist = math.sqrt(rx * rx + ry * ry)
            sign = 1.0 if line_gap >= 0.0 else -1.0
            safe = max(dist, 1e-300)
            mx = rx / safe
            my = ry / safe
            gap[i] = sign * dist
            for a in range(16):
                g16[a] = sign * (N[0, a] * mx + N[1, a] * my)
            k00 = sign * (1.0 - mx * mx) / safe
            k01 = -sign * mx * my / safe
            k11 = sign * (1.0 - my * my) / safe
            for a in range(16):
                t0 = N[0, a] * k00 + N[1, a] * k01
                t1 = N[0, a] * k01 + N[1, a] * k11
                for c in range(16):
                    h16[a, c] = t0 * N[0, c] + t1 * N[1, c]
        else:
            gap[i] = line_gap
            phi_xi = -speed2 + rx * d2cx + ry * d2cy
            for a in range(16):
                g16[a] = N[0, a] * nx + N[1, a] * ny
                phi_y = N[0, a] * dcx + N[1, a] * dcy + C_y[0, a] * rx + C_y[1, a] * ry
                xi_y[a] = -phi_y / phi_xi
            # proj = (I - n n^T) / |c'|, PJ = proj J with J = [[0, 1], [-1, 0]].
            p00 = (1.0 - nx * nx) / speed
            p01 = -nx * ny / speed
            p11 = (1.0 - ny * ny) / speed
            pj00 = -p01
            pj01 = p00
            pj10 = -p11
            pj11 = p01
            for a in range(16):
                n_y[0, a] = pj00 * C_y[0, a] + pj01 * C_y[1, a]
                n_y[1, a] = pj10 * C_y[0, a] + pj11 * C_y[1, a]
            nxi0 = pj00 * d2cx + pj01 * d2cy
            nxi1 = pj10 * d2cx + pj11 * d2cy
            for a in range(16):
                left = N_xi[0, a] * nx + N_xi[1, a] * ny + N[0, a] * nxi0 + N[1, a] * nxi1
                for c in range(16):
                    h16[a, c] = left * xi_y[c] + N[0, a] * n_y[0, c] + N[1, a] * n_y[1, c]
            for a in range(16):
                for c in range(a + 1, 16):
                    v = 0.5 * (h16[a, c] + h16[c, a])
                    h16[a, c] = v
                    h16[c, a] = v
        # Chain rule from the point p = sum_k shape_k x_k to its 3 slave edge nodes.
        for k in range(3):
            for r_ in range(2):
                grad[i, 2 * k + r_] = shape[i, k] * g16[r_]
        for a in range(14):
            grad[i, 6 + a] = g16[2 + a]
        for k in range(3):
            for r_ in range(2):
                row = 2 * k + r_
                for l_ in range(3):
                    for c_ in range(2):
                        hess[i, row, 2 * l_ + c_] = shape[i, k] * shape[i, l_] * h16[r_, c_]
                for a in range(14):
                    v = shape[i, k] * h16[r_, 2 + a]
                    hess[i, row, 6 + a] = v
                    hess[i, 6 + a, row] = v
        for a in range(14):
            for c in range(14):
                hess[i, 6 + a, 6 + c] = h16[2 + a, 2 + c]


def mortar_point_gaps(
    points: Array, shape: Array, seg: IntArray, xi: Array, x: Array, curve: SmoothMasterCurve
) -> tuple[Array, Array, Array]:
    """Gaps (k,), gradients (k, 20) and Hessians (k, 20, 20) of quadrature points.

    Parameters
    ----------
    points : ndarray, shape (k, 2)
        Current positions of the points.
    shape : ndarray, shape (k, 3)
        Their slave edge's shape functions.
    seg, xi : ndarray, shape (k,)
        Closest segment and parameter (:func:`project_points`).
    x : ndarray, shape (n_nodes, 2)
        Current nodal positions.
    curve : SmoothMasterCurve
    """
    k = len(points)
    gap = np.empty(k)
    grad = np.empty((k, 20))
    hess = np.empty((k, 20, 20))
    p, seg_c, xi_c, x_c, ids, maps, prev, nxt, sa, sb = _curve_args(points, seg, xi, x, curve)
    shape = np.ascontiguousarray(shape, dtype=float)
    _mortar_point_gaps(p, shape, seg_c, xi_c, x_c, ids, maps, prev, nxt, sa, sb, gap, grad, hess)
    return gap, grad, hess


def _curve_args(
    points: Array, seg: IntArray, xi: Array, x: Array, curve: SmoothMasterCurve
) -> tuple[Array, IntArray, Array, Array, IntArray, Array, Array, Array, Array, Array]:
    """The curve kernels' inputs as contiguous arrays of their dtypes."""

    def real(a: Array) -> Array:
        return np.ascontiguousarray(a, dtype=float)

    def index(a: IntArray) -> IntArray:
        return np.ascontiguousarray(a, dtype=np.int64)

    return (real(points), index(seg), real(xi), real(x), index(curve.ids), real(curve.maps),
            real(curve.has_prev), real(curve.has_next), real(curve.shape_a),
            real(curve.shape_b))  # fmt: skip


@jit
def _curve_distance(points, seg, xi, x, ids, maps, has_prev, has_next, shape_a, shape_b, out):
    """Signed gap of each point to the curve at its closest (seg, xi); beyond an end of the
    curve, the signed distance to the end node (as ``point_curve_distance``)."""
    b = np.empty(7)
    db = np.empty(7)
    d2b = np.empty(7)
    P = np.empty((7, 2))
    for i in range(points.shape[0]):
        rx, ry, _, _, _, _, _, _, _, _, line_gap, end = _frame_at(
            points[i, 0], points[i, 1], seg[i], xi[i], x, ids, maps, has_prev, has_next, shape_a,
            shape_b, b, db, d2b, P,
        )  # fmt: skip
        if end:
            sign = 1.0 if line_gap >= 0.0 else -1.0
            out[i] = sign * math.sqrt(rx * rx + ry * ry)
        else:
            out[i] = line_gap


def curve_distance(
    points: Array, seg: IntArray, xi: Array, x: Array, curve: SmoothMasterCurve
) -> Array:
    """Signed gaps (k,) of points at their closest (seg, xi) on a master curve."""
    out = np.empty(len(points))
    _curve_distance(*_curve_args(points, seg, xi, x, curve), out)
    return out
