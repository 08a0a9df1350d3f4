"""Weighted-gap frictionless contact of a 3D slave surface on a master surface of quad9 faces.

The 3D counterpart of :mod:`confiner.contact._mortar`. Each slave node j gets one
constraint on its weighted gap

    g_j = (1 / W_j) * integral(phi_j * g dA),   W_j = integral(phi_j dA),

over the slave faces (4 x 4 Gauss points per quad9 face), phi_j the piecewise
bilinear hat of node j on the face's 3 x 3 node grid, and g the signed distance of
the slave point to the master surface along the master's outward normal. The
master is the cell's quad9 faces themselves (C0 across their edges; see
docs/3d.md for what that costs and why it was chosen).

The gap of a point p on a master face c(xi) is g = (p - c(xi*)) . n(xi*), with
xi* the closest-point projection, R_a = (p - c) . c_,a = 0. Its derivatives with
respect to the point and the face's nine nodes are exact: with G(xi, w) =
(p - c) . n and the implicit xi*(w) (xi_w = -R_xi^-1 R_w), and G_xi = 0 at the
projection,

    dg/dw   = G_w,
    d2g/dw2 = G_ww + G_wxi xi_w + xi_w^T G_xiw + xi_w^T G_xixi xi_w,

all from the derivatives of G in (p - c, c_,1, c_,2), which are closed forms of the
unit normal of a cross product.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from confiner.contact._mortar import MortarContact, MortarSurface
from confiner.contact._terms import ContactContribution, stencil_dofs
from confiner.fem._quad9 import NODE_XI, _lagrange_1d, gauss_legendre_2d
from confiner.fem._quad9 import shape_functions as quad9_shape_functions
from confiner.materials._tensor import skew

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Gauss points per direction on each slave face.
POINTS_PER_DIRECTION = 4
#: Master faces tried for each slave point (the nearest by their centre node).
CANDIDATE_FACES = 6

#: A patch basis and its derivatives up to third order: N (k, K), dN (k, K, 2),
#: d2N (k, K, 2, 2), d3N (k, K, 2, 2, 2).
Jets = tuple[Array, Array, Array, Array]

_IX = np.rint(NODE_XI[:, 0]).astype(np.int64) + 1
_IY = np.rint(NODE_XI[:, 1]).astype(np.int64) + 1


def _lagrange_jets(s: Array) -> tuple[Array, Array, Array]:
    """Quadratic Lagrange basis on -1, 0, 1 and its first and second derivatives."""
    L, dL = _lagrange_1d(s)
    return L, dL, np.broadcast_to([1.0, -2.0, 1.0], L.shape)


def quad9_jets(xi: Array) -> tuple[Array, Array, Array, Array]:
    """Quad9 shape functions and their derivatives up to third order at ``xi`` (k, 2).

    Returns N (k, 9), dN (k, 9, 2), d2N (k, 9, 2, 2) and d3N (k, 9, 2, 2, 2).
    """
    lx, dlx, d2lx = (v[:, _IX] for v in _lagrange_jets(xi[:, 0]))
    ly, dly, d2ly = (v[:, _IY] for v in _lagrange_jets(xi[:, 1]))
    zero = np.zeros_like(lx)
    N = lx * ly
    dN = np.stack([dlx * ly, lx * dly], axis=-1)
    d2N = np.stack(
        [np.stack([d2lx * ly, dlx * dly], -1), np.stack([dlx * dly, lx * d2ly], -1)], axis=-2
    )
    a112, a122 = d2lx * dly, dlx * d2ly
    d3N = np.stack(
        [
            np.stack([np.stack([zero, a112], -1), np.stack([a112, a122], -1)], -2),
            np.stack([np.stack([a112, a122], -1), np.stack([a122, zero], -1)], -2),
        ],
        axis=-3,
    )
    return N, dN, d2N, d3N


def project_on_surface(
    p: Array,
    P: Array,
    jets: Callable[[IntArray, Array, int], Jets],
    xi0: Array,
    box: tuple[float, float],
) -> tuple[Array, Array]:
    """Closest-point projection of points on surface patches (Newton on R_a = (p - c) . c_,a).

    Parameters
    ----------
    p : ndarray, shape (k, 3)
    P : ndarray, shape (k, K, 3)
        Each point's patch: its control positions.
    jets : callable
        ``jets(rows, xi, order)`` -> the basis of the patches of points ``rows`` and
        its derivatives up to ``order`` at ``xi`` (len(rows), 2).
    xi0 : ndarray, shape (k, 2)
        Start.
    box : (float, float)
        The patch's parameter range (the projection may end outside it).

    Returns
    -------
    xi : ndarray, shape (k, 2)
    gap : ndarray, shape (k,)
        Signed distance along the patch normal c_,1 x c_,2 (positive outside).
    """
    xi = np.array(xi0, dtype=float)
    width = box[1] - box[0]
    rows = np.arange(len(p))
    for _ in range(40):
        N, dN, d2N, _ = jets(rows, xi[rows], 2)
        Pr = P[rows]
        k = len(rows)
        # Batched products (matmul: 3-5x faster than einsum on these small operands).
        t = np.matmul(np.swapaxes(dN, 1, 2), Pr)  # (k, 2, 3)
        r = p[rows] - np.matmul(N[:, None, :], Pr)[:, 0]
        R = np.matmul(t, r[:, :, None])[:, :, 0]
        metric = np.matmul(t, np.swapaxes(t, 1, 2))
        curvature = np.matmul(np.swapaxes(d2N.reshape(k, -1, 4), 1, 2), Pr)  # (k, 4, 3)
        J = -metric + np.matmul(curvature, r[:, :, None]).reshape(k, 2, 2)
        # Gauss-Newton (the metric) where the full Jacobian is not negative definite.
        det = J[:, 0, 0] * J[:, 1, 1] - J[:, 0, 1] * J[:, 1, 0]
        bad = (det <= 0.0) | (J[:, 0, 0] >= 0.0)
        J[bad] = -metric[bad]
        step = -np.linalg.solve(J, R[..., None])[..., 0]
        size = np.abs(step).max(axis=1)
        step *= np.minimum(1.0, 0.25 * width / np.maximum(size, 1e-300))[:, None]
        xi[rows] = np.clip(xi[rows] + step, box[0] - width, box[1] + width)
        # Points whose last step was at round-off are done (one more step each for the
        # quadratic rate's last digits).
        rows = rows[size >= 1e-15 * width]
        if not len(rows):
            break
    everyone = np.arange(len(p))
    N, dN, _, _ = jets(everyone, xi, 1)
    t = np.matmul(np.swapaxes(dN, 1, 2), P)
    a = np.cross(t[:, 0], t[:, 1])
    n = a / np.linalg.norm(a, axis=1)[:, None]
    gap = np.einsum("ki,ki->k", p - np.matmul(N[:, None, :], P)[:, 0], n)
    return xi, gap


def project_on_faces(p: Array, xm: Array) -> tuple[Array, Array]:
    """Closest-point projection of points on quad9 faces (``xm`` (k, 9, 3)), from their
    centres; see :func:`project_on_surface`."""
    return project_on_surface(
        p, xm, lambda rows, xi, order: quad9_jets(xi), np.zeros((len(p), 2)), (-1.0, 1.0)
    )


def point_face_gap(p: Array, xm: Array, xi: Array) -> tuple[Array, Array, Array | None]:
    """Signed gap of points to their quad9 faces (``xm`` (k, 9, 3)) at the converged
    projections ``xi`` and its exact derivatives; see :func:`point_surface_gap`."""
    return point_surface_gap(p, xm, quad9_jets(xi))


def point_surface_gap(
    p: Array, xm: Array, jets: Jets, hessian: bool = True
) -> tuple[Array, Array, Array | None]:
    """Signed gap of points to their surface patches and its exact derivatives.

    Parameters
    ----------
    p : ndarray, shape (k, 3)
        The points.
    xm : ndarray, shape (k, K, 3)
        Each point's patch: its K control positions.
    jets : tuple
        The patch basis (k, K) and its derivatives up to third order at the
        converged projections (:func:`project_on_surface`).

    Returns
    -------
    gap : ndarray, shape (k,)
    grad : ndarray, shape (k, 3 + 3 K)
        With respect to (p, x_1 .. x_K), three components each.
    hess : ndarray, shape (k, 3 + 3 K, 3 + 3 K), or None without ``hessian``
        Assembled from the factors of :func:`point_surface_gap_factored`.
    """
    if not hessian:
        g, grad, _ = point_surface_gap_factored(p, xm, jets, hessian=False)
        return g, grad, None
    g, grad, factors = point_surface_gap_factored(p, xm, jets)
    assert factors is not None
    Z, C = factors
    return g, grad, np.matmul(np.swapaxes(Z, 1, 2), np.matmul(C, Z))


#: Rank of the gap's Hessian factors: v = (p - c, c_,1, c_,2) (9), xi_w (2) and the
#: basis' mixed derivatives weighted by G_v (2).
HESSIAN_RANK = 13


def point_surface_gap_factored(
    p: Array, xm: Array, jets: Jets, hessian: bool = True
) -> tuple[Array, Array, tuple[Array, Array] | None]:
    """The gap, its gradient and its Hessian as factors: d2g/dw2 = Z^T C Z.

    The gap depends on w = (p, x_1 .. x_K) only through v = (p - c, c_,1, c_,2) at
    the projection xi*(w): with L = dv/dw, G_wxi = L^T f_vv v_xi + E (E the basis'
    mixed derivatives weighted by f_v),

        d2g/dw2 = L^T f_vv L + G_wxi xi_w + xi_w^T G_wxi^T + xi_w^T G_xixi xi_w
                = Z^T C Z,   Z = [L; xi_w; E^T]  (13 x (3 + 3 K)),

        C = [[f_vv,            f_vv v_xi, 0],
             [v_xi^T f_vv,     G_xixi,    I],
             [0,               I,         0]].

    So the Hessian of each point has rank 13 at most, whatever the patch's size:
    it is summed, scattered and projected onto the PSD cone in that form.

    Returns
    -------
    gap : ndarray, shape (k,)
    grad : ndarray, shape (k, 3 + 3 K)
    factors : (Z (k, 13, 3 + 3 K), C (k, 13, 13)), or None without ``hessian``
    """
    k = len(p)
    N, dN, d2N, d3N = jets
    n_w = 3 + 3 * N.shape[1]
    c = np.matmul(N[:, None, :], xm)[:, 0]
    t = np.matmul(np.swapaxes(dN, 1, 2), xm)  # (k, 2, 3)
    r = p - c
    a = np.cross(t[:, 0], t[:, 1])
    s = np.linalg.norm(a, axis=1)
    n = a / s[:, None]
    g = np.einsum("ki,ki->k", r, n)
    eye = np.eye(3)
    P = eye - n[:, :, None] * n[:, None, :]
    q = np.einsum("kij,kj->ki", P, r) / s[:, None]
    # Derivatives of G = r . n(t1 x t2) in v = (r, t1, t2).
    Ja = np.concatenate([-skew(t[:, 1]), skew(t[:, 0])], axis=2)  # (k, 3, 6) = da/dt
    f_v = np.concatenate([n, np.cross(t[:, 1], q), np.cross(q, t[:, 0])], axis=1)
    # G_w = L^T f_v, L = dv/dw: v's rows are (p - c, c_,1, c_,2) = (p, 0, 0) plus the
    # basis (-N, dN_1, dN_2) times the controls.
    grad = np.empty((k, n_w))
    grad[:, :3] = f_v[:, :3]
    grad[:, 3:] = (
        -N[:, :, None] * f_v[:, None, :3]
        + dN[:, :, 0, None] * f_v[:, None, 3:6]
        + dN[:, :, 1, None] * f_v[:, None, 6:9]
    ).reshape(k, n_w - 3)
    if not hessian:
        return g, grad, None
    tt = np.matmul(np.swapaxes(d2N.reshape(k, -1, 4), 1, 2), xm).reshape(k, 2, 2, 3)
    ttt = np.matmul(np.swapaxes(d3N.reshape(k, -1, 8), 1, 2), xm).reshape(k, 2, 2, 2, 3)
    Gaa = (
        -(
            n[:, :, None] * r[:, None, :]
            + r[:, :, None] * n[:, None, :]
            + g[:, None, None] * (eye - 3.0 * n[:, :, None] * n[:, None, :])
        )
        / (s**2)[:, None, None]
    )
    f_vv = np.zeros((k, 9, 9))
    G_rt = np.einsum("kij,kjm->kim", P / s[:, None, None], Ja)
    f_vv[:, :3, 3:] = G_rt
    f_vv[:, 3:, :3] = np.swapaxes(G_rt, 1, 2)
    G_tt = np.einsum("kji,kjl,klm->kim", Ja, Gaa, Ja)
    M = -skew(q)
    G_tt[:, :3, 3:] += M
    G_tt[:, 3:, :3] += np.swapaxes(M, 1, 2)
    f_vv[:, 3:, 3:] = G_tt

    def spread(coef: Array) -> Array:  # (k, K) -> (k, 3, 3 K): coef_a * I
        return (coef[:, None, :, None] * eye[None, :, None, :]).reshape(k, 3, n_w - 3)

    L = np.zeros((k, 9, n_w))
    L[:, :3, :3] = eye
    L[:, :3, 3:] = -spread(N)
    for al in range(2):
        L[:, 3 + 3 * al : 6 + 3 * al, 3:] = spread(dN[:, :, al])
    v_xi = np.zeros((k, 9, 2))
    v_xi[:, :3, :] = -np.swapaxes(t, 1, 2)
    v_xi[:, 3:6, :] = np.swapaxes(tt[:, 0], 1, 2)
    v_xi[:, 6:9, :] = np.swapaxes(tt[:, 1], 1, 2)
    v_xixi = np.zeros((k, 9, 2, 2))
    v_xixi[:, :3] = -np.moveaxis(tt, 3, 1)
    v_xixi[:, 3:6] = np.moveaxis(ttt[:, 0], 3, 1)
    v_xixi[:, 6:9] = np.moveaxis(ttt[:, 1], 3, 1)
    # E^T (k, 2, n_w) = (f_v . dv_w/dxi_b): zero in p; for control a, component i,
    # -dN_a,b f_r,i + d2N_a,1b f_t1,i + d2N_a,2b f_t2,i.
    Et = np.zeros((k, 2, n_w))
    for be in range(2):
        Et[:, be, 3:] = (
            -dN[:, :, be, None] * f_v[:, None, :3]
            + d2N[:, :, 0, be, None] * f_v[:, None, 3:6]
            + d2N[:, :, 1, be, None] * f_v[:, None, 6:9]
        ).reshape(k, n_w - 3)
    G_xixi = np.einsum("kub,kuv,kvc->kbc", v_xi, f_vv, v_xi) + np.einsum(
        "kv,kvbc->kbc", f_v, v_xixi
    )
    # Projection condition R_a = r . t_a: R_v (k, 2, 9).
    R_v = np.zeros((k, 2, 9))
    R_v[:, 0, :3], R_v[:, 1, :3] = t[:, 0], t[:, 1]
    R_v[:, 0, 3:6], R_v[:, 1, 6:9] = r, r
    R_w = np.matmul(R_v, L)
    R_xi = np.matmul(R_v, v_xi)
    xi_w = -np.linalg.solve(R_xi, R_w)  # (k, 2, n_w)
    Z = np.concatenate([L, xi_w, Et], axis=1)
    C = np.zeros((k, HESSIAN_RANK, HESSIAN_RANK))
    C[:, :9, :9] = f_vv
    C[:, :9, 9:11] = np.matmul(f_vv, v_xi)
    C[:, 9:11, :9] = np.swapaxes(C[:, :9, 9:11], 1, 2)
    C[:, 9:11, 9:11] = G_xixi
    C[:, 9, 11] = C[:, 10, 12] = C[:, 11, 9] = C[:, 12, 10] = 1.0
    return g, grad, (Z, C)


def mortar_surface_3d(points: Array, faces: IntArray) -> MortarSurface:
    """Set up the weighted-gap quadrature of a slave surface of quad9 faces.

    Parameters
    ----------
    points : ndarray, shape (n_points, 3)
        Reference coordinates (D0).
    faces : ndarray of int, shape (F, 9)
        The slave faces (quad9 node order).
    """
    st, gw = gauss_legendre_2d(POINTS_PER_DIRECTION)
    N, dN = quad9_shape_functions(st)
    X = points[faces]
    t1 = np.einsum("ga,fai->fgi", dN[:, :, 0], X)
    t2 = np.einsum("ga,fai->fgi", dN[:, :, 1], X)
    dA = np.linalg.norm(np.cross(t1, t2), axis=-1) * gw[None]  # (F, g)
    # Piecewise bilinear hats on the face's 3 x 3 node grid.
    hat = np.maximum(0.0, 1.0 - np.abs(st[:, None, 0] - NODE_XI[None, :, 0])) * np.maximum(
        0.0, 1.0 - np.abs(st[:, None, 1] - NODE_XI[None, :, 1])
    )  # (g, 9)
    n_faces, n_g = dA.shape
    point_id = np.arange(n_faces * n_g).reshape(n_faces, n_g)
    g_idx, a_idx = np.nonzero(hat)
    rows = faces[:, a_idx].ravel()  # global node of each (face, pair)
    pts = point_id[:, g_idx].ravel()
    coef = (hat[g_idx, a_idx][None, :] * dA[:, g_idx]).ravel()
    nodes, local = np.unique(rows, return_inverse=True)
    weight = np.bincount(local, weights=coef, minlength=len(nodes))
    order = np.argsort(local, kind="stable")
    local, pts, coef = local[order], pts[order], coef[order]
    counts = np.bincount(local, minlength=len(nodes))
    node_points = np.zeros((len(nodes), int(counts.max())), dtype=np.int64)
    node_coef = np.zeros(node_points.shape)
    slot = np.arange(len(local)) - np.repeat(np.cumsum(counts) - counts, counts)
    node_points[local, slot] = pts
    node_coef[local, slot] = coef / weight[local]
    return MortarSurface(
        nodes=nodes.astype(np.int64),
        point_nodes=np.repeat(faces, n_g, axis=0),
        point_shape=np.tile(N, (n_faces, 1)),
        node_points=node_points,
        node_coef=node_coef,
        weight=weight.astype(np.float64),
        size=np.sqrt(weight).astype(np.float64),
    )


@dataclass(frozen=True)
class FaceSurface:
    """The C0 master surface of quad9 faces, with the interface of
    :class:`~confiner.contact._grid_surface.GridSurface` (parameters in [-1, 1]^2)."""

    faces: IntArray

    def __len__(self) -> int:
        return len(self.faces)

    @property
    def ids(self) -> IntArray:
        """Control nodes of each face: its nine nodes."""
        return self.faces

    def controls(self, x: Array, faces: IntArray) -> Array:
        """Control positions of ``faces``, shape (k, 9, 3)."""
        return x[self.faces[faces]]

    def jets(self, faces: IntArray, xi: Array, order: int = 3) -> Jets:
        """The quad9 basis and its derivatives at ``xi`` (k, 2)."""
        return quad9_jets(xi)

    def candidates(self, p: Array, x: Array) -> IntArray:
        """The :data:`CANDIDATE_FACES` faces nearest each point by their centre, (k, c)."""
        k = min(CANDIDATE_FACES, len(self))
        _, cand = cKDTree(x[self.faces[:, 8]]).query(p, k=k)
        return np.asarray(cand, dtype=np.int64).reshape(len(p), k)

    box = (-1.0, 1.0)

    @functools.cached_property
    def signs(self) -> Array:
        """Every control is a node itself (no mirror images)."""
        return np.ones((*self.faces.shape, 3))


class MasterSurface(Protocol):
    """What the 3D pair needs of its master: quad9 faces or the C1 grid surface."""

    @property
    def ids(self) -> IntArray: ...
    @property
    def signs(self) -> Array: ...
    @property
    def box(self) -> tuple[float, float]: ...
    def __len__(self) -> int: ...
    def controls(self, x: Array, faces: IntArray) -> Array: ...
    def jets(self, faces: IntArray, xi: Array, order: int = 3) -> Jets: ...
    def candidates(self, p: Array, x: Array) -> IntArray: ...


#: How far beyond a patch's edge (a share of its parameter range) a projection still
#: counts as on the patch for :func:`surface_projection`'s ``nearest`` choice.
NEAREST_TOLERANCE = 0.01


def surface_projection(
    p: Array,
    x: Array,
    master: MasterSurface,
    hint: tuple[IntArray, Array] | None = None,
    nearest: bool = False,
) -> tuple[IntArray, Array, Array]:
    """Patch, projection and signed gap of each point on a master surface.

    Each point is projected on the master's candidate patches (the nearest by their
    centre); the patch whose projection is the most interior wins. Where two patches
    meet, both projections reach the shared edge together, so the choice changes
    without a jump in the gap (on a C1 master, without a kink either).

    Parameters
    ----------
    hint : (faces, xi), optional
        A patch and start per point (the last projection; face -1 for none): a point
        whose projection stays inside its hinted patch keeps it, the others search.
    nearest : bool
        Among the candidates whose projection lies on their patch, the one of the
        smallest |gap| wins instead (the most interior one where none does), "on"
        to :data:`NEAREST_TOLERANCE` of the patch: for a surface that folds over
        itself, such as a soft cell's flank rolled onto the glass under its own top,
        where a point on one side also projects inside a patch of the other (the
        validity checks; the contact keeps the default). The tolerance lets a point
        on a symmetry plane, whose projection on the curved patch there lands a
        little beyond the plane (8e-4 of the patch measured), keep that patch.
    """
    lo, hi = master.box
    centre = 0.5 * (lo + hi)
    face = np.full(len(p), -1, dtype=np.int64)
    xi = np.zeros((len(p), 2))
    gap = np.zeros(len(p))
    search = np.arange(len(p))
    if hint is not None:
        known = np.flatnonzero(hint[0] >= 0)
        if len(known):
            f = hint[0][known]
            xi_k, gap_k = project_on_surface(
                p[known],
                master.controls(x, f),
                lambda rows, xi_, order: master.jets(f[rows], xi_, order),
                np.clip(hint[1][known], lo, hi),
                master.box,
            )
            ok = np.all((xi_k >= lo) & (xi_k <= hi), axis=1)
            face[known[ok]], xi[known[ok]], gap[known[ok]] = f[ok], xi_k[ok], gap_k[ok]
            search = np.flatnonzero(face < 0)
    if len(search):
        cand = master.candidates(p[search], x)
        k = cand.shape[1]
        flat = cand.ravel()
        xi_s, gap_s = project_on_surface(
            np.repeat(p[search], k, axis=0),
            master.controls(x, flat),
            lambda rows, xi_, order: master.jets(flat[rows], xi_, order),
            np.full((len(flat), 2), centre),
            master.box,
        )
        xi_s, gap_s = xi_s.reshape(len(search), k, 2), gap_s.reshape(len(search), k)
        best = np.argmin(np.abs(xi_s - centre).max(axis=2), axis=1)
        if nearest:
            tol = NEAREST_TOLERANCE * (hi - lo)
            inside = np.all((xi_s >= lo - tol) & (xi_s <= hi + tol), axis=2)
            distance = np.where(inside, np.abs(gap_s), np.inf)
            best = np.where(np.isfinite(distance.min(axis=1)), np.argmin(distance, axis=1), best)
        rows = np.arange(len(search))
        face[search], xi[search], gap[search] = (
            cand[rows, best],
            xi_s[rows, best],
            gap_s[rows, best],
        )
    return face, xi, gap


@dataclass
class _NearGaps:
    """Gaps of all points; stencils and derivatives of the points near the master only."""

    gap: Array  # (q,)
    slot: IntArray  # (q,): row of each point in the arrays below, -1 if not near
    nodes: IntArray  # (k, 9 + K)
    signs: Array  # (k, 3 (9 + K)): +1, or -1 on a mirrored control's component
    grad: Array  # (k, 3 (9 + K))
    #: The Hessians' factors in the stencil's DOFs, d2g = Z^T C Z: Z (k, 13, 3 (9 + K))
    #: and C (k, 13, 13) (:func:`point_surface_gap_factored`); None on the residual path.
    factors: tuple[Array, Array] | None

    @property
    def hess(self) -> Array | None:
        """The Hessians themselves, (k, 3 (9 + K), 3 (9 + K)) (for checks)."""
        if self.factors is None:
            return None
        Z, C = self.factors
        return np.matmul(np.swapaxes(Z, 1, 2), np.matmul(C, Z))


@dataclass
class MortarContact3D(MortarContact):
    """Frictionless contact of a 3D slave surface (weighted gaps) on a master surface.

    Parameters
    ----------
    name : str
    surface : MortarSurface
        Slave side (:func:`mortar_surface_3d`: nine nodes per point).
    master : FaceSurface or GridSurface
        The master surface, normals outward (gap positive outside).
    penalty : ndarray, shape (n,)
        Augmented-Lagrangian penalty per slave node (pressure per length).
    near : float
        Distance (D0) beyond which a point is treated as certainly separated.
    """

    master: MasterSurface  # type: ignore[assignment]

    def __post_init__(self) -> None:
        self.multiplier = np.zeros(len(self.surface))
        self._master_nodes = np.unique(self.master.ids)
        n_q = len(self.surface.point_nodes)
        # The last projection of every point: the start of the next (Newton iterates
        # and line-search trials move the points little).
        self._hint = (np.full(n_q, -1, dtype=np.int64), np.zeros((n_q, 2)))
        self._last_projection: tuple[Array, IntArray, IntArray, Array, Array] | None = None

    def _project(self, p: Array, x: Array, idx: IntArray) -> tuple[IntArray, Array, Array]:
        """Projections of the points ``idx`` (positions ``p``), started from the last.

        The last call's are kept: a line search's accepted trial is projected for its
        energy, then again for its gradient at the same positions.
        """
        last = self._last_projection
        if last is not None and np.array_equal(last[1], idx) and np.array_equal(last[0], x):
            return last[2], last[3], last[4]
        face, xi, gap = surface_projection(
            p, x, self.master, (self._hint[0][idx], self._hint[1][idx])
        )
        self._hint[0][idx], self._hint[1][idx] = face, xi
        self._last_projection = (x.copy(), idx.copy(), face, xi, gap)
        return face, xi, gap

    def coupled_dofs(self) -> IntArray:
        """Every DOF this contact can couple (slave and master nodes)."""
        nodes = np.unique(np.concatenate([self.surface.point_nodes.ravel(), self._master_nodes]))
        return (3 * nodes[:, None] + np.arange(3)).ravel()

    def _nearest_master(self, p: Array, x: Array) -> Array:
        """Distance of each point to the nearest master node (an upper bound on |gap|)."""
        dist, _ = cKDTree(x[self._master_nodes]).query(p)
        return np.asarray(dist, dtype=float)

    def _point_distances(self, x: Array) -> Array:
        if self._cache is not None and np.array_equal(self._cache[0], x):
            return self._cache[1].gap
        p = self.surface.point_positions(x)
        gap = self._nearest_master(p, x)
        idx = np.flatnonzero(gap < self.near)
        if len(idx):
            _, _, gap[idx] = self._project(p[idx], x, idx)
        return gap

    def _point_gaps(self, x: Array, hessian: bool = False) -> _NearGaps:  # type: ignore[override]
        """Gaps of all points, stencils and gradients near the master (and their Hessians
        when asked: the residual path needs none). The last result is kept."""
        if self._cache is not None and np.array_equal(self._cache[0], x):
            cached = self._cache[1]
            assert isinstance(cached, _NearGaps)
            if cached.factors is not None or not hessian:
                return cached
        result = self._compute_point_gaps(x, hessian)
        self._cache = (x.copy(), result)  # type: ignore[assignment]
        return result

    def _compute_point_gaps(  # type: ignore[override]
        self, x: Array, hessian: bool = True
    ) -> _NearGaps:
        surf = self.surface
        p = surf.point_positions(x)
        gap = self._nearest_master(p, x)
        idx = np.flatnonzero(gap < self.near)
        slot = np.full(len(p), -1, dtype=np.int64)
        slot[idx] = np.arange(len(idx))
        k, n_s = len(idx), surf.point_nodes.shape[1]
        n_m = self.master.ids.shape[1]
        width = 3 * (n_s + n_m)
        nodes = np.zeros((k, n_s + n_m), dtype=np.int64)
        signs = np.ones((k, width))
        grad = np.zeros((k, width))
        factors = None
        if k:
            face, xi, _ = self._project(p[idx], x, idx)
            g, g_w, f_w = point_surface_gap_factored(
                p[idx],
                self.master.controls(x, face),
                self.master.jets(face, xi, 3 if hessian else 1),
                hessian,
            )
            gap[idx] = g
            nodes[:, :n_s] = surf.point_nodes[idx]
            nodes[:, n_s:] = self.master.ids[face]
            signs[:, 3 * n_s :] = self.master.signs[face].reshape(k, -1)
            s_m = signs[:, 3 * n_s :]
            Ns = surf.point_shape[idx]  # p = sum_b Ns_b y_b
            ns3 = 3 * n_s
            grad[:, :ns3] = (Ns[:, :, None] * g_w[:, None, :3]).reshape(k, ns3)
            grad[:, ns3:] = s_m * g_w[:, 3:]
            if f_w is not None:
                # The chain rule to the stencil's DOFs acts on the factor Z only.
                Zw, C = f_w
                Z = np.empty((k, HESSIAN_RANK, width))
                Z[:, :, :ns3] = (Ns[:, None, :, None] * Zw[:, :, None, :3]).reshape(
                    k, HESSIAN_RANK, ns3
                )
                Z[:, :, ns3:] = Zw[:, :, 3:] * s_m[:, None, :]
                factors = (Z, C)
        elif hessian:
            factors = (
                np.zeros((0, HESSIAN_RANK, width)),
                np.zeros((0, HESSIAN_RANK, HESSIAN_RANK)),
            )
        return _NearGaps(gap, slot, nodes, signs, grad, factors)

    def _near_rows(self, pg: _NearGaps, a: Array) -> IntArray:
        """Rows (in the near arrays) of the points that carry a force."""
        rows = pg.slot[np.flatnonzero(a != 0.0)]
        return rows[rows >= 0]

    def contribution(
        self, x: Array, geometric: bool = True, convex: bool = False
    ) -> ContactContribution:
        """Energy and derivatives at nodal positions ``x`` (see the 2D pair).

        The points that share a stencil (one slave face, one master patch) are
        summed into one block: their Hessians a_p Z_p^T C_p Z_p as one product of
        the stacked factors. With ``convex`` each point's Hessian is projected onto
        the PSD cone first, exactly, in the span of its factor (13 columns).
        """
        pg = self._point_gaps(x, hessian=True)
        _, energy, d2_gap, active, a = self._point_terms(x)
        assert pg.factors is not None
        rows = self._near_rows(pg, a)
        pts = np.flatnonzero(pg.slot >= 0)[rows]
        weight = a[pts]
        Z, C = pg.factors[0][rows], weight[:, None, None] * pg.factors[1][rows]
        if convex and geometric:
            Z = _psd_factor(Z, C)  # the Hessians F^T F
            CZ = Z
        else:
            CZ = np.matmul(C, Z)
        grad = weight[:, None] * pg.grad[rows]
        blocks = [_stencil_blocks(pg.nodes[rows], grad, Z, CZ, geometric)]
        blocks += self._node_blocks(pg, np.flatnonzero(active), d2_gap)
        return ContactContribution(float(energy.sum()), blocks)

    def force_blocks(self, x: Array) -> list[tuple[IntArray, Array]]:
        """Energy gradient only, as (dofs (k, w), grad (k, w)) blocks."""
        pg = self._point_gaps(x)
        _, _, _, _, a = self._point_terms(x)
        rows = self._near_rows(pg, a)
        pts = np.flatnonzero(pg.slot >= 0)[rows]
        return [(stencil_dofs(pg.nodes[rows], 3), a[pts, None] * pg.grad[rows])]

    def _node_blocks(  # type: ignore[override]
        self, pg: _NearGaps, act: IntArray, d2_gap: Array
    ) -> list[tuple[IntArray, Array, Array]]:
        """Per active node, d2Phi (grad g_j)(grad g_j)^T on the distinct DOFs its points touch."""
        surf = self.surface
        blocks: list[tuple[IntArray, Array, Array]] = []
        for j in act:
            used = surf.node_coef[j] != 0.0
            pts = surf.node_points[j, used]
            near = pg.slot[pts] >= 0
            rows = pg.slot[pts[near]]
            if not len(rows):
                continue
            dofs = stencil_dofs(pg.nodes[rows], 3).ravel()
            vals = (surf.node_coef[j, used][near, None] * pg.grad[rows]).ravel()
            uniq, inv = np.unique(dofs, return_inverse=True)
            v = np.bincount(inv, weights=vals, minlength=len(uniq))
            blocks.append(
                (uniq[None, :], np.zeros((1, len(uniq))), d2_gap[j] * np.outer(v, v)[None])
            )
        return blocks


def _psd_factor(Z: Array, C: Array) -> Array:
    """The factor F of the PSD parts F_p^T F_p of the Hessians Z_p^T C_p Z_p.

    With Z^T = Q R (thin QR), Z^T C Z = Q (R C R^T) Q^T and Q's columns are
    orthonormal, so the eigenpairs of the 13 x 13 matrix R C R^T are the nonzero
    ones of the Hessian: its projection onto the PSD cone (negative eigenvalues set
    to zero, as :func:`~confiner.fem._psd.project_psd` does to the full matrix) is
    F^T F with F = sqrt(max(w, 0)) V^T Q^T.
    """
    if not len(Z):
        return Z
    Q, R = np.linalg.qr(np.swapaxes(Z, 1, 2))
    S = np.matmul(R, np.matmul(0.5 * (C + np.swapaxes(C, 1, 2)), np.swapaxes(R, 1, 2)))
    w, V = np.linalg.eigh(S)
    F = np.sqrt(np.maximum(w, 0.0))[:, :, None] * np.matmul(
        np.swapaxes(V, 1, 2), np.swapaxes(Q, 1, 2)
    )
    return np.asarray(F)


def _stencil_blocks(
    nodes: IntArray, grad: Array, Z: Array, CZ: Array, geometric: bool
) -> tuple[IntArray, Array, Array]:
    """The points' gradients and Hessians Z^T (C Z) summed over the points that share a
    stencil: (dofs (m, w), grad (m, w), hess (m, w, w)), one row per distinct stencil."""
    width = grad.shape[1]
    if not len(nodes):
        return stencil_dofs(nodes, 3), grad, np.zeros((0, width, width))
    stencils, group = np.unique(nodes, axis=0, return_inverse=True)
    group = group.ravel()
    m = len(stencils)
    summed = np.zeros((m, width))
    np.add.at(summed, group, grad)
    hess = np.zeros((m, width, width))
    if geometric:
        order = np.argsort(group, kind="stable")
        bounds = np.searchsorted(group[order], np.arange(m + 1))
        rank = Z.shape[1]
        for j in range(m):
            members = order[bounds[j] : bounds[j + 1]]
            # One BLAS product per stencil: sum_p Z_p^T (C Z)_p.
            np.matmul(
                Z[members].reshape(-1, width).T,
                CZ[members].reshape(len(members) * rank, width),
                out=hess[j],
            )
    return stencil_dofs(stencils, 3), summed, hess


__all__ = [
    "FaceSurface",
    "MortarContact3D",
    "mortar_surface_3d",
    "point_face_gap",
    "point_surface_gap",
    "point_surface_gap_factored",
    "project_on_faces",
    "project_on_surface",
    "surface_projection",
]
