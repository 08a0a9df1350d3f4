"""Structured hexahedron27 blocks: connectivity, merging, boundary faces, mirroring."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from confiner.fem._hex27 import FACE_NODES, NODE_XI, mirror_permutation
from confiner.mesh._block import merge_coincident

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

# Grid offsets (0, 1, 2 per direction) of the 27 local nodes.
_OFFSETS = np.rint(NODE_XI + 1.0).astype(np.int64)


def hex_block_cells(ids: IntArray) -> IntArray:
    """Hexahedron27 connectivity (VTK order) of a grid of node ids.

    Parameters
    ----------
    ids : ndarray of int, shape (2 a + 1, 2 b + 1, 2 c + 1)
        Global node id of every grid node (mid-nodes included) of a block of
        a x b x c elements whose grid axes form a right-handed frame.

    Returns
    -------
    ndarray of int, shape (a b c, 27)
    """
    a, b, c = ((n - 1) // 2 for n in ids.shape)
    gi, gj, gk = np.meshgrid(2 * np.arange(a), 2 * np.arange(b), 2 * np.arange(c), indexing="ij")
    i, j, k = (g.ravel()[:, None] for g in (gi, gj, gk))
    return np.asarray(ids[i + _OFFSETS[:, 0], j + _OFFSETS[:, 1], k + _OFFSETS[:, 2]])


def merge_hex_blocks(grids: Sequence[Array], tol: float = 1e-9) -> tuple[Array, IntArray]:
    """Merge the coincident nodes of several node grids (each (.., .., .., 3)).

    Returns the distinct points (n, 3) and the hexahedron27 cells of all blocks.
    """
    coords = np.concatenate([g.reshape(-1, 3) for g in grids])
    points, node_id = merge_coincident(coords, tol)
    cells, offset = [], 0
    for g in grids:
        n = g.shape[0] * g.shape[1] * g.shape[2]
        cells.append(hex_block_cells(node_id[offset : offset + n].reshape(g.shape[:3])))
        offset += n
    return points, np.concatenate(cells)


def mirrored(
    points: Array, cells: IntArray, axis: int, tol: float = 1e-9
) -> tuple[Array, IntArray]:
    """The mesh and its mirror image about the plane x_axis = 0, merged on that plane.

    The mirrored cells are reordered (xi_axis -> -xi_axis) so that they stay
    positively oriented when the mesh's element axis ``axis`` is along x_axis; any
    other element is checked by the region's Jacobian test.
    """
    merged, cells_out, _ = mirrored_with_map(points, cells, axis, tol)
    return merged, cells_out


def mirrored_with_map(
    points: Array, cells: IntArray, axis: int, tol: float = 1e-9
) -> tuple[Array, IntArray, IntArray]:
    """:func:`mirrored`, and the merged id of every node: ``node_id[i]`` of node i,
    ``node_id[n + i]`` of its image (n = ``len(points)``)."""
    image = points.copy()
    image[:, axis] *= -1.0
    # Reflection reverses orientation: reorder each mirrored element along the local
    # axis whose direction is closest to the mirror normal.
    local = _local_axis_along(points, cells, axis)
    flipped = cells.copy()
    for k in range(3):
        sel = local == k
        flipped[sel] = cells[sel][:, mirror_permutation(k)]
    merged, node_id = merge_coincident(np.concatenate([points, image]), tol)
    return merged, node_id[np.concatenate([cells, flipped + len(points)])], node_id


def _local_axis_along(points: Array, cells: IntArray, axis: int) -> IntArray:
    """For each element, the local axis (0, 1, 2) most aligned with global ``axis``."""
    x = points[cells]  # (E, 27, 3)
    centres = {k: (x[:, FACE_NODES[2 * k + 1][-1]] - x[:, FACE_NODES[2 * k][-1]]) for k in range(3)}
    along = np.stack(
        [np.abs(centres[k][:, axis]) / np.linalg.norm(centres[k], axis=1) for k in range(3)]
    )
    return np.argmax(along, axis=0)


def boundary_faces(cells: IntArray, on: NDArray[np.bool_]) -> IntArray:
    """The element faces (quad9 node lists, outward) whose nine nodes all satisfy ``on``.

    Parameters
    ----------
    cells : ndarray of int, shape (E, 27)
    on : ndarray of bool, shape (n_points,)
        Nodes on the boundary surface.
    """
    faces = cells[:, FACE_NODES].reshape(-1, 9)
    return faces[np.all(on[faces], axis=1)]
