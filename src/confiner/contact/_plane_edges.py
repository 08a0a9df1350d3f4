"""Contact of a chain of quadratic edges with a rigid plane (the glass) along the edges.

Node-to-plane constraints hold the nodes of a quadratic edge on the plane but not
the edge between them: where a soft cell's bulge rolls onto the glass, the edge
through a node on the glass and a node above it dips below the plane between
them (an eighth of the rise: 3.5e-3 D0 at E_cell/E_gel = 0.01). Here every edge
is sampled at ``per_edge + 1`` equally spaced points (its 3 nodes among them; 4
intervals per edge by default, every other point the validity check samples,
:func:`confiner.results._validity.sampled_penetrations`), and each point q gets
its own constraint g_q = x_axis(q) - level >= 0, with the augmented-Lagrangian
energy

    Phi_q = w_q / (2 p_q) * <lambda_q - p_q g_q>_+^2,

w_q the integral of the point's hat along the sampled chain (axisymmetric: times
2 pi r) and p_q the penalty over the hat's length. Against a plane the gap is
linear in the nodal coordinates, g_q = sum_k N_k(s_q) x_k,axis - level over the
edge's 3 nodes: its Hessian is zero and the blocks d2Phi N N^T are positive
semi-definite. A flat contact zone satisfies every point constraint at once (the
rigid plane cannot lock); only the split of the contact force between the points
of an edge is not unique, which the Uzawa updates leave as it comes. Twice as
many points (8 per edge) left the Uzawa loop short of the KKT tolerance on the
coarse suspended sphere (residual stalled at 8e-6 D0 after 30 updates): the more
redundant the constraints, the worse the accelerated updates do. With ``dim = 3`` the
same contact holds the 3D cell surface's points (its faces' Bernstein control points,
:mod:`confiner.contact._plane_faces`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from confiner.contact._terms import ContactContribution, al_terms
from confiner.fem._kinematics import Kinematics
from confiner.fem._quad9 import edge_shape_functions, gauss_legendre_1d

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Intervals per edge between the constrained points (the points s = -1, -1/2, 0, 1/2, 1).
GLASS_POINTS_PER_EDGE = 4


@dataclass(frozen=True)
class SampledSurface:
    """Points of a surface (a chain of quadratic edges in 2D, quad9 faces in 3D), each
    with the nodes of its edge or face, their shape functions there, and its hat weight.

    Attributes
    ----------
    point_nodes : ndarray of int, shape (q, k)
        The edge's (k = 3) or face's (k = 9) nodes of each point; points shared by
        two edges or faces appear once.
    point_shape : ndarray, shape (q, k)
        The edge's or face's shape functions at each point.
    weight : ndarray, shape (q,)
        Reference area of each point's hat on the sampled surface
        (axisymmetric: integral of 2 pi r ds; plane strain: per unit depth).
    size : ndarray, shape (q,)
        Reference length of each point's hat (penalty scaling; in 3D the square
        root of its area).
    node_point : ndarray of int, shape (q,)
        The mesh node at which the point's pressure is reported (output only): the
        node at the point where the point is a node; a Bernstein control point's own
        node (an edge's middle, a face's centre); else -1.
    """

    point_nodes: IntArray
    point_shape: Array
    weight: Array
    size: Array
    node_point: IntArray

    def positions(self, x: Array) -> Array:
        """Current positions of the points from nodal positions ``x`` (n_points, dim)."""
        return np.einsum("qk,qki->qi", self.point_shape, x[self.point_nodes])

    def __len__(self) -> int:
        return len(self.weight)


def _weighted(samples: SampledSurface) -> SampledSurface:
    """``samples`` without its points of zero weight (none on the confiner's chains)."""
    keep = samples.weight > 1e-14 * samples.weight.max()
    return SampledSurface(
        point_nodes=samples.point_nodes[keep],
        point_shape=samples.point_shape[keep],
        weight=samples.weight[keep],
        size=samples.size[keep],
        node_point=samples.node_point[keep],
    )


def edge_samples(
    points: Array, edges: IntArray, kinematics: Kinematics, per_edge: int = GLASS_POINTS_PER_EDGE
) -> SampledSurface:
    """Sample a chain of 3-node edges at ``per_edge + 1`` points each (ends shared).

    Each point's weight integrates its piecewise-linear hat over the two
    sub-segments it touches (3 Gauss points each, along the quadratic edge,
    axisymmetric measure 2 pi r ds), so the weights sum to the surface's area.
    Points of zero weight (none on these chains) are dropped.

    Examples
    --------
    >>> import numpy as np
    >>> from confiner.fem import PlaneStrain
    >>> pts = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]])
    >>> s = edge_samples(pts, np.array([[0, 1, 2]]), PlaneStrain(), per_edge=4)
    >>> s.weight.round(3).tolist(), s.node_point.tolist()
    ([0.125, 0.25, 0.25, 0.25, 0.125], [0, -1, 1, -1, 2])
    """
    m = len(edges)
    s_pts = np.linspace(-1.0, 1.0, per_edge + 1)
    n_chain = m * per_edge + 1
    # Point i of edge e is chain point e * per_edge + i.
    chain_edge = np.minimum(np.arange(n_chain) // per_edge, m - 1)
    chain_s = np.where(np.arange(n_chain) == n_chain - 1, 1.0, s_pts[np.arange(n_chain) % per_edge])
    point_shape, _ = edge_shape_functions(chain_s)
    point_nodes = edges[chain_edge]
    node_point = np.full(n_chain, -1, dtype=np.int64)
    at_node = np.isclose(chain_s, -1.0) | np.isclose(chain_s, 0.0) | np.isclose(chain_s, 1.0)
    local = np.rint(chain_s[at_node] + 1.0).astype(np.int64)
    node_point[at_node] = point_nodes[at_node, local]
    # Hat integrals: 3 Gauss points in each sub-segment [s_i, s_i+1] of each edge.
    g, gw = gauss_legendre_1d(3)
    half = 0.5 * (s_pts[1] - s_pts[0])
    sub_lo = s_pts[:-1]
    s_q = sub_lo[:, None] + half * (g[None, :] + 1.0)  # (per_edge, 3)
    N, dN = edge_shape_functions(s_q.ravel())
    X = points[edges]  # (m, 3, 2)
    pos = np.einsum("gk,mki->mgi", N, X)
    jac = np.linalg.norm(np.einsum("gk,mki->mgi", dN, X), axis=-1)
    dS = (jac * np.tile(gw, per_edge)[None, :] * half).reshape(m, per_edge, 3)
    dA = dS * kinematics.volume_factor(pos[..., 0]).reshape(m, per_edge, 3)
    frac = 0.5 * (g + 1.0)  # position of the Gauss points within the sub-segment
    left = np.arange(m)[:, None] * per_edge + np.arange(per_edge)[None, :]
    weight = np.zeros(n_chain)
    size = np.zeros(n_chain)
    for hat, offset in ((1.0 - frac, 0), (frac, 1)):
        np.add.at(weight, left + offset, dA @ hat)
        np.add.at(size, left + offset, dS @ hat)
    return _weighted(SampledSurface(point_nodes, point_shape, weight, size, node_point))


def bernstein_samples(points: Array, edges: IntArray, kinematics: Kinematics) -> SampledSurface:
    """The Bernstein control points of a chain of 3-node edges, as constrained points.

    An edge's quadratic z(t) = b0 (1 - t)^2 + 2 b1 t (1 - t) + b2 t^2 lies above the
    plane wherever its Bernstein coefficients do (the convex hull property): b0 and b2
    are the corner nodes' values and b1 = 2 z_M - (z_A + z_B) / 2. One constraint per
    corner node and one per edge, as many as the chain's nodes: no two are redundant
    on a flat contact zone (points along the edges are, and their Uzawa loop can
    stall), and no point of an edge can cross the plane between them. Each point's
    weight is its Bernstein function's integral (axisymmetric: times 2 pi r); with
    every multiplier equal to a pressure p the nodal forces are the quadratic edge's
    consistent ones, p L (1/6, 4/6, 1/6) on a straight edge. The price: an edge
    that touches the plane between its nodes (a tangent parabola, b1 < 0) is held
    off it, so the contact line moves to a node; at most one edge per contact line.

    Examples
    --------
    >>> import numpy as np
    >>> from confiner.fem import PlaneStrain
    >>> pts = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.5, 0.0], [2.0, 0.0]])
    >>> s = bernstein_samples(pts, np.array([[0, 1, 2], [2, 3, 4]]), PlaneStrain())
    >>> s.weight.round(4).tolist(), s.node_point.tolist()
    ([0.3333, 0.3333, 0.6667, 0.3333, 0.3333], [0, 1, 2, 3, 4])
    """
    edges = np.asarray(edges, dtype=np.int64)
    m = len(edges)
    n_chain = 2 * m + 1  # corner, control, corner, control, ..., corner
    point_nodes = np.empty((n_chain, 3), dtype=np.int64)
    point_nodes[0:-1:2] = edges
    point_nodes[1::2] = edges
    point_nodes[-1] = edges[-1]
    point_shape = np.zeros((n_chain, 3))
    point_shape[0:-1:2, 0] = 1.0
    point_shape[1::2] = (-0.5, 2.0, -0.5)
    point_shape[-1, 2] = 1.0
    node_point = np.full(n_chain, -1, dtype=np.int64)
    node_point[0:-1:2] = edges[:, 0]
    node_point[1::2] = edges[:, 1]  # each edge's control point reports at its middle node
    node_point[-1] = edges[-1, 2]
    g, gw = gauss_legendre_1d(4)
    N, dN = edge_shape_functions(g)
    X = points[edges]  # (m, 3, 2)
    pos = np.einsum("gk,mki->mgi", N, X)
    dS = np.linalg.norm(np.einsum("gk,mki->mgi", dN, X), axis=-1) * gw[None, :]
    dA = dS * kinematics.volume_factor(pos[..., 0])
    t = 0.5 * (g + 1.0)
    bern = np.stack([(1 - t) ** 2, 2 * t * (1 - t), t**2], axis=1)  # (gauss, 3)
    weight = np.zeros(n_chain)
    size = np.zeros(n_chain)
    first = 2 * np.arange(m)
    for k in range(3):
        np.add.at(weight, first + k, dA @ bern[:, k])
        np.add.at(size, first + k, dS @ bern[:, k])
    return _weighted(SampledSurface(point_nodes, point_shape, weight, size, node_point))


@dataclass
class SampledPlaneContact:
    """Contact of sampled surface points with the rigid plane ``x[axis] >= level``.

    Parameters
    ----------
    name : str
    surface : SampledSurface
        Slave points along the edges.
    penalty : ndarray, shape (q,)
        Augmented-Lagrangian penalty per point (pressure per length).
    axis : int
        The plane's normal direction (1: z, the glass in 2D; 2 in 3D).
    level : float
        The plane's position along ``axis`` (D0).
    dim : int
        Coordinates per node (2, or 3 for a surface of quad9 faces,
        :func:`confiner.contact.face_bernstein_samples`).
    """

    name: str
    surface: SampledSurface
    penalty: Array
    axis: int = 1
    level: float = 0.0
    dim: int = 2
    multiplier: Array = field(init=False)

    def __post_init__(self) -> None:
        self.multiplier = np.zeros(len(self.surface))

    def coupled_dofs(self) -> IntArray:
        """Every DOF this contact can couple (the normal DOFs of its edge nodes)."""
        return self.dim * np.unique(self.surface.point_nodes) + self.axis

    def gaps(self, x: Array) -> Array:
        """Gap of every point (the constrained quantity, D0)."""
        return self.surface.positions(x)[:, self.axis] - self.level

    def point_gaps(self, x: Array) -> Array:
        """Gaps at the points (for penetration checks, D0)."""
        return self.gaps(x)

    def _dofs(self, rows: NDArray[np.bool_]) -> IntArray:
        return self.dim * self.surface.point_nodes[rows] + self.axis

    def contribution(
        self, x: Array, geometric: bool = True, convex: bool = False
    ) -> ContactContribution:
        """Energy and derivatives at nodal positions ``x``.

        The blocks d2Phi N N^T are PSD already and there is no geometric term
        (``geometric`` and ``convex`` are accepted for the common interface).
        """
        surf = self.surface
        energy, d_gap, d2_gap, active = al_terms(
            self.gaps(x), surf.weight, self.penalty, self.multiplier
        )
        n = surf.point_shape[active]
        grad = d_gap[active, None] * n
        hess = d2_gap[active, None, None] * n[:, :, None] * n[:, None, :]
        return ContactContribution(float(energy.sum()), [(self._dofs(active), grad, hess)])

    def force_blocks(self, x: Array) -> list[tuple[IntArray, Array]]:
        """Energy gradient only, as (dofs (k, 3), grad (k, 3)) blocks (the residual path)."""
        surf = self.surface
        _, d_gap, _, _ = al_terms(self.gaps(x), surf.weight, self.penalty, self.multiplier)
        loaded = d_gap != 0.0
        return [(self._dofs(loaded), d_gap[loaded, None] * surf.point_shape[loaded])]

    def energy(self, x: Array) -> float:
        """Augmented-Lagrangian energy only (no derivatives; line-search path)."""
        e, _, _, _ = al_terms(self.gaps(x), self.surface.weight, self.penalty, self.multiplier)
        return float(e.sum())

    def positions(self, x: Array) -> Array:
        """Current positions of the points."""
        return self.surface.positions(x)

    def pressure(self, x: Array) -> Array:
        """Contact pressure <lambda - p g>_+ at every point (E_gel)."""
        return np.maximum(self.multiplier - self.penalty * self.gaps(x), 0.0)

    def nodal_pressure(self, x: Array) -> tuple[IntArray, Array]:
        """Pressure at the points' report nodes (``node_point``): (node ids, pressure)."""
        at = self.surface.node_point >= 0
        return self.surface.node_point[at], self.pressure(x)[at]

    def update_multipliers(self, x: Array) -> None:
        """Uzawa update of the multipliers."""
        self.multiplier = self.pressure(x)
