"""Twenty-seven-node Lagrange hexahedron (hexahedron27) shape functions and Gauss rules.

Node order follows VTK_TRIQUADRATIC_HEXAHEDRON (cell type 29, meshio
``hexahedron27``): the corners of the face zeta = -1 counter-clockwise, then those
of zeta = +1; the mid-edge nodes of the bottom face, of the top face, then of the
four vertical edges; the face centres of x = -1, x = +1, y = -1, y = +1, z = -1,
z = +1; the centre node.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._quad9 import _lagrange_1d, gauss_legendre_1d

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

_CORNERS = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
_MID_EDGES = [(0, -1), (1, 0), (0, 1), (-1, 0)]

NODE_XI: Array = np.array(
    [(x, y, -1) for x, y in _CORNERS]
    + [(x, y, 1) for x, y in _CORNERS]
    + [(x, y, -1) for x, y in _MID_EDGES]
    + [(x, y, 1) for x, y in _MID_EDGES]
    + [(x, y, 0) for x, y in _CORNERS]
    + [(-1, 0, 0), (1, 0, 0), (0, -1, 0), (0, 1, 0), (0, 0, -1), (0, 0, 1), (0, 0, 0)],
    dtype=float,
)

# The six faces as quad9 node lists (corners counter-clockwise seen from outside,
# mid-edge nodes in the same turn, the face centre last): x-, x+, y-, y+, z-, z+.
FACE_NODES: IntArray = np.array(
    [
        [0, 4, 7, 3, 16, 15, 19, 11, 20],
        [1, 2, 6, 5, 9, 18, 13, 17, 21],
        [0, 1, 5, 4, 8, 17, 12, 16, 22],
        [2, 3, 7, 6, 10, 19, 14, 18, 23],
        [0, 3, 2, 1, 11, 10, 9, 8, 24],
        [4, 5, 6, 7, 12, 13, 14, 15, 25],
    ]
)

_IX, _IY, _IZ = (np.rint(NODE_XI[:, k]).astype(np.int64) + 1 for k in range(3))


def shape_functions(xi: Array) -> tuple[Array, Array]:
    """Evaluate the hexahedron27 shape functions at reference points.

    Parameters
    ----------
    xi : ndarray, shape (n, 3)
        Reference coordinates in [-1, 1]^3.

    Returns
    -------
    N : ndarray, shape (n, 27)
        Shape function values (tensor products of the quadratic 1D basis).
    dN : ndarray, shape (n, 27, 3)
        Derivatives with respect to (xi, eta, zeta).
    """
    xi = np.atleast_2d(np.asarray(xi, dtype=float))
    lx, dlx = _lagrange_1d(xi[:, 0])
    ly, dly = _lagrange_1d(xi[:, 1])
    lz, dlz = _lagrange_1d(xi[:, 2])
    ax, ay, az = lx[:, _IX], ly[:, _IY], lz[:, _IZ]
    dax, day, daz = dlx[:, _IX], dly[:, _IY], dlz[:, _IZ]
    values = ax * ay * az
    dN = np.stack([dax * ay * az, ax * day * az, ax * ay * daz], axis=-1)
    return values, dN


def gauss_legendre_3d(order: int = 3) -> tuple[Array, Array]:
    """Tensor-product Gauss rule on [-1, 1]^3 (``order`` points per direction)."""
    p, w = gauss_legendre_1d(order)
    px, py, pz = np.meshgrid(p, p, p, indexing="ij")
    wx, wy, wz = np.meshgrid(w, w, w, indexing="ij")
    return np.column_stack([px.ravel(), py.ravel(), pz.ravel()]), (wx * wy * wz).ravel()


def sample_grid(points_per_direction: int = 5) -> Array:
    """Regular grid of reference points including the element nodes (validity checks)."""
    s = np.linspace(-1.0, 1.0, points_per_direction)
    px, py, pz = np.meshgrid(s, s, s, indexing="ij")
    return np.column_stack([px.ravel(), py.ravel(), pz.ravel()])


def mirror_permutation(axis: int) -> IntArray:
    """Local node permutation of the reflection xi_axis -> -xi_axis.

    ``cells[:, perm]`` of a mirrored mesh is positively oriented again.
    """
    flipped = NODE_XI.copy()
    flipped[:, axis] *= -1.0
    match = np.all(np.abs(NODE_XI[None, :, :] - flipped[:, None, :]) < 1e-12, axis=-1)
    return np.argmax(match, axis=1).astype(np.int64)
