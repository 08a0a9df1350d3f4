"""Points on a surface of quad9 faces at which the glass holds it (3D).

Node-to-plane constraints hold the nodes of a quad9 face on the glass but not the
face between them: where a soft cell's flank rolls onto the glass, a face with some
nodes on the glass and some above it dips below the plane between them (1.7e-3 D0 at
E_cell/E_gel = 0.1 on the default 3D mesh, docs/3d.md). As in 2D
(:func:`confiner.contact.edge_samples`), every face is sampled on a regular grid of
``(per_edge + 1)^2`` points (its 9 nodes among them for an even ``per_edge``), the
points on shared edges and corners once, and each point q gets its own constraint
g_q = sum_k N_k(xi_q) x_k,z - level >= 0 (:class:`confiner.contact.SampledPlaneContact`
with ``dim = 3``): linear in the face's 9 nodal z, so the contact's Hessian blocks
are d2Phi N N^T, positive semi-definite. Each point's weight is the integral of its
bilinear hat over the grid's sub-cells around it (3 x 3 Gauss points in each, on
the curved face), so the weights sum to the surface's area; its size (the penalty's
length) is the weight's square root.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.contact._plane_edges import SampledSurface
from confiner.fem._quad9 import gauss_legendre_1d
from confiner.fem._quad9 import shape_functions as quad9_shape_functions

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Intervals per face edge by default: the points s, t = -1, -1/2, 0, 1/2, 1. The
#: model takes 2D's choice per cell shape (:data:`confiner.model._glass.PER_EDGE`):
#: the attached cell at the validity check's 8, the resting sphere at 4.
GLASS_POINTS_PER_FACE_EDGE = 4


def _hat_matrix(per_edge: int) -> tuple[Array, Array, Array]:
    """The sub-cells' Gauss points on a face, their weights, and the grid's hats there.

    Returns
    -------
    xi : ndarray, shape (per_edge^2 * 9, 2)
        Reference coordinates of the Gauss points (3 x 3 in each sub-cell).
    w : ndarray, shape (per_edge^2 * 9,)
        Their Gauss weights (the sub-cell's Jacobian (h/2)^2 included).
    hats : ndarray, shape (per_edge^2 * 9, (per_edge + 1)^2)
        Each grid point's bilinear hat at each Gauss point.
    """
    m = per_edge
    s_grid = np.linspace(-1.0, 1.0, m + 1)
    half = 0.5 * (s_grid[1] - s_grid[0])
    g, gw = gauss_legendre_1d(3)
    frac = 0.5 * (g + 1.0)
    xi, w, rows, cols, vals = [], [], [], [], []
    k = 0
    for ci in range(m):
        for cj in range(m):
            for a, wa in zip(frac, gw, strict=True):
                for b, wb in zip(frac, gw, strict=True):
                    xi.append((s_grid[ci] + 2.0 * half * a, s_grid[cj] + 2.0 * half * b))
                    w.append(wa * wb * half * half)
                    for di, hi in ((0, 1.0 - a), (1, a)):
                        for dj, hj in ((0, 1.0 - b), (1, b)):
                            rows.append(k)
                            cols.append((ci + di) * (m + 1) + (cj + dj))
                            vals.append(hi * hj)
                    k += 1
    hats = np.zeros((k, (m + 1) ** 2))
    np.add.at(hats, (np.array(rows), np.array(cols)), np.array(vals))
    return np.array(xi), np.array(w), hats


def face_samples(
    points: Array, faces: IntArray, per_edge: int = GLASS_POINTS_PER_FACE_EDGE
) -> SampledSurface:
    """Sample a surface of quad9 faces on a ``(per_edge + 1)^2`` grid per face.

    Parameters
    ----------
    points : ndarray, shape (n_points, 3)
        Reference node coordinates (D0).
    faces : ndarray of int, shape (F, 9)
        The faces' nodes in quad9 order (a conforming surface: the points on a
        shared edge coincide and are kept once).
    per_edge : int
        Intervals along each face edge.

    Returns
    -------
    SampledSurface
        The points with their faces' nodes and shape functions, their hat areas
        (D0^2; summing to the surface's area) and sizes (square roots of the areas),
        and the mesh node at each point that is one (else -1).

    Examples
    --------
    >>> import numpy as np
    >>> from confiner.fem._quad9 import NODE_XI
    >>> pts = np.column_stack([(NODE_XI + 1.0) / 2.0, np.zeros(9)])  # the unit square
    >>> s = face_samples(pts, np.arange(9)[None, :], per_edge=2)
    >>> len(s), round(float(s.weight.sum()), 12), sorted(s.node_point.tolist())
    (9, 1.0, [0, 1, 2, 3, 4, 5, 6, 7, 8])
    """
    if per_edge < 1:
        raise ValueError(f"per_edge must be >= 1, got {per_edge}")
    faces = np.asarray(faces, dtype=np.int64)
    m = per_edge
    s_grid = np.linspace(-1.0, 1.0, m + 1)
    grid = np.array([(s, t) for s in s_grid for t in s_grid])
    grid_shape, _ = quad9_shape_functions(grid)  # (G, 9)
    xi_g, w_g, hats = _hat_matrix(m)
    _, dN = quad9_shape_functions(xi_g)
    X = points[faces]  # (F, 9, 3)
    t1 = np.einsum("ga,fai->fgi", dN[:, :, 0], X)
    t2 = np.einsum("ga,fai->fgi", dN[:, :, 1], X)
    dA = np.linalg.norm(np.cross(t1, t2), axis=-1) * w_g  # (F, gauss)
    face_weight = dA @ hats  # (F, G)
    # Every face's grid points, then the shared ones merged by position.
    position = np.einsum("ga,fai->fgi", grid_shape, X).reshape(-1, 3)
    scale = max(float(np.ptp(points, axis=0).max()), 1.0)
    key = np.round(position / (1e-9 * scale)).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    weight = np.bincount(inverse, weights=face_weight.ravel(), minlength=len(first)).astype(
        np.float64
    )
    n_grid = len(grid)
    face_of = first // n_grid
    local = first % n_grid
    point_nodes = faces[face_of]
    point_shape = grid_shape[local]
    at_node = np.isclose(point_shape.max(axis=1), 1.0, atol=1e-12)
    node_point = np.full(len(first), -1, dtype=np.int64)
    node_point[at_node] = point_nodes[at_node, np.argmax(point_shape[at_node], axis=1)]
    # Drop exact zeros of the shape functions' round-off (a point's face nodes stay).
    point_shape = np.where(np.abs(point_shape) < 1e-14, 0.0, point_shape)
    return SampledSurface(
        point_nodes=point_nodes,
        point_shape=point_shape,
        weight=weight,
        size=np.sqrt(weight),
        node_point=node_point,
    )
