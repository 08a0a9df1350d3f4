"""Weighted-gap (mortar-type) frictionless contact of a slave surface on a master curve.

Enforcing the gap at every slave node of quadratic edges (node-to-segment) gives
pressures that alternate between corner and mid nodes and a zig-zag interface;
enforcing it at every Gauss point over-constrains. Here each slave node j gets
one constraint on its *weighted gap*

    g_j = (1 / W_j) * integral(phi_j * g ds),   W_j = integral(phi_j ds),

with phi_j the piecewise-linear hat of node j along the slave node chain and the
integral over the slave surface (4 Gauss points per quadratic edge, geometry
quadratic, axisymmetric measure 2 pi r ds). One constraint per node, integrated
over the surface: smooth pressures and no locking. The augmented Lagrangian per
node is W_j / (2 p_j) * <lambda_j - p_j g_j>_+^2, lambda_j the nodal pressure.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from confiner._jit import compiled_kernels_available
from confiner.contact._compiled import mortar_point_gaps, polyline_distance
from confiner.contact._curve import (
    SmoothMasterCurve,
    point_curve_distance,
    point_curve_gap,
    project_curve,
    smooth_master_curve,
)
from confiner.contact._terms import ContactContribution, al_terms, stencil_dofs
from confiner.fem._kinematics import Kinematics
from confiner.fem._psd import project_psd
from confiner.fem._quad9 import edge_shape_functions, gauss_legendre_1d

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class MortarSurface:
    """Quadrature of a slave chain of quadratic edges and the node-hat couplings.

    Attributes
    ----------
    nodes : ndarray of int, shape (n,)
        Slave chain nodes (one constraint each).
    point_nodes : ndarray of int, shape (q, k)
        Nodes of each quadrature point's edge (2D: 3) or face (3D: 9,
        :func:`confiner.contact._mortar3d.mortar_surface_3d`).
    point_shape : ndarray, shape (q, k)
        Their shape functions at each point.
    node_points : ndarray of int, shape (n, 4)
        The quadrature points in each node's support (padded with coefficient 0).
    node_coef : ndarray, shape (n, 4)
        phi_j(q) * dA_q / W_j.
    weight : ndarray, shape (n,)
        W_j (axisymmetric: includes 2 pi r).
    size : ndarray, shape (n,)
        Tributary length of each node (penalty scaling).
    """

    nodes: IntArray
    point_nodes: IntArray
    point_shape: Array
    node_points: IntArray
    node_coef: Array
    weight: Array
    size: Array

    def point_positions(self, x: Array) -> Array:
        """Current positions of the quadrature points."""
        return np.einsum("qk,qki->qi", self.point_shape, x[self.point_nodes])

    def __len__(self) -> int:
        return len(self.nodes)


def mortar_surface(points: Array, edges: IntArray, kinematics: Kinematics) -> MortarSurface:
    """Set up the weighted-gap quadrature of a chain of quadratic slave edges."""
    s, gw = gauss_legendre_1d(4)
    N, dN = edge_shape_functions(s)
    X = points[edges]
    pos = np.einsum("gk,mki->mgi", N, X)
    jac = np.linalg.norm(np.einsum("gk,mki->mgi", dN, X), axis=-1)
    dA = jac * gw[None] * kinematics.volume_factor(pos[..., 0])
    dS = jac * gw[None]
    m, n_g = jac.shape
    chain = np.concatenate([edges[:, :2].ravel(), edges[-1:, 2]])
    # Hat functions along the chain: on edge e, chain positions 2e, 2e+1, 2e+2 at s = -1, 0, 1.
    lo = np.where(s < 0, 0, 1)  # sub-segment of each Gauss point
    frac = np.where(s < 0, s + 1.0, s)  # position within the sub-segment
    left = 2 * np.arange(m)[:, None] + lo[None, :]
    pairs = [(left, 1.0 - frac[None, :]), (left + 1, np.broadcast_to(frac[None, :], (m, n_g)))]
    n_chain = len(chain)
    point_id = np.arange(m * n_g).reshape(m, n_g)
    rows, pts, coef, length = [], [], [], []
    for node_pos, phi in pairs:
        rows.append(node_pos.ravel())
        pts.append(point_id.ravel())
        coef.append((phi * dA).ravel())
        length.append((phi * dS).ravel())
    rows_a = np.concatenate(rows)
    pts_a = np.concatenate(pts)
    coef_a = np.concatenate(coef)
    weight = np.bincount(rows_a, weights=coef_a, minlength=n_chain)
    size = np.bincount(rows_a, weights=np.concatenate(length), minlength=n_chain)
    order = np.argsort(rows_a, kind="stable")
    rows_a, pts_a, coef_a = rows_a[order], pts_a[order], coef_a[order]
    counts = np.bincount(rows_a, minlength=n_chain)
    width = int(counts.max())
    node_points = np.zeros((n_chain, width), dtype=np.int64)
    node_coef = np.zeros((n_chain, width))
    slot = np.arange(len(rows_a)) - np.repeat(np.cumsum(counts) - counts, counts)
    node_points[rows_a, slot] = pts_a
    node_coef[rows_a, slot] = coef_a
    keep = weight > 1e-14 * weight.max()
    node_coef[keep] /= weight[keep, None]
    return MortarSurface(
        nodes=chain[keep],
        point_nodes=np.repeat(edges, n_g, axis=0),
        point_shape=np.tile(N, (m, 1)),
        node_points=node_points[keep],
        node_coef=node_coef[keep],
        weight=weight[keep],
        size=size[keep],
    )


def _chord_distance(points: Array, x: Array, edges: IntArray) -> Array:
    """Distance from points to the polyline through all master nodes (unsigned)."""
    chain = np.concatenate([edges[:, :2].ravel(), edges[-1:, 2]])
    if compiled_kernels_available():
        return polyline_distance(points, x[chain])
    a = x[chain[:-1]]
    e = x[chain[1:]] - a
    rel = points[:, None, :] - a[None]
    t = np.clip(
        (rel[..., 0] * e[:, 0] + rel[..., 1] * e[:, 1]) / (e[:, 0] ** 2 + e[:, 1] ** 2), 0, 1
    )
    dx = rel[..., 0] - t * e[:, 0]
    dy = rel[..., 1] - t * e[:, 1]
    return np.sqrt((dx * dx + dy * dy).min(axis=1))


@dataclass
class _PointGaps:
    gap: Array  # (q,)
    nodes: IntArray  # (q, 10): 3 slave edge nodes + 7 master control nodes
    grad: Array  # (q, 20)
    hess: Array  # (q, 20, 20)


@dataclass
class MortarContact:
    """Frictionless contact of a slave surface (weighted gaps) on a C1 master curve.

    Parameters
    ----------
    name : str
    surface : MortarSurface
        Slave side.
    master : ndarray of int, shape (m, 3)
        Master quadratic edges in order, body on the left, ending on the axis.
    penalty : ndarray, shape (n,)
        Augmented-Lagrangian penalty per slave node (pressure per length).
    near : float
        Distance (D0) beyond which a point is treated as certainly separated.
    consistent : bool
        The master curve's tangent corrections hand a uniform load on as the quadratic
        edges do (``contact.master_curve = "consistent"``, :func:`smooth_master_curve`).
    """

    name: str
    surface: MortarSurface
    master: IntArray
    penalty: Array
    near: float = 0.25
    consistent: bool = False
    multiplier: Array = field(init=False)
    curve: SmoothMasterCurve = field(init=False)
    _cache: tuple[Array, _PointGaps] | None = field(init=False, default=None, repr=False)

    def __post_init__(self) -> None:
        self.multiplier = np.zeros(len(self.surface))
        self.curve = smooth_master_curve(self.master, mirror_end=True, consistent=self.consistent)

    def coupled_dofs(self) -> IntArray:
        """Every DOF this contact can couple (slave and master nodes)."""
        nodes = np.unique(np.concatenate([self.surface.point_nodes.ravel(), self.master.ravel()]))
        return (2 * nodes[:, None] + np.arange(2)).ravel()

    def _point_distances(self, x: Array) -> Array:
        """Gaps of all quadrature points without derivatives (same values as ``_point_gaps``)."""
        if self._cache is not None and np.array_equal(self._cache[0], x):
            return self._cache[1].gap
        p = self.surface.point_positions(x)
        gap = _chord_distance(p, x, self.master)
        idx = np.flatnonzero(gap < self.near)
        if len(idx):
            gap[idx] = point_curve_distance(p[idx], x, self.curve)
        return gap

    def _point_gaps(self, x: Array) -> _PointGaps:
        """Gaps of all quadrature points; exact derivatives only near the master.

        Points farther than ``near`` from every master chord cannot be in
        contact; they get their chord distance and zero derivatives. The last
        result is kept: the gradient and the tangent are evaluated at the same
        positions in every Newton iteration.
        """
        if self._cache is not None and np.array_equal(self._cache[0], x):
            return self._cache[1]
        result = self._compute_point_gaps(x)
        self._cache = (x.copy(), result)
        return result

    def _compute_point_gaps(self, x: Array) -> _PointGaps:
        surf = self.surface
        p = surf.point_positions(x)
        n_q = len(p)
        chord = _chord_distance(p, x, self.master)
        near = chord < self.near
        gap = chord.copy()
        nodes = np.zeros((n_q, 10), dtype=np.int64)
        nodes[:, :3] = surf.point_nodes
        nodes[:, 3:] = self.master[0, 0]
        grad = np.zeros((n_q, 20))
        hess = np.zeros((n_q, 20, 20))
        idx = np.flatnonzero(near)
        if len(idx) and compiled_kernels_available():
            curve = self.curve
            seg, xi = project_curve(curve, p[idx], x)
            gap[idx], grad[idx], hess[idx] = mortar_point_gaps(
                p[idx], surf.point_shape[idx], seg, xi, x, curve
            )
            nodes[idx, 3:] = curve.ids[seg]
        elif len(idx):
            res = point_curve_gap(p[idx], np.zeros(len(idx), dtype=np.int64), x, self.curve)
            N = surf.point_shape[idx]  # (k, 3)
            gap[idx] = res.gap
            nodes[idx, 3:] = res.nodes[:, 1:]
            # Chain rule from the point p = sum_k N_k x_k to its 3 edge nodes.
            g_p, g_c = res.grad[:, :2], res.grad[:, 2:]
            grad[idx, :6] = (N[:, :, None] * g_p[:, None, :]).reshape(len(idx), 6)
            grad[idx, 6:] = g_c
            H = res.hess
            h_pp, h_pc, h_cc = H[:, :2, :2], H[:, :2, 2:], H[:, 2:, 2:]
            block = np.zeros((len(idx), 20, 20))
            block[:, :6, :6] = (
                (N[:, :, None, None, None] * N[:, None, None, :, None] * h_pp[:, None, :, None, :])
                .transpose(0, 1, 2, 3, 4)
                .reshape(len(idx), 6, 6)
            )
            block[:, :6, 6:] = (N[:, :, None, None] * h_pc[:, None, :, :]).reshape(len(idx), 6, 14)
            block[:, 6:, :6] = np.swapaxes(block[:, :6, 6:], 1, 2)
            block[:, 6:, 6:] = h_cc
            hess[idx] = block
        return _PointGaps(gap, nodes, grad, hess)

    def weighted_gaps(self, x: Array) -> Array:
        """Weighted gap of every slave node."""
        gap = self._point_distances(x)
        return np.einsum("nt,nt->n", self.surface.node_coef, gap[self.surface.node_points])

    def energy(self, x: Array) -> float:
        """Augmented-Lagrangian energy only (no Hessian blocks; line-search path)."""
        e, _, _, _ = al_terms(
            self.weighted_gaps(x), self.surface.weight, self.penalty, self.multiplier
        )
        return float(e.sum())

    def gaps(self, x: Array) -> Array:
        """Weighted gaps (the constrained quantity)."""
        return self.weighted_gaps(x)

    def point_gaps(self, x: Array) -> Array:
        """Gaps at the quadrature points (for penetration checks)."""
        return self._point_distances(x)

    def contribution(self, x: Array, geometric: bool = True, convex: bool = False):
        """Energy and derivatives at nodal positions ``x``.

        With ``convex``, each point's geometric (gap-curvature) block is projected
        onto the PSD cone: a pressure on the curved master surface destabilises
        its tangential node motions (negative stiffness), see
        :mod:`confiner.fem._psd`.
        """
        pg, energy, d2_gap, active, a = self._point_terms(x)
        used = a != 0.0
        point_hess = (
            a[used, None, None] * pg.hess[used]
            if geometric
            else np.zeros((int(used.sum()), *pg.hess.shape[1:]))
        )
        if convex and geometric:
            point_hess = project_psd(point_hess)
        blocks = [(self._stencil(pg.nodes[used]), a[used, None] * pg.grad[used], point_hess)]
        blocks += self._node_blocks(pg, np.flatnonzero(active), d2_gap)
        return ContactContribution(float(energy.sum()), blocks)

    def _stencil(self, nodes: IntArray) -> IntArray:
        """Global DOFs of each row of node stencils."""
        return stencil_dofs(nodes)

    def _node_blocks(
        self, pg: _PointGaps, act: IntArray, d2_gap: Array
    ) -> list[tuple[IntArray, Array, Array]]:
        """Per active node: d2Phi (grad g_j)(grad g_j)^T over the union of its points' stencils."""
        if not len(act):
            return []
        surf = self.surface
        pts = surf.node_points[act]  # (k, t)
        v = (surf.node_coef[act][:, :, None] * pg.grad[pts]).reshape(len(act), -1)
        node_dofs = stencil_dofs(pg.nodes[pts].reshape(len(act), -1))
        h_node = d2_gap[act, None, None] * v[:, :, None] * v[:, None, :]
        return [(node_dofs, np.zeros_like(v), h_node)]

    def _point_terms(self, x: Array) -> tuple[_PointGaps, Array, Array, NDArray[np.bool_], Array]:
        """Point gaps, nodal AL terms and a_q = sum_j dPhi/dg_j coef_jq per point.

        Returns ``(point_gaps, energy, d2_gap, active, a)``, shared by the gradient
        (:meth:`force_blocks`) and the Hessian (:meth:`contribution`) paths.
        """
        surf = self.surface
        pg = self._point_gaps(x)
        coef = surf.node_coef
        g_node = np.einsum("nt,nt->n", coef, pg.gap[surf.node_points])
        energy, d_gap, d2_gap, active = al_terms(g_node, surf.weight, self.penalty, self.multiplier)
        a: Array = np.bincount(
            surf.node_points.ravel(), weights=(d_gap[:, None] * coef).ravel(), minlength=len(pg.gap)
        ).astype(float, copy=False)
        return pg, energy, d2_gap, active, a

    def force_blocks(self, x: Array) -> list[tuple[IntArray, Array]]:
        """Energy gradient only, as (dofs (k, 20), grad (k, 20)) blocks (the residual path).

        The same gradient as :meth:`contribution`, without its Hessian blocks.
        """
        pg, _, _, _, a = self._point_terms(x)
        used = a != 0.0
        return [(self._stencil(pg.nodes[used]), a[used, None] * pg.grad[used])]

    def pressure(self, x: Array) -> Array:
        """Nodal contact pressure <lambda - p g>_+."""
        return np.maximum(self.multiplier - self.penalty * self.weighted_gaps(x), 0.0)

    def nodal_pressure(self, x: Array) -> tuple[IntArray, Array]:
        """Pressure at the slave nodes: (node ids, pressure)."""
        return self.surface.nodes, self.pressure(x)

    def positions(self, x: Array) -> Array:
        """Current positions of the slave nodes."""
        return x[self.surface.nodes]

    def update_multipliers(self, x: Array) -> None:
        """Uzawa update of the multipliers."""
        self.multiplier = self.pressure(x)
