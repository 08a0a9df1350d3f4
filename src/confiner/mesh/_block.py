"""Transfinite (Coons-patch) quad9 blocks and their merging into one mesh."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confiner.mesh._grading import with_midpoints

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
Curve = Callable[[Array], Array]


@dataclass
class Block:
    """A structured grid of quad9 nodes, shape (2 n_s + 1, 2 n_t + 1, 2)."""

    grid: Array

    @property
    def shape(self) -> tuple[int, int]:
        """Number of elements along s and t."""
        return (self.grid.shape[0] - 1) // 2, (self.grid.shape[1] - 1) // 2


def transfinite_block(
    bottom: Curve, right: Curve, top: Curve, left: Curve, s_edges: Array, t_edges: Array
) -> Block:
    """Coons-patch block from four boundary curves.

    ``bottom(s)`` and ``top(s)`` run in s from left to right, ``left(t)`` and
    ``right(t)`` in t from bottom to top; each maps parameters in [0, 1] to points
    of shape (k, 2). ``s_edges``/``t_edges`` are the element boundaries in [0, 1];
    mid-nodes sit at the parameter midpoints.
    """
    s = with_midpoints(np.asarray(s_edges, dtype=float))
    t = with_midpoints(np.asarray(t_edges, dtype=float))
    b, tp = bottom(s), top(s)
    lf, rt = left(t), right(t)
    S = s[:, None, None]
    T = t[None, :, None]
    c00, c10, c01, c11 = b[0], b[-1], tp[0], tp[-1]
    grid = (
        (1 - T) * b[:, None, :]
        + T * tp[:, None, :]
        + (1 - S) * lf[None, :, :]
        + S * rt[None, :, :]
        - ((1 - S) * (1 - T) * c00 + S * (1 - T) * c10 + (1 - S) * T * c01 + S * T * c11)
    )
    return Block(grid=grid)


def line(p0: Sequence[float], p1: Sequence[float]) -> Curve:
    """Straight segment from p0 to p1."""
    a = np.asarray(p0, dtype=float)
    b = np.asarray(p1, dtype=float)
    return lambda u: a + np.asarray(u)[:, None] * (b - a)


def arc(center: Sequence[float], radius: float, angle0: float, angle1: float) -> Curve:
    """Circular arc from angle0 to angle1 (radians)."""
    c = np.asarray(center, dtype=float)

    def curve(u: Array) -> Array:
        ang = angle0 + np.asarray(u) * (angle1 - angle0)
        return c + radius * np.column_stack([np.cos(ang), np.sin(ang)])

    return curve


def block_cells(block_ids: IntArray) -> IntArray:
    """Quad9 connectivity (VTK order) of a grid of global node ids."""
    n_s, n_t = (block_ids.shape[0] - 1) // 2, (block_ids.shape[1] - 1) // 2
    grid_i, grid_j = np.meshgrid(np.arange(n_s), np.arange(n_t), indexing="ij")
    i, j = 2 * grid_i.ravel(), 2 * grid_j.ravel()
    g = block_ids
    return np.column_stack(
        [
            g[i, j],
            g[i + 2, j],
            g[i + 2, j + 2],
            g[i, j + 2],
            g[i + 1, j],
            g[i + 2, j + 1],
            g[i + 1, j + 2],
            g[i, j + 1],
            g[i + 1, j + 1],
        ]
    )


def merge_blocks(blocks: Sequence[Block], tol: float = 1e-9) -> tuple[Array, list[IntArray]]:
    """Merge coincident nodes of several blocks.

    Returns
    -------
    points : ndarray, shape (n, 2)
    ids : list of ndarray
        For each block, the global node id of every grid node.
    """
    coords = np.concatenate([b.grid.reshape(-1, 2) for b in blocks])
    points, node_id = merge_coincident(coords, tol)
    ids = []
    offset = 0
    for b in blocks:
        n = b.grid.shape[0] * b.grid.shape[1]
        ids.append(node_id[offset : offset + n].reshape(b.grid.shape[:2]))
        offset += n
    return points, ids


def merge_coincident(coords: Array, tol: float = 1e-9) -> tuple[Array, IntArray]:
    """Merge points closer than ``tol`` (per coordinate).

    Returns
    -------
    points : ndarray, shape (m, 2)
        The distinct points, in order of first appearance (a stable, readable numbering).
    node_id : ndarray of int, shape (len(coords),)
        The index in ``points`` of every input point.
    """
    keys = np.round(coords / tol).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    return coords[first[order]], rank[inverse.ravel()]
