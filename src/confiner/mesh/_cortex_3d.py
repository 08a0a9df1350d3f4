"""A conformal cortex layer on a 3D cell's free surface (the cortex-shell cell).

The 3D counterpart of :func:`confiner.mesh.with_cortex`. The free surface lies on an
axis-aligned ellipsoid (:class:`~confiner.mesh._ellipsoid.Ellipsoid`: the
hemisphere's and the resting sphere's sphere, the spherical cap's, and the elongated
cell's stretched image of either). Its parallel surface at the normal depth t (the
concentric sphere for a sphere) bounds the interior. Each of the cell's nodes moves
along its ray from an origin O on the axis, at distance s in the direction e, to
s S'(e) / S(e), S and S' the distances from O to the surface and to the parallel
surface along e:

- O is the base's centre for an attached cell, so the rays along the glass and the
  symmetry planes stay on them (the base on the glass, the planes on themselves); the
  resting sphere's O is its centre.
- For the hemisphere and the sphere the map is the scaling by (R - t) / R about O.
  Otherwise it is homogeneous of degree one with a scale constant along a ray, so its
  Jacobian determinant is the scale cubed, > 0 (not smooth at O, which the quadratic
  elements only see through their nodes).

Each of the interior's surface faces (quad9) is then extruded along the same rays
into ``layers`` hexahedra27 through the thickness, up to the original surface. The
layer's inner nodes are the interior's surface nodes (bonded, conformal), its outer
nodes the original free surface, its nodes through the thickness equally spaced on
each ray: the layer has the normal thickness t at every node. Where the cell meets
the glass, the layer's foot lies on the glass (its rays there are horizontal).

Every hexahedron27's Gauss volume (3 x 3 x 3) is exact (its Jacobian determinant is of
degree 5 in each coordinate), and interior and layer share the cell's free surface
and its planes, so together they fill the cell's own mesh volume to round-off.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._hex27 import FACE_NODES, NODE_XI
from confiner.mesh._ellipsoid import Ellipsoid, axis_point_depth
from confiner.mesh._hex_block import boundary_faces

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: The fewest quadratic elements through the cortex's thickness (as in 2D).
MIN_CORTEX_LAYERS_3D = 2


class CortexThicknessError(ValueError):
    """A cortex thicker than the cell has room for (the message gives the range)."""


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
    surface: Ellipsoid,
    thickness: float,
    origin: Array | None = None,
    layers: int = MIN_CORTEX_LAYERS_3D,
    tol: float = 1e-9,
) -> tuple[Array, IntArray, IntArray]:
    """The cell with a cortex layer of normal ``thickness`` (D0) on its free surface.

    Parameters
    ----------
    points : ndarray, shape (n, 3)
        The cell's nodes; those of its free surface on ``surface``.
    cells : ndarray of int, shape (E, 27)
        Its hexahedra27, positively oriented.
    surface : Ellipsoid
        The ellipsoid the free surface lies on.
    thickness : float
        The cortex's normal thickness t (D0): > 0, below the surface's smallest
        radius of curvature and below the origin's depth.
    origin : ndarray, shape (3,), optional
        The rays' origin O on the z axis: the base's centre for an attached cell
        (default: the ellipsoid's centre).
    layers : int
        Quadratic elements through the thickness (>= 2).
    tol : float
        How close to ``surface`` (in its level, |(x - c) / a| - 1) a node must be to
        count as a surface node.

    Returns
    -------
    points : ndarray, shape (n + 2 layers s, 3)
        The interior's nodes (the input's, moved inwards along their rays), then the
        layer's s surface nodes at each of its 2 ``layers`` levels outwards; the last
        level is the input's surface, node for node.
    interior : ndarray of int, shape (E, 27)
        The interior's cells (the input's connectivity).
    cortex : ndarray of int, shape (layers F, 27)
        The layer's cells, F per layer (F the number of surface faces).

    Raises
    ------
    CortexThicknessError
        For a thickness that does not fit the cell (the message gives the range).
    ValueError
        For fewer than two layers, or a cell with no faces on ``surface``.

    Examples
    --------
    >>> from confiner.mesh._hemisphere import hemisphere_octant_grids
    >>> from confiner.mesh._hex_block import merge_hex_blocks
    >>> pts, cells = merge_hex_blocks(hemisphere_octant_grids(0.5, 1, 1, 0.45))
    >>> new, interior, cortex = with_cortex_3d(pts, cells, Ellipsoid.sphere(0.5), 0.02)
    >>> len(interior), len(cortex)  # 3 surface faces, 2 layers
    (4, 6)
    """
    if layers < MIN_CORTEX_LAYERS_3D:
        raise ValueError(f"layers must be >= {MIN_CORTEX_LAYERS_3D}, got {layers!r}")
    o = np.array(surface.centre) if origin is None else np.asarray(origin, dtype=float)
    room = min(axis_point_depth(surface, float(o[2])), surface.min_curvature_radius)
    if not 0.0 < thickness < room:
        raise CortexThicknessError(
            f"cortex thickness {thickness!r} D0 does not fit this cell: it must be in "
            f"(0, {room:.3g}) D0"
        )
    on_surface = np.abs(surface.level(points) - 1.0) < tol
    faces = boundary_faces(cells, on_surface)
    if len(faces) == 0:
        raise ValueError(f"no cell faces on the surface {surface}")
    rel = points - o
    distance = np.linalg.norm(rel, axis=1)
    moved = distance > 1e-14
    direction = rel[moved] / distance[moved, None]
    if surface.is_sphere and np.allclose(o, surface.centre, rtol=0.0, atol=1e-15):
        ratio = np.full(len(direction), 1.0 - thickness / surface.semi_axes[0])
    else:
        ratio = surface.parallel_ray_lengths(o, direction, thickness) / surface.ray_lengths(
            o, direction
        )
    scale = np.ones(len(points))
    scale[moved] = ratio
    inner_points = o + rel * scale[:, None]
    for axis in range(3):  # exact zeros where the rays keep a point on a plane
        inner_points[np.abs(points[:, axis] - o[axis]) < 1e-14, axis] = o[axis]
    surface_nodes = np.unique(faces)
    inner, outer = inner_points[surface_nodes], points[surface_nodes]
    levels = 2 * layers
    frac = np.arange(1, levels + 1) / levels
    shell = inner[None] + frac[:, None, None] * (outer - inner)[None]  # (levels, s, 3)
    shell[-1] = outer  # the outer level is the original surface, exactly
    new_points = np.concatenate([inner_points, shell.reshape(-1, 3)])
    n, s = len(points), len(surface_nodes)
    local = np.searchsorted(surface_nodes, faces)  # (F, 9): each face node's index on the surface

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
