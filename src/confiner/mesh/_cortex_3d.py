"""A conformal cortex layer on a 3D spherical free surface (the cortex-shell cell).

The 3D counterpart of :func:`confiner.mesh.with_cortex` for the hemisphere (centre
at the base's centre, radius R) and the sphere (before it is lifted onto the glass):
the cell's mesh is scaled by (R - t) / R about the centre, so the interior fills the
sphere of radius R - t with the same O-grid, the hemisphere's base stays on the glass
and the symmetry planes on themselves; each of the
interior's surface faces (quad9) is then extruded along the rays from the centre
into ``layers`` hexahedra27 through the thickness, up to the original surface. The
layer's inner nodes are the interior's surface nodes (bonded, conformal), its outer
nodes the original free surface, its nodes through the thickness equally spaced on
each ray: the layer has the normal thickness t everywhere. Where the cell meets the
glass, the layer's foot lies on the glass (its rays there are horizontal).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._hex27 import FACE_NODES, NODE_XI
from confiner.mesh._hex_block import boundary_faces

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: The fewest quadratic elements through the cortex's thickness (as in 2D).
MIN_CORTEX_LAYERS_3D = 2


def _face_to_hex() -> IntArray:
    """Local hex27 node of (face node a, level b): the face's quad9 node a (corners
    counter-clockwise seen from outside, as :data:`FACE_NODES`) at the element's
    level b = 0, 1, 2 from its inner face (zeta = -1) to its outer one (zeta = +1)."""
    top = FACE_NODES[5]  # the z+ face: its own node order seen from outside (+z)
    table = np.empty((9, 3), dtype=np.int64)
    for a, node in enumerate(top):
        xi, eta = NODE_XI[node, :2]
        for b, zeta in enumerate((-1.0, 0.0, 1.0)):
            match = np.flatnonzero(np.all((xi, eta, zeta) == NODE_XI, axis=1))
            table[a, b] = match[0]
    return table


_FACE_TO_HEX = _face_to_hex()


def with_cortex_3d(
    points: Array,
    cells: IntArray,
    radius: float,
    thickness: float,
    layers: int = MIN_CORTEX_LAYERS_3D,
    tol: float = 1e-9,
) -> tuple[Array, IntArray, IntArray]:
    """The hemispherical cell with a cortex layer of ``thickness`` (D0) on its surface.

    Parameters
    ----------
    points : ndarray, shape (n, 3)
        The cell's nodes: a sphere or a hemisphere on the plane z = 0 (or a part of
        one bounded by symmetry planes through the axis) of ``radius`` centred at the
        origin.
    cells : ndarray of int, shape (E, 27)
        Its hexahedra27, positively oriented.
    radius : float
        The hemisphere's radius R.
    thickness : float
        The cortex's thickness t, 0 < t < R.
    layers : int
        Quadratic elements through the thickness (>= 2).
    tol : float
        How close to the sphere a node must be to count as a surface node.

    Returns
    -------
    points : ndarray, shape (n + 2 layers s, 3)
        The interior's nodes (the input's, scaled by (R - t) / R), then the layer's
        s surface nodes at each of its 2 ``layers`` levels outwards; the last level
        is the input's surface, node for node.
    interior : ndarray of int, shape (E, 27)
        The interior's cells (the input's connectivity).
    cortex : ndarray of int, shape (layers F, 27)
        The layer's cells, F per layer (F the number of surface faces).

    Raises
    ------
    ValueError
        For a thickness outside (0, R), fewer than two layers, or a cell with no
        nodes on the sphere.

    Examples
    --------
    >>> from confiner.mesh._hemisphere import hemisphere_octant_grids
    >>> from confiner.mesh._hex_block import merge_hex_blocks
    >>> pts, cells = merge_hex_blocks(hemisphere_octant_grids(0.5, 1, 1, 0.45))
    >>> new, interior, cortex = with_cortex_3d(pts, cells, 0.5, 0.02)
    >>> len(interior), len(cortex)  # 3 surface faces, 2 layers
    (4, 6)
    """
    if not 0.0 < thickness < radius:
        raise ValueError(f"thickness must be in (0, {radius}), got {thickness!r}")
    if layers < MIN_CORTEX_LAYERS_3D:
        raise ValueError(f"layers must be >= {MIN_CORTEX_LAYERS_3D}, got {layers!r}")
    distance = np.linalg.norm(points, axis=1)
    on_surface = np.abs(distance - radius) < tol
    faces = boundary_faces(cells, on_surface)
    if len(faces) == 0:
        raise ValueError(f"no cell faces on the sphere of radius {radius}")
    surface = np.unique(faces)
    direction = points[surface] / distance[surface, None]
    inner = radius - thickness
    levels = 2 * layers
    radii = inner + thickness * np.arange(1, levels + 1) / levels
    shell = radii[:, None, None] * direction[None]  # (levels, s, 3)
    shell[-1] = points[surface]  # the outer level is the original surface, exactly
    new_points = np.concatenate([points * (inner / radius), shell.reshape(-1, 3)])
    n, s = len(points), len(surface)
    local = np.searchsorted(surface, faces)  # (F, 9): each face node's index on the surface

    def level_ids(level: int) -> IntArray:
        """Node ids of every face's nine nodes at ``level`` (0: the interior's surface)."""
        return faces if level == 0 else n + (level - 1) * s + local

    cortex = []
    for layer in range(layers):
        ids = np.stack([level_ids(2 * layer + b) for b in range(3)], axis=2)  # (F, 9, 3)
        hexes = np.empty((len(faces), 27), dtype=np.int64)
        hexes[:, _FACE_TO_HEX] = ids
        cortex.append(hexes)
    return new_points, cells, np.concatenate(cortex)
