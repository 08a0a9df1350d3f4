"""Nine-node Lagrange quadrilateral (quad9) shape functions and Gauss rules.

Node order follows VTK/meshio ``quad9``: corners counter-clockwise, then the
mid-edge nodes (bottom, right, top, left), then the centre node.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

NODE_XI: NDArray[np.float64] = np.array(
    [
        [-1.0, -1.0],
        [1.0, -1.0],
        [1.0, 1.0],
        [-1.0, 1.0],
        [0.0, -1.0],
        [1.0, 0.0],
        [0.0, 1.0],
        [-1.0, 0.0],
        [0.0, 0.0],
    ]
)

# The three nodes of each edge, ordered along the edge (counter-clockwise).
EDGE_NODES: NDArray[np.int64] = np.array([[0, 4, 1], [1, 5, 2], [2, 6, 3], [3, 7, 0]])


def _lagrange_1d(x: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Quadratic Lagrange basis on nodes -1, 0, 1 and its derivative; shape (..., 3)."""
    values = np.stack([0.5 * x * (x - 1.0), 1.0 - x * x, 0.5 * x * (x + 1.0)], axis=-1)
    derivs = np.stack([x - 0.5, -2.0 * x, x + 0.5], axis=-1)
    return values, derivs


def _node_1d_index(coordinate: float) -> int:
    return round(coordinate) + 1


_IX = np.array([_node_1d_index(c) for c in NODE_XI[:, 0]])
_IY = np.array([_node_1d_index(c) for c in NODE_XI[:, 1]])


def shape_functions(xi: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Evaluate quad9 shape functions at reference points.

    Parameters
    ----------
    xi : ndarray, shape (n, 2)
        Reference coordinates in [-1, 1]^2.

    Returns
    -------
    N : ndarray, shape (n, 9)
        Shape function values.
    dN : ndarray, shape (n, 9, 2)
        Derivatives with respect to (xi, eta).
    """
    xi = np.atleast_2d(np.asarray(xi, dtype=float))
    lx, dlx = _lagrange_1d(xi[:, 0])
    ly, dly = _lagrange_1d(xi[:, 1])
    values = lx[:, _IX] * ly[:, _IY]
    dN = np.stack([dlx[:, _IX] * ly[:, _IY], lx[:, _IX] * dly[:, _IY]], axis=-1)
    return values, dN


def gauss_legendre_1d(order: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss-Legendre points and weights on [-1, 1] with ``order`` points."""
    points, weights = np.polynomial.legendre.leggauss(order)
    return points, weights


def gauss_legendre_2d(order: int = 3) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Tensor-product Gauss rule on [-1, 1]^2 (``order`` points per direction)."""
    p, w = gauss_legendre_1d(order)
    px, py = np.meshgrid(p, p, indexing="ij")
    wx, wy = np.meshgrid(w, w, indexing="ij")
    return np.column_stack([px.ravel(), py.ravel()]), (wx * wy).ravel()


def sample_grid(points_per_direction: int = 5) -> NDArray[np.float64]:
    """Regular grid of reference points including the element nodes (for validity checks)."""
    s = np.linspace(-1.0, 1.0, points_per_direction)
    px, py = np.meshgrid(s, s, indexing="ij")
    return np.column_stack([px.ravel(), py.ravel()])


def edge_shape_functions(s: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Quadratic 3-node edge basis (nodes at s = -1, 0, 1) and its derivative."""
    return _lagrange_1d(np.asarray(s, dtype=float))
