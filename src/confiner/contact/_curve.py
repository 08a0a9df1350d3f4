"""A C1 master surface built on the quadratic edges, and the signed gap to it.

Faceted master surfaces make the contact force direction jump at every vertex;
a frictionless slave node then catches on the facets and Newton stalls (the seed
thesis used cubic B-splines on the master for this reason). A spline through all
nodes (Catmull-Rom) fixes that but hands the contact force to corner and mid
nodes alike, while a quadratic edge needs them as 1:4:1: the surface then
buckles into a zig-zag. Here each master edge (A, M, B) becomes the curve that
interpolates A, M, B and, at A and B, the average of the two adjacent quadratic
edges' tangents:

    c(xi) = q(xi) + phi_a(xi) D_A + phi_b(xi) D_B,

with q the edge's own quadratic, phi_a = w g_a, phi_b = w g_b, w = xi (xi - 1/2)
(xi - 1), g_a and g_b cubics (``CORRECTION_A``, ``CORRECTION_B``) that make each
correction orthogonal to 1 and xi (a linear load reaches A, M, B as on the quadratic
edge), and D the tangent corrections. The curve is C1, equals
the quadratic edge wherever the mesh is smooth, and is linear in the 7 nodes
(A', M', A, M, B, M'', B'') of the edge and its neighbours, so gap derivatives
are exact and cheap. Orientation: body on the left, outward normal
n = (c'_y, -c'_x) / |c'|, gap positive outside.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confiner._jit import compiled_kernels_available
from confiner.contact._compiled import (
    AXIS_CORRECTION_A,
    AXIS_CORRECTION_B,
    CORRECTION_A,
    CORRECTION_B,
    PROJECTION_ITERATIONS,
    QUARTIC_A,
    QUARTIC_B,
    curve_distance,
    project_points,
)

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

_J = np.array([[0.0, 1.0], [-1.0, 0.0]])  # n = J c' / |c'|


N_CONTROL = 7


def _cubic_terms(c: Array | tuple[float, ...], xi: Array) -> tuple[Array, Array, Array, Array]:
    """c[0] + c[1] xi + c[2] xi^2 + c[3] xi^3 and its 1st to 3rd derivatives (``c`` of
    shape (4,), or (n, 4): one cubic per entry of ``xi``)."""
    c = np.moveaxis(np.asarray(c, dtype=float), -1, 0)
    return (
        c[0] + xi * (c[1] + xi * (c[2] + xi * c[3])),
        c[1] + xi * (2 * c[2] + 3 * xi * c[3]),
        2 * c[2] + 6 * xi * c[3],
        6 * c[3],
    )


def _edge_weights(
    xi: Array,
    has_prev: Array,
    has_next: Array,
    shape_a: Array | tuple[float, ...] = QUARTIC_A,
    shape_b: Array | tuple[float, ...] = QUARTIC_B,
) -> tuple[Array, Array, Array]:
    """Weights of (A', M', A, M, B, M'', B'') and their 1st/2nd xi-derivatives, (n, 7);
    ``shape_a``, ``shape_b`` the cubics of the corrections, (4,) or one row per point."""
    L = [2 * (xi - 0.5) * (xi - 1), -4 * xi * (xi - 1), 2 * xi * (xi - 0.5)]
    dL = [4 * xi - 3, -8 * xi + 4, 4 * xi - 1]
    d2L = [np.full_like(xi, 4.0), np.full_like(xi, -8.0), np.full_like(xi, 4.0)]
    w = xi**3 - 1.5 * xi**2 + 0.5 * xi
    dw = 3 * xi**2 - 3 * xi + 0.5
    d2w = 6 * xi - 3
    # The corrections w g_a and w g_b (see CORRECTION_A): g, g', g'' of each cubic.
    ga, gb = _cubic_terms(shape_a, xi), _cubic_terms(shape_b, xi)
    pa = w * ga[0] * has_prev
    dpa = (dw * ga[0] + w * ga[1]) * has_prev
    d2pa = (d2w * ga[0] + 2 * dw * ga[1] + w * ga[2]) * has_prev
    pb = w * gb[0] * has_next
    dpb = (dw * gb[0] + w * gb[1]) * has_next
    d2pb = (d2w * gb[0] + 2 * dw * gb[1] + w * gb[2]) * has_next

    def combine(l0: Array, l1: Array, l2: Array, a: Array, b: Array) -> Array:
        return np.stack(
            [
                0.5 * a,
                -2.0 * a,
                l0 + 3.0 * a - 0.5 * b,
                l1 - 2.0 * a + 2.0 * b,
                l2 + 0.5 * a - 3.0 * b,
                2.0 * b,
                -0.5 * b,
            ],
            axis=-1,
        )

    return (
        combine(L[0], L[1], L[2], pa, pb),
        combine(dL[0], dL[1], dL[2], dpa, dpb),
        combine(d2L[0], d2L[1], d2L[2], d2pa, d2pb),
    )


@dataclass(frozen=True)
class SmoothMasterCurve:
    """C1 curve on a chain of quadratic master edges.

    Attributes
    ----------
    ids : ndarray of int, shape (m, 7)
        Control nodes (A', M', A, M, B, M'', B'') of each edge.
    maps : ndarray, shape (m, 7, 2, 2)
        Linear map applied to each control node (identity, or the mirror in the
        symmetry axis x = 0 for the ghost edge beyond an axis end).
    has_prev, has_next : ndarray, shape (m,)
        1 where the edge has a neighbour (real or mirrored) at that end, else 0
        (the end keeps the quadratic edge's own tangent).
    shape_a, shape_b : ndarray, shape (m, 4)
        The cubics g of each edge's tangent corrections w g (see
        :data:`~confiner.contact._compiled.CORRECTION_A`).
    """

    ids: IntArray
    maps: Array
    has_prev: Array
    has_next: Array
    shape_a: Array
    shape_b: Array

    @property
    def n_segments(self) -> int:
        """Number of edges."""
        return len(self.ids)


def smooth_master_curve(
    edges: IntArray, mirror_end: bool = True, consistent: bool = False
) -> SmoothMasterCurve:
    """Build the curve on ordered quadratic edges (body on the left).

    Parameters
    ----------
    edges : ndarray of int, shape (m, 3)
        Master edges (A, M, B) in order along the surface, B of one = A of the next.
    mirror_end : bool
        The last node lies on the symmetry axis x = 0: the edge beyond it is the
        last edge mirrored in the axis, so the surface meets the axis at a right
        angle. Otherwise that end keeps its quadratic tangent.
    consistent : bool
        ``contact.master_curve = "consistent"``: tangent corrections that hand a
        uniform load on as the quadratic edge does (and, on the edge ending on the
        axis, a linearly varying one); otherwise the quartic of confiner <= 0.3.
    """
    edges = np.asarray(edges, dtype=np.int64)
    m = len(edges)
    if m < 1:
        raise ValueError("a master curve needs at least one edge")
    prev = np.vstack([edges[:1], edges[:-1]])
    nxt = np.vstack([edges[1:], edges[-1:]])
    ids = np.column_stack([prev[:, 0], prev[:, 1], edges, nxt[:, 1], nxt[:, 2]])
    maps = np.broadcast_to(np.eye(2), (m, N_CONTROL, 2, 2)).copy()
    has_prev = np.ones(m)
    has_next = np.ones(m)
    has_prev[0] = 0.0
    shape_a = np.tile(CORRECTION_A if consistent else QUARTIC_A, (m, 1))
    shape_b = np.tile(CORRECTION_B if consistent else QUARTIC_B, (m, 1))
    if mirror_end and consistent:
        shape_a[-1], shape_b[-1] = AXIS_CORRECTION_A, AXIS_CORRECTION_B
    if mirror_end:
        # Ghost edge beyond the axis node B: (B, mirror(M), mirror(A)).
        ids[-1, 5] = edges[-1, 1]
        ids[-1, 6] = edges[-1, 0]
        maps[-1, 5] = maps[-1, 6] = np.diag([-1.0, 1.0])
    else:
        has_next[-1] = 0.0
    return SmoothMasterCurve(
        ids=ids,
        maps=maps,
        has_prev=has_prev,
        has_next=has_next,
        shape_a=shape_a,
        shape_b=shape_b,
    )


@dataclass(frozen=True)
class CurveGap:
    """Signed gaps of points to a master curve and their derivatives.

    Attributes
    ----------
    gap : ndarray, shape (n,)
    segment : ndarray of int, shape (n,)
    xi : ndarray, shape (n,)
        Closest-point parameter in [0, 1] on that segment.
    nodes : ndarray of int, shape (n, 8)
        Stencil: the slave node, then the edge's 7 control nodes.
    grad : ndarray, shape (n, 16)
    hess : ndarray, shape (n, 16, 16)
    """

    gap: Array
    segment: IntArray
    xi: Array
    nodes: IntArray
    grad: Array
    hess: Array


def _weights(curve: SmoothMasterCurve, seg: IntArray, xi: Array) -> tuple[Array, Array, Array]:
    return _edge_weights(
        xi, curve.has_prev[seg], curve.has_next[seg], curve.shape_a[seg], curve.shape_b[seg]
    )


def project_curve(curve: SmoothMasterCurve, points: Array, x: Array) -> tuple[IntArray, Array]:
    """Closest segment and parameter for every point.

    Chord distances to every segment pick the two nearest candidates per point;
    only those are refined by Newton's method on (p - c(xi)) . c'(xi) = 0.
    """
    n_p, n_s = len(points), curve.n_segments
    P_all = np.einsum("skij,skj->ski", curve.maps, x[curve.ids])
    if compiled_kernels_available():
        return project_points(
            points, P_all, curve.has_prev, curve.has_next, curve.shape_a, curve.shape_b
        )
    a, e = P_all[:, 2], P_all[:, 4] - P_all[:, 2]
    rel = points[:, None, :] - a[None]
    t = np.clip(
        (rel[..., 0] * e[:, 0] + rel[..., 1] * e[:, 1]) / (e[:, 0] ** 2 + e[:, 1] ** 2), 0, 1
    )
    dx = rel[..., 0] - t * e[:, 0]
    dy = rel[..., 1] - t * e[:, 1]
    chord = dx * dx + dy * dy
    k = min(2, n_s)
    cand = (
        np.argpartition(chord, k - 1, axis=1)[:, :k]
        if n_s > k
        else np.tile(np.arange(n_s), (n_p, 1))
    )
    seg = cand.ravel()
    pts = np.repeat(points, k, axis=0)
    xi = t[np.repeat(np.arange(n_p), k), seg]
    P = P_all[seg]
    for _ in range(PROJECTION_ITERATIONS):
        w, dw, d2w = _weights(curve, seg, xi)
        c = np.einsum("nk,nki->ni", w, P)
        dc = np.einsum("nk,nki->ni", dw, P)
        d2c = np.einsum("nk,nki->ni", d2w, P)
        r = pts - c
        speed2 = dc[:, 0] ** 2 + dc[:, 1] ** 2
        phi = r[:, 0] * dc[:, 0] + r[:, 1] * dc[:, 1]
        dphi = -speed2 + r[:, 0] * d2c[:, 0] + r[:, 1] * d2c[:, 1]
        dphi = np.where(dphi < 0, dphi, -speed2)
        xi = np.clip(xi - phi / dphi, 0.0, 1.0)
    w = _weights(curve, seg, xi)[0]
    c = np.einsum("nk,nki->ni", w, P)
    d2 = ((pts - c) ** 2).sum(axis=1).reshape(n_p, k)
    best = np.argmin(d2, axis=1)
    rows = np.arange(n_p)
    return cand[rows, best].astype(np.int64), xi.reshape(n_p, k)[rows, best]


@dataclass
class _Closest:
    """Closest point on the curve and the local frame there (shared by both gap paths)."""

    seg: IntArray
    xi: Array
    P: Array  # control points of the segment, (n, 7, 2)
    weights: tuple[Array, Array, Array]  # b, db, d2b at xi
    r: Array  # point - curve point
    dc: Array  # curve tangent c'(xi)
    normal: Array
    line_gap: Array  # r . normal
    end: NDArray[np.bool_]  # beyond an end of the curve


def _closest(points: Array, x: Array, curve: SmoothMasterCurve) -> _Closest:
    seg, xi = project_curve(curve, points, x)
    P = np.einsum("nkij,nkj->nki", curve.maps[seg], x[curve.ids[seg]])
    b, db, d2b = _weights(curve, seg, xi)
    r = points - np.einsum("nk,nki->ni", b, P)
    dc = np.einsum("nk,nki->ni", db, P)
    normal = dc @ _J.T / np.sqrt(np.einsum("ni,ni->n", dc, dc))[:, None]
    end = ((seg == 0) & (xi <= 0.0)) | ((seg == curve.n_segments - 1) & (xi >= 1.0))
    line_gap = np.einsum("ni,ni->n", r, normal)
    return _Closest(seg, xi, P, (b, db, d2b), r, dc, normal, line_gap, end)


def point_curve_distance(points: Array, x: Array, curve: SmoothMasterCurve) -> Array:
    """Signed gap of points to the master curve, without derivatives (line-search path).

    Same values as ``point_curve_gap(...).gap``.
    """
    if compiled_kernels_available():
        seg, xi = project_curve(curve, points, x)
        return curve_distance(points, seg, xi, x, curve)
    cl = _closest(points, x, curve)
    if not np.any(cl.end):
        return cl.line_gap
    dist = np.sqrt(np.einsum("ni,ni->n", cl.r, cl.r))
    return np.where(cl.end, np.where(cl.line_gap >= 0.0, 1.0, -1.0) * dist, cl.line_gap)


def point_curve_gap(
    points: Array, slave_ids: IntArray, x: Array, curve: SmoothMasterCurve
) -> CurveGap:
    """Signed gap of slave nodes to the master curve, with exact derivatives.

    Parameters
    ----------
    points : ndarray, shape (n, 2)
        Current slave positions (``x[slave_ids]``).
    slave_ids : ndarray of int, shape (n,)
    x : ndarray, shape (n_nodes, 2)
        Current positions of all nodes.
    curve : SmoothMasterCurve

    Notes
    -----
    With r = p - c(xi*), N = [I, -b_0 M_0, ..., -b_6 M_6] (2 x 16) so that
    r = N y at fixed xi, the gradient is N^T n. The Hessian follows from
    differentiating N^T n with the projection condition r . c' = 0.
    """
    n = len(points)
    cl = _closest(points, x, curve)
    seg, xi, P, r, dc, normal, line_gap = cl.seg, cl.xi, cl.P, cl.r, cl.dc, cl.normal, cl.line_gap
    b, db, d2b = cl.weights
    M = curve.maps[seg]  # (n, 7, 2, 2)
    d2c = np.einsum("nk,nki->ni", d2b, P)
    speed = np.sqrt(np.einsum("ni,ni->n", dc, dc))

    # N (n, 2, 16), its xi-derivative, and the tangent's dependence on the nodes.
    n_dof = 2 + 2 * N_CONTROL
    N = np.zeros((n, 2, n_dof))
    N[:, :, 0:2] = np.eye(2)
    N_xi = np.zeros((n, 2, n_dof))
    C_y = np.zeros((n, 2, n_dof))  # d c'/d y at fixed xi
    for k in range(N_CONTROL):
        sl = slice(2 + 2 * k, 4 + 2 * k)
        N[:, :, sl] = -b[:, k, None, None] * M[:, k]
        N_xi[:, :, sl] = -db[:, k, None, None] * M[:, k]
        C_y[:, :, sl] = db[:, k, None, None] * M[:, k]

    grad = np.einsum("nia,ni->na", N, normal)
    # Projection: phi = r . c' = 0 -> xi_y = -phi_y / phi_xi.
    phi_xi = -(speed**2) + np.einsum("ni,ni->n", r, d2c)
    phi_y = np.einsum("nia,ni->na", N, dc) + np.einsum("nia,ni->na", C_y, r)
    xi_y = -phi_y / phi_xi[:, None]
    proj = (np.eye(2)[None] - normal[:, :, None] * normal[:, None, :]) / speed[:, None, None]
    PJ = np.einsum("nij,jk->nik", proj, _J)
    n_y = np.einsum("nij,nja->nia", PJ, C_y)  # (n, 2, 10)
    n_xi = np.einsum("nij,nj->ni", PJ, d2c)
    hess = (
        np.einsum("nia,ni,nb->nab", N_xi, normal, xi_y)
        + np.einsum("nia,nib->nab", N, n_y)
        + np.einsum("nia,ni,nb->nab", N, n_xi, xi_y)
    )
    hess = 0.5 * (hess + np.swapaxes(hess, 1, 2))

    # Beyond the ends of the curve the closest point is the end node itself.
    end = cl.end
    if np.any(end):
        dist = np.sqrt(np.einsum("ni,ni->n", r, r))
        sign = np.where(line_gap >= 0.0, 1.0, -1.0)
        safe = np.maximum(dist, 1e-300)
        m = r / safe[:, None]
        grad_v = sign[:, None] * np.einsum("nia,ni->na", N, m)
        block = (
            sign[:, None, None]
            * (np.eye(2)[None] - m[:, :, None] * m[:, None, :])
            / safe[:, None, None]
        )
        hess_v = np.einsum("nia,nij,njb->nab", N, block, N)
        line_gap = np.where(end, sign * dist, line_gap)
        grad = np.where(end[:, None], grad_v, grad)
        hess = np.where(end[:, None, None], hess_v, hess)

    nodes = np.column_stack([slave_ids, curve.ids[seg]])
    return CurveGap(gap=line_gap, segment=seg, xi=xi, nodes=nodes, grad=grad, hess=hess)
