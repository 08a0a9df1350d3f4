"""A C1 master surface on a structured grid of quad9 faces (the 3D gel bottom).

The 3D counterpart of :mod:`confiner.contact._curve`. The gel's bottom is a tensor
grid of quad9 faces (x along the columns, y along the rows). Each face becomes the
tensor product of the 2D construction in both directions: along a grid line, each
quadratic edge (A, M, B) is corrected to interpolate A, M, B and, at A and B,
the average of the two adjacent edges' tangents, linear in the 7 nodes (A', M', A,
M, B, M'', B''): the quartic (the default), or (``contact.master_curve =
"consistent"``) with corrections of least curvature that integrate to zero, so
that each factor integrates like the quadratic's 1 : 4 : 1 and a uniform load
reaches a face's nine nodes as it does a quad9 face's (there is no axis in 3D: the
symmetry planes are mirrors, so no edge needs the 2D axis edge's first moment). The
face is then

    S(u, v) = sum_ab W_a(u) W_b(v) X_(row a, column b),     u, v in [0, 1],

linear in 7 x 7 nodes, C1 across every face edge (each factor is C1 and equals the
quadratic where the mesh is smooth). On a symmetry plane (x = 0 or y = 0) the lines
beyond it are the mirror images of the lines before it, so the surface meets the
plane at a right angle, as the 2D curve meets the axis; at an outer edge of the grid
the face keeps its quadratic tangent. Parameter u runs along y and v along x, so
that S_u x S_v points down: the gel's outward normal, gap positive below.

Why: on the cell's C0 quad9 faces the gel's points caught on the faces' edges (the
normal jumps there) and Newton's line search crawled at steps of 1e-4 (docs/3d.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from confiner.contact._curve import (
    CORRECTION_A,
    CORRECTION_B,
    N_CONTROL,
    QUARTIC_A,
    QUARTIC_B,
    _cubic_terms,
    _edge_weights,
)

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Faces tried for each point (the nearest by their centre node): on a grid the face
#: under a point is among the four nearest centres.
CANDIDATE_FACES = 4


Shapes = tuple[tuple[float, ...], tuple[float, ...]]


def _third_derivative(xi: Array, has_prev: Array, has_next: Array, shapes: Shapes) -> Array:
    """d3/dxi3 of the 7 weights of :func:`confiner.contact._curve._edge_weights`."""
    w = xi**3 - 1.5 * xi**2 + 0.5 * xi
    dw = 3 * xi**2 - 3 * xi + 0.5
    d2w = 6 * xi - 3
    d3w = 6.0  # the quadratic part's third derivative is zero

    def third(c: tuple[float, ...]) -> Array:  # (w g)''' for the cubic g of c
        g, dg, d2g, d3g = _cubic_terms(c, xi)
        return d3w * g + 3 * d2w * dg + 3 * dw * d2g + w * d3g

    a = third(shapes[0]) * has_prev
    b = third(shapes[1]) * has_next
    return np.stack([0.5 * a, -2.0 * a, 3.0 * a - 0.5 * b, -2.0 * a + 2.0 * b,
                     0.5 * a - 3.0 * b, 2.0 * b, -0.5 * b], axis=-1)  # fmt: skip


def _line_weights(
    xi: Array, has_prev: Array, has_next: Array, order: int, shapes: Shapes
) -> tuple[Array, ...]:
    w, dw, d2w = _edge_weights(xi, has_prev, has_next, *shapes)
    if order < 3:
        return w, dw, d2w
    return w, dw, d2w, _third_derivative(xi, has_prev, has_next, shapes)


@dataclass(frozen=True)
class GridSurface:
    """The C1 surface on a structured grid of quad9 faces.

    Attributes
    ----------
    ids : ndarray of int, shape (F, 49)
        Control nodes of each face, row offset major (7 rows along y, 7 columns
        along x).
    signs : ndarray, shape (F, 49, 3)
        +1 or -1 per component: -1 where a control is the mirror image of a node
        in a symmetry plane.
    has_prev, has_next : ndarray, shape (F, 2)
        1 where the face has a neighbour (real or mirrored) before / after it, per
        parameter (u along y, v along x); 0 keeps the quadratic's own tangent.
    centres : ndarray of int, shape (F,)
        The centre node of each face (the candidate search).
    shapes : tuple of two tuples
        The cubics of the tangent corrections at a line's start and end (the
        consistent ones, or the quartic's: :func:`grid_surface`).
    """

    ids: IntArray
    signs: Array
    has_prev: Array
    has_next: Array
    centres: IntArray
    shapes: Shapes = (QUARTIC_A, QUARTIC_B)

    #: The parameter range of every face.
    box = (0.0, 1.0)

    def __len__(self) -> int:
        return len(self.ids)

    def controls(self, x: Array, faces: IntArray) -> Array:
        """Control positions of ``faces`` at nodal positions ``x``, shape (k, 49, 3)."""
        return self.signs[faces] * x[self.ids[faces]]

    def jets(self, faces: IntArray, uv: Array, order: int = 3) -> tuple[Array, Array, Array, Array]:
        """The basis (k, 49) and its derivatives up to ``order`` (<= 3; higher ones are
        returned as empty arrays) at ``uv`` (k, 2)."""
        wu = _line_weights(
            uv[:, 0], self.has_prev[faces, 0], self.has_next[faces, 0], order, self.shapes
        )
        wv = _line_weights(
            uv[:, 1], self.has_prev[faces, 1], self.has_next[faces, 1], order, self.shapes
        )
        k = len(faces)
        empty = np.empty((0,))

        def outer(i: int, j: int) -> Array:  # d^i/du^i d^j/dv^j of the basis
            return (wu[i][:, :, None] * wv[j][:, None, :]).reshape(k, N_CONTROL**2)

        N = outer(0, 0)
        dN = np.stack([outer(1, 0), outer(0, 1)], axis=-1)
        if order < 2:
            return N, dN, empty, empty
        d2N = np.stack(
            [np.stack([outer(2, 0), outer(1, 1)], -1), np.stack([outer(1, 1), outer(0, 2)], -1)],
            axis=-2,
        )
        if order < 3:
            return N, dN, d2N, empty
        d3 = {(3, 0): outer(3, 0), (2, 1): outer(2, 1), (1, 2): outer(1, 2), (0, 3): outer(0, 3)}
        d3N = np.empty((k, N_CONTROL**2, 2, 2, 2))
        for a in range(2):
            for b in range(2):
                for c in range(2):
                    n_v = a + b + c
                    d3N[:, :, a, b, c] = d3[(3 - n_v, n_v)]
        return N, dN, d2N, d3N

    def candidates(self, p: Array, x: Array) -> IntArray:
        """The :data:`CANDIDATE_FACES` faces nearest each point by their centre, (k, c)."""
        k = min(CANDIDATE_FACES, len(self))
        _, cand = cKDTree(x[self.centres]).query(p, k=k)
        return np.asarray(cand, dtype=np.int64).reshape(len(p), k)


def grid_surface(
    points: Array, faces: IntArray, tol: float = 1e-9, consistent: bool = False
) -> GridSurface:
    """Build the C1 surface on the structured grid of quad9 ``faces`` (a plane z = const
    in the reference state; x and y grid lines; a grid edge at x = 0 or y = 0 is a
    symmetry plane).

    ``consistent`` (``contact.master_curve = "consistent"``) takes the tangent
    corrections that integrate to zero along each line; otherwise the quartic's.

    Raises
    ------
    ValueError
        If the faces are not a full tensor grid.
    """
    nodes = np.unique(faces)
    xy = points[nodes, :2]
    cols = np.unique(np.round(xy[:, 0] / tol).astype(np.int64))
    rows = np.unique(np.round(xy[:, 1] / tol).astype(np.int64))
    ci = np.searchsorted(cols, np.round(xy[:, 0] / tol).astype(np.int64))
    ri = np.searchsorted(rows, np.round(xy[:, 1] / tol).astype(np.int64))
    n_c, n_r = len(cols), len(rows)
    if len(nodes) != n_c * n_r or n_c % 2 == 0 or n_r % 2 == 0:
        raise ValueError("the faces are not a full tensor grid of quad9 faces")
    grid = np.full((n_r, n_c), -1, dtype=np.int64)
    grid[ri, ci] = nodes
    mirror = (abs(cols[0] * tol) < tol, abs(rows[0] * tol) < tol)  # planes x = 0, y = 0
    # Each face by its lowest row and column (even grid indices).
    row_of = np.zeros(nodes.max() + 1, dtype=np.int64)
    col_of = np.zeros(nodes.max() + 1, dtype=np.int64)
    row_of[nodes], col_of[nodes] = ri, ci
    lo = np.column_stack([row_of[faces].min(axis=1), col_of[faces].min(axis=1)])
    offs = np.arange(-2, 5)
    n_f = len(faces)
    ids = np.empty((n_f, N_CONTROL, N_CONTROL), dtype=np.int64)
    signs = np.ones((n_f, N_CONTROL, N_CONTROL, 3))
    has_prev = np.ones((n_f, 2))
    has_next = np.ones((n_f, 2))
    for f in range(n_f):
        line = []
        for d, (start, size) in enumerate(((lo[f, 0], n_r), (lo[f, 1], n_c))):
            idx = start + offs
            flip = np.zeros(N_CONTROL, dtype=bool)
            if idx[0] < 0:
                if mirror[1 - d]:  # rows (d = 0) mirror in y = 0; columns in x = 0
                    flip = idx < 0
                    idx = np.abs(idx)
                else:
                    has_prev[f, d] = 0.0
                    idx = np.clip(idx, 0, size - 1)
            if idx[-1] > size - 1:
                has_next[f, d] = 0.0
                idx = np.clip(idx, 0, size - 1)
            line.append((idx, flip))
        (r_idx, r_flip), (c_idx, c_flip) = line
        ids[f] = grid[np.ix_(r_idx, c_idx)]
        signs[f, r_flip, :, 1] = -1.0
        signs[f, :, c_flip, 0] *= -1.0
    centres = grid[lo[:, 0] + 1, lo[:, 1] + 1]
    return GridSurface(
        ids=ids.reshape(n_f, -1),
        signs=signs.reshape(n_f, -1, 3),
        has_prev=has_prev,
        has_next=has_next,
        centres=centres,
        shapes=(CORRECTION_A, CORRECTION_B) if consistent else (QUARTIC_A, QUARTIC_B),
    )
