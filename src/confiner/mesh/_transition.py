r"""A graded quad mesh of the gel slab that coarsens by 3:1 transition layers.

The tensor-product grid (uniform fine columns and rows, geometric growth beyond)
carries the fine columns next to the axis up through the whole slab and the fine
rows along the bottom out to its rim: most of its elements are slivers (0.04 x 6 D0
on the default mesh) that cost assembly and factorisation time and resolve nothing.
This layout keeps the fine, uniform region next to the cell and coarsens away from
it in L-shaped rings: each ring's first layer is a row (along the top of the finer
region) and a column (along its outer side) of 3:1 templates, each a square of the
coarse size whose fine side meets three fine edges::

    t0 ------------------ t1
    |  \      Q4       /  |
    |   m1 --------- m2   |
    | Q1 |    Q2     | Q3 |
    b0 - b1 ------- b2 - b3

followed by as many uniform layers of the coarse size as the next ring needs to fit.
Past the last ring (element size at most ``max_size``) a tensor grid with geometric
growth fills the rest of the slab. Every element is straight-sided and convex; the
mesh is conforming.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.mesh._block import merge_coincident
from confiner.mesh._grading import uniform_then_geometric

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

# Corners (u along the fine side, v away from it) of the four quads of a unit
# 3:1 template, counter-clockwise when u is x and v is y.
_B0, _B1, _B2, _B3 = (0.0, 0.0), (1 / 3, 0.0), (2 / 3, 0.0), (1.0, 0.0)
_T0, _T1 = (0.0, 1.0), (1.0, 1.0)
_M1, _M2 = (1 / 3, 0.5), (2 / 3, 0.5)
TEMPLATE = np.array(
    [[_B0, _B1, _M1, _T0], [_B1, _B2, _M2, _M1], [_B2, _B3, _T1, _M2], [_M1, _M2, _T1, _T0]]
)


def _squares(x0: Array, y0: Array, size: float) -> Array:
    """Corners (n, 4, 2) of axis-aligned squares with lower-left corners (x0, y0)."""
    unit = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    origin = np.stack([x0, y0], axis=-1)[:, None, :]
    return origin + size * unit[None]


def _grid_cells(x_edges: Array, y_edges: Array, keep: NDArray[np.bool_]) -> Array:
    """Corners of the tensor-grid cells where ``keep`` (shape (nx, ny)) holds."""
    i, j = np.nonzero(keep)
    x_lo, x_hi, y_lo, y_hi = x_edges[i], x_edges[i + 1], y_edges[j], y_edges[j + 1]
    return np.stack(
        [
            np.stack([x_lo, y_lo], -1),
            np.stack([x_hi, y_lo], -1),
            np.stack([x_hi, y_hi], -1),
            np.stack([x_lo, y_hi], -1),
        ],
        axis=1,
    )


def _templates(origins: Array, size: float, fine_side: str) -> Array:
    """The four quads of 3:1 templates of side ``size`` at ``origins`` (n, 2).

    ``fine_side`` is ``"bottom"`` (the fine edges lie on y = y0) or ``"left"``
    (on x = x0).
    """
    uv = TEMPLATE * size
    # "left": swap u and v (a reflection), then restore the counter-clockwise order.
    local = uv if fine_side == "bottom" else uv[:, [0, 3, 2, 1]][..., ::-1]
    quads = origins[:, None, None, :] + local[None]
    return quads.reshape(-1, 4, 2)


def _nearest_multiple_of_3(x: float) -> int:
    return max(3, 3 * round(x / 3))


def transition_gel_corners(
    width: float,
    height: float,
    size: float,
    near_width: float,
    near_depth: float,
    max_size: float,
    growth: float,
) -> Array | None:
    """Corners (n, 4, 2) of the quads of a gel slab [0, width] x [0, height].

    Parameters
    ----------
    width, height : float
        Slab extent; the bottom (y = 0) faces the cell, x = 0 is the axis.
    size : float
        Element size of the uniform fine region [0, near_width] x [0, near_depth]
        (its element counts are rounded to the nearest multiples of 3).
    near_width, near_depth : float
        Extent of the fine region.
    max_size : float
        Largest element size of a ring; rings coarsen by 3 up to it.
    growth : float
        Growth factor of the tensor grid past the last ring.

    Returns
    -------
    ndarray or None
        ``None`` where the fine region does not fit in the slab (use a tensor grid).
    """
    nx0 = _nearest_multiple_of_3(near_width / size)
    ny0 = _nearest_multiple_of_3(near_depth / size)
    x, y, s = nx0 * size, ny0 * size, size
    if x >= width or y >= height:
        return None
    x_edges = np.linspace(0.0, x, nx0 + 1)
    y_edges = np.linspace(0.0, y, ny0 + 1)
    parts = [_grid_cells(x_edges, y_edges, np.ones((nx0, ny0), dtype=bool))]
    while 3 * s <= max_size * (1 + 1e-12):
        coarse = 3 * s
        a, b = round(x / coarse), round(y / coarse)
        last = 3 * coarse > max_size * (1 + 1e-12)
        extra_x = 0 if last else (-(a + 1)) % 3
        extra_y = 0 if last else (-(b + 1)) % 3
        x_new, y_new = x + (1 + extra_x) * coarse, y + (1 + extra_y) * coarse
        if x_new > width - coarse or y_new > height - coarse:
            break
        along_top = np.column_stack([coarse * np.arange(a), np.full(a, y)])
        along_side = np.column_stack([np.full(b, x), coarse * np.arange(b)])
        parts.append(_templates(along_top, coarse, "bottom"))
        parts.append(_templates(along_side, coarse, "left"))
        parts.append(_squares(np.array([x]), np.array([y]), coarse))
        nx, ny = a + 1 + extra_x, b + 1 + extra_y
        keep = np.ones((nx, ny), dtype=bool)
        keep[: a + 1, : b + 1] = False
        parts.append(
            _grid_cells(np.linspace(0.0, x_new, nx + 1), np.linspace(0.0, y_new, ny + 1), keep)
        )
        x, y, s = x_new, y_new, coarse
    x_edges = uniform_then_geometric(width, x, s, growth, max_size)
    y_edges = uniform_then_geometric(height, y, s, growth, max_size)
    inside = (x_edges[1:, None] <= x * (1 + 1e-12)) & (y_edges[None, 1:] <= y * (1 + 1e-12))
    parts.append(_grid_cells(x_edges, y_edges, ~inside))
    return np.concatenate(parts)


def quads_to_quad9(corners: Array, tol: float = 1e-9) -> tuple[Array, IntArray]:
    """Straight-sided quad9 elements from quad corners, coincident nodes merged.

    Parameters
    ----------
    corners : ndarray, shape (n, 4, 2)
        Counter-clockwise corners of each quad.
    tol : float
        Nodes closer than this (per coordinate) are one node.

    Returns
    -------
    points : ndarray, shape (m, 2)
    cells : ndarray, shape (n, 9)
        Corners, mid-edge nodes (edges 0-1, 1-2, 2-3, 3-0) and the centre.
    """
    c = corners
    mids = 0.5 * (c + np.roll(c, -1, axis=1))
    centre = c.mean(axis=1, keepdims=True)
    nodes = np.concatenate([c, mids, centre], axis=1).reshape(-1, 2)
    points, node_id = merge_coincident(nodes, tol)
    return points, node_id.reshape(-1, 9)
