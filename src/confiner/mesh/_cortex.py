"""A conformal cortex layer on a cell's free surface (the cortex-shell cell).

The cell's free surface is an arc of a circle centred on the axis (the hemisphere,
the suspended sphere and the spherical cap all are). The cell's own mesh is
mapped into the circle of radius R - t (same centre) along rays from an origin O
on the axis, and a ring of ``layers`` quad9 elements through the thickness fills
the band between the two circles:

- O is the base centre (0, 0) for an attached cell: the rays along the glass and
  the axis stay on them, so the base remains on z = 0 and the axis on r = 0; the
  sphere's O is its centre.
- A point at distance s from O in the direction e moves to s S'(e) / S(e), S and
  S' the distances from O to the outer and inner circle along e: a smooth map of
  the cell onto the interior, a scaling for the hemisphere and the sphere.
- The ring's nodes lie on the rays from each interior surface node to the
  original surface node, equally spaced: the interior's surface nodes are the
  ring's inner nodes (bonded, conformal), its outer nodes are the original free
  surface. The band has the normal thickness t everywhere (concentric circles);
  where an attached cell meets the glass, the ring's end lies on the glass (the
  base stays interior except for the cortex's own foot).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.mesh._block import block_cells
from confiner.mesh._confiner_mesh import CellMesh, _counter_clockwise

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

#: The fewest quadratic elements through the cortex's thickness.
MIN_CORTEX_LAYERS = 2


def surface_circle(points: Array, surface: IntArray, tol: float = 1e-8) -> tuple[float, float]:
    """Centre height zc and radius of the circle (centred on the axis) through ``surface``.

    Raises
    ------
    ValueError
        If the surface nodes are not on one such circle (to ``tol`` D0).
    """
    r, z = points[surface, 0], points[surface, 1]
    # r^2 + z^2 = 2 zc z + (R^2 - zc^2): linear least squares in (zc, R^2 - zc^2).
    A = np.column_stack([2.0 * z, np.ones_like(z)])
    (zc, c), *_ = np.linalg.lstsq(A, r * r + z * z, rcond=None)
    radius = float(np.sqrt(c + zc * zc))
    misfit = float(np.max(np.abs(np.hypot(r, z - zc) - radius)))
    if misfit > tol:
        raise ValueError(
            f"a cortex layer needs a free surface on a circle centred on the axis; "
            f"this cell's surface is {misfit:.2g} D0 off the best such circle"
        )
    return float(zc), radius


def _distance_to_circle(direction: Array, origin_to_centre: Array, radius: float) -> Array:
    """s > 0 with |s e - d| = radius for unit directions e (rows), d = C - O."""
    ed = direction @ origin_to_centre
    return ed + np.sqrt(ed * ed - origin_to_centre @ origin_to_centre + radius * radius)


def with_cortex(
    cell: CellMesh, thickness: float, layers: int = MIN_CORTEX_LAYERS
) -> tuple[CellMesh, dict[str, BoolArray]]:
    """The cell with a conformal cortex layer of ``thickness`` (D0) on its free surface.

    Parameters
    ----------
    cell : CellMesh
        A cell whose free surface is an arc of a circle centred on the axis.
    thickness : float
        The cortex's (normal) thickness in D0, > 0 and smaller than the interior's
        room (the circle's radius less the centre's distance from the ray origin).
    layers : int
        Quadratic elements through the thickness (>= 2).

    Returns
    -------
    CellMesh
        The same outline (free surface, base, axis) with the interior mapped inwards
        and the ring added.
    dict of str to ndarray of bool
        ``{"cortex": mask, "interior": ~mask}`` over the new cell's elements (for
        :meth:`~confiner.mesh.ConfinerMesh.split_region`).

    Examples
    --------
    >>> from confiner.mesh import MESH_PRESETS, CELL_SHAPES
    >>> cell, parts = with_cortex(CELL_SHAPES["attached_hemisphere"](MESH_PRESETS["coarse"]), 0.02)
    >>> int(parts["cortex"].sum()), len(cell.surface)  # 2 layers x 8 surface edges
    (16, 17)
    """
    if layers < MIN_CORTEX_LAYERS:
        raise ValueError(f"a cortex needs >= {MIN_CORTEX_LAYERS} element layers, got {layers}")
    zc, radius = surface_circle(cell.points, cell.surface)
    has_base = len(cell.base) > 0
    origin = np.array([0.0, 0.0 if has_base else zc])
    to_centre = np.array([0.0, zc]) - origin
    room = radius - float(np.hypot(*to_centre))
    if not 0.0 < thickness < room:
        raise ValueError(
            f"cortex thickness {thickness!r} D0 does not fit this cell: it must be in "
            f"(0, {room:.3g}) D0"
        )
    rel = cell.points - origin
    s = np.hypot(rel[:, 0], rel[:, 1])
    moved = s > 1e-14
    e = rel[moved] / s[moved, None]
    ratio = _distance_to_circle(e, to_centre, radius - thickness) / _distance_to_circle(
        e, to_centre, radius
    )
    inner = cell.points.copy()
    inner[moved] = origin + rel[moved] * ratio[:, None]
    # Exact zeros where the map keeps a point on the glass or the axis.
    inner[np.abs(cell.points[:, 0]) < 1e-14, 0] = 0.0
    if has_base:
        inner[np.abs(cell.points[:, 1]) < 1e-14, 1] = 0.0
    outer = cell.points[cell.surface]
    start = inner[cell.surface]
    n_through = 2 * layers + 1
    frac = np.arange(1, n_through) / (n_through - 1)
    new = start[:, None, :] + frac[None, :, None] * (outer - start)[:, None, :]
    n_old = len(inner)
    grid = np.empty((len(cell.surface), n_through), dtype=np.int64)
    grid[:, 0] = cell.surface
    grid[:, 1:] = n_old + np.arange(new.shape[0] * new.shape[1]).reshape(new.shape[:2])
    points = np.concatenate([inner, new.reshape(-1, 2)])
    ring = _counter_clockwise(points, block_cells(grid))
    cells = np.concatenate([cell.cells, ring])
    on_axis = np.flatnonzero(np.abs(points[:, 0]) < 1e-12)
    axis = on_axis[np.argsort(points[on_axis, 1])]
    if has_base:
        on_base = np.flatnonzero(np.abs(points[:, 1]) < 1e-12)
        base = on_base[np.argsort(points[on_base, 0])]
    else:
        base = cell.base
    mask = np.zeros(len(cells), dtype=bool)
    mask[len(cell.cells) :] = True
    out = CellMesh(points, cells, grid[:, -1].copy(), base, axis, cell.top)
    return out, {"cortex": mask, "interior": ~mask}
