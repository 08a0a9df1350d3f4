"""The 3D gel box as nested levels of hexahedra, each twice the size of the one inside.

A tensor grid that is fine over the cell carries its fine columns through the whole
slab and its fine layers across the whole box (6000 of the default tensor model's
6208 elements were gel). Here the gel is refined only where the cell presses it:

- level 0: a uniform grid of ``size`` over the box B_0 = [0, a_0]^2 x [b, b + d_0]
  (the quarter model; b the gel's bottom);
- level k >= 1: a uniform grid of 2^k ``size`` over B_k minus B_(k-1), B_k reaching
  ``layers`` of its elements beyond B_(k-1) to the sides and above;
- the outer level: a tensor grid of the whole gel minus the last box, uniform at the
  next size over the last box and growing by ``growth`` (up to ``max_size``) beyond.

Every box's sides are multiples of the next level's size, so a coarse element's face
on a box's boundary carries 2 x 2 fine faces. The fine nodes that are not coarse nodes
(5 of the 9 of each fine face) *hang*: their displacement is the coarse quad9 face's
interpolation, u_h = sum_j w_j u_j (:class:`HangingNodes`). Because a quadratic on a
half interval is a quadratic, the fine faces' field then equals the coarse face's: the
mesh is conforming, and a field the elements reproduce (a linear one) is reproduced
across the boundaries exactly.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from confiner.mesh._grading import uniform_then_geometric, with_midpoints
from confiner.mesh._hex_block import hex_block_cells

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Coordinates are merged and looked up on this grid (D0).
KEY_TOL = 1e-9


@dataclass(frozen=True)
class HangingNodes:
    """Nodes whose displacement is the interpolation of a coarse face's nodes.

    Attributes
    ----------
    nodes : ndarray of int, shape (k,)
        The hanging nodes (sorted, distinct).
    masters : ndarray of int, shape (k, m)
        The nodes each one follows (never hanging themselves).
    weights : ndarray, shape (k, m)
        u_node = sum_j weights[:, j] u_masters[:, j] (each row sums to 1; unused
        slots have weight 0).
    """

    nodes: IntArray
    masters: IntArray
    weights: Array

    def __len__(self) -> int:
        return len(self.nodes)

    def renumbered(self, new_id: IntArray) -> HangingNodes:
        """The same constraints under the node numbering ``new_id[old]`` (duplicate
        hanging nodes, e.g. on a mirror plane, kept once)."""
        nodes = new_id[self.nodes]
        _, first = np.unique(nodes, return_index=True)
        return HangingNodes(nodes[first], new_id[self.masters][first], self.weights[first])

    @staticmethod
    def join(parts: list[HangingNodes]) -> HangingNodes:
        """The union of several sets (same numbering; a node hanging twice kept once)."""
        width = max((p.masters.shape[1] for p in parts), default=9)

        def padded(a: NDArray[Any], fill: float) -> NDArray[Any]:
            out = np.full((len(a), width), fill, dtype=a.dtype)
            out[:, : a.shape[1]] = a
            return out

        nodes = np.concatenate([p.nodes for p in parts]) if parts else np.zeros(0, np.int64)
        masters = np.concatenate([padded(p.masters, -1) for p in parts]) if parts else None
        weights = np.concatenate([padded(p.weights, 0.0) for p in parts]) if parts else None
        if masters is None or weights is None:
            return HangingNodes(nodes, np.zeros((0, width), np.int64), np.zeros((0, width)))
        masters = np.where(masters < 0, masters[:, :1], masters)
        _, first = np.unique(nodes, return_index=True)
        order = first[np.argsort(nodes[first])]
        return HangingNodes(nodes[order], masters[order], weights[order])


@dataclass(frozen=True)
class NestedGel:
    """The nested gel's nodes, hexahedra, hanging nodes and levels.

    Attributes
    ----------
    points : ndarray, shape (n, 3)
    cells : ndarray of int, shape (E, 27)
        Hexahedron27 connectivity (VTK order).
    hanging : HangingNodes
    sizes : tuple of float
        The element size of each level, the outer level's near size last.
    level : ndarray of int, shape (E,)
        Each element's level (the outer level: ``len(sizes) - 1``).
    """

    points: Array
    cells: IntArray
    hanging: HangingNodes
    sizes: tuple[float, ...]
    level: IntArray


def _round_up(value: float, step: float) -> float:
    return float(np.ceil(value / step - 1e-9) * step)


def nested_boxes(
    half_width: float,
    height: float,
    size: float,
    near_radius: float,
    near_depth: float,
    layers: int,
    max_size: float,
) -> list[tuple[float, float, float]]:
    """The nested levels' (size, a, d): level k's uniform grid covers [0, a]^2 x [b, b + d].

    A level is added while its box leaves room for ``layers`` elements of the next
    size to its sides and above and that size is at most ``max_size``; the outer
    level (not listed) then starts at twice the last size.

    Raises
    ------
    ValueError
        If not even level 0 fits in the gel with that room.
    """
    if layers < 1:
        raise ValueError(f"layers must be >= 1, got {layers}")
    boxes: list[tuple[float, float, float]] = []
    h = size
    a = _round_up(max(near_radius, size), 2 * h)
    d = _round_up(max(near_depth, size), 2 * h)
    while True:
        room = layers * 2 * h
        if a + room > half_width + 1e-9 or d + room > height + 1e-9 or (boxes and h > max_size):
            break
        boxes.append((h, a, d))
        h *= 2.0
        a = _round_up(a + layers * h, 2 * h)
        d = _round_up(d + layers * h, 2 * h)
    if not boxes:
        raise ValueError(
            f"the nested gel's fine box ({a:g} x {d:g} D0 at {size:g}) leaves no room in a gel "
            f"of half-width {half_width:g} and height {height:g} D0"
        )
    return boxes


def _lines(h: float, length: float) -> Array:
    return with_midpoints(np.linspace(0.0, length, round(length / h) + 1))


def _block(xs: Array, ys: Array, zs: Array) -> tuple[Array, IntArray]:
    gx, gy, gz = np.meshgrid(xs, ys, zs, indexing="ij")
    grid = np.stack([gx, gy, gz], axis=-1)
    ids = np.arange(gx.size).reshape(gx.shape)
    return grid.reshape(-1, 3), hex_block_cells(ids)


def _outside(points: Array, cells: IntArray, a: float, bottom: float, d: float) -> IntArray:
    """The cells whose centre lies outside the box [0, a]^2 x [bottom, bottom + d]."""
    c = points[cells[:, 26]]  # VTK hexahedron27: node 26 is the centre
    inside = (c[:, 0] < a) & (c[:, 1] < a) & (c[:, 2] < bottom + d)
    return cells[~inside]


def _quadratic(t: Array) -> Array:
    """The three 1D quadratic Lagrange functions on nodes 0, 1/2, 1 at ``t``, (k, 3)."""
    return np.stack([2 * (t - 0.5) * (t - 1), 4 * t * (1 - t), 2 * t * (t - 0.5)], axis=-1)


def _hanging_on_box(
    points: Array,
    key_of: dict[tuple[int, int, int], int],
    fine_nodes: IntArray,
    coarse_nodes: NDArray[np.bool_],
    h: float,
    a: float,
    bottom: float,
    d: float,
) -> HangingNodes:
    """The fine nodes on the box's sides x = a, y = a and top z = bottom + d that are not
    coarse nodes, each with the 9 nodes of the coarse face (size ``h``) it lies on."""
    p = points[fine_nodes]
    tol = 1e-9
    on_x = np.abs(p[:, 0] - a) < tol
    on_y = np.abs(p[:, 1] - a) < tol
    on_top = np.abs(p[:, 2] - (bottom + d)) < tol
    within = (p[:, 0] < a + tol) & (p[:, 1] < a + tol) & (p[:, 2] < bottom + d + tol)
    cand = fine_nodes[(on_x | on_y | on_top) & within & ~coarse_nodes[fine_nodes]]
    nodes, masters, weights = [], [], []
    for n in cand:
        x = points[n]
        # The face's plane: the first of x = a, y = a, top that holds the node.
        if abs(x[0] - a) < tol:
            fixed, free = 0, (1, 2)
        elif abs(x[1] - a) < tol:
            fixed, free = 1, (0, 2)
        else:
            fixed, free = 2, (0, 1)
        origin = np.array([0.0, 0.0, bottom])
        lo, t = [], []
        for axis in free:
            s = (x[axis] - origin[axis]) / h
            i = min(int(np.floor(s + 1e-9)), max(0, int(np.ceil(s - 1e-9)) - 1))
            lo.append(origin[axis] + i * h)
            t.append(s - i)
        w = _quadratic(np.array(t))  # (2, 3)
        ids, ws = [], []
        for i in range(3):
            for j in range(3):
                y = x.copy()
                y[free[0]] = lo[0] + 0.5 * i * h
                y[free[1]] = lo[1] + 0.5 * j * h
                y[fixed] = x[fixed]
                ids.append(key_of[_key(y)])
                ws.append(w[0, i] * w[1, j])
        nodes.append(n)
        masters.append(ids)
        weights.append(ws)
    if not nodes:
        return HangingNodes(np.zeros(0, np.int64), np.zeros((0, 9), np.int64), np.zeros((0, 9)))
    wts = np.asarray(weights)
    ids_all = np.asarray(masters, dtype=np.int64)
    wts[np.abs(wts) < 1e-14] = 0.0
    # Nonzero weights first; an unused slot repeats the first master (weight 0), so
    # that it adds nothing to the matrix pattern.
    order = np.argsort(wts == 0.0, axis=1, kind="stable")
    wts = np.take_along_axis(wts, order, axis=1)
    ids_all = np.take_along_axis(ids_all, order, axis=1)
    ids_all = np.where(wts == 0.0, ids_all[:, :1], ids_all)
    return HangingNodes(np.asarray(nodes), ids_all, wts)


def _key(x: Array) -> tuple[int, int, int]:
    k = np.round(np.asarray(x) / KEY_TOL).astype(np.int64)
    return int(k[0]), int(k[1]), int(k[2])


def nested_gel(
    bottom: float,
    height: float,
    half_width: float,
    size: float,
    near_radius: float,
    near_depth: float,
    layers: int = 2,
    growth: float = 1.5,
    max_size: float = 8.0,
) -> NestedGel:
    """Mesh the quarter gel box [0, L]^2 x [b, b + H] in nested levels (see the module).

    Parameters
    ----------
    bottom, height, half_width : float
        b, H and L (D0).
    size : float
        Level 0's element size.
    near_radius, near_depth : float
        Level 0's extent (rounded up to the next level's size).
    layers : int
        Elements of each level beyond the box inside it.
    growth, max_size : float
        The outer level's growth beyond the last box, and the largest element.

    Examples
    --------
    >>> gel = nested_gel(0.5, 3.0, 4.0, 0.25, 0.5, 0.5, layers=1)
    >>> gel.sizes, len(gel.hanging) > 0
    ((0.25, 0.5, 1.0), True)
    """
    boxes = nested_boxes(half_width, height, size, near_radius, near_depth, layers, max_size)
    all_points, all_cells, levels, offset = [], [], [], 0
    inner: tuple[float, float] | None = None
    for k, (h, a, d) in enumerate(boxes):
        pts, cells = _block(_lines(h, a), _lines(h, a), bottom + _lines(h, d))
        if inner is not None:
            cells = _outside(pts, cells, inner[0], bottom, inner[1])
        all_points.append(pts)
        all_cells.append(cells + offset)
        levels.append(np.full(len(cells), k))
        offset += len(pts)
        inner = (a, d)
    assert inner is not None
    h_out = 2.0 * boxes[-1][0]
    xy = with_midpoints(uniform_then_geometric(half_width, inner[0], h_out, growth, max_size))
    z = bottom + with_midpoints(uniform_then_geometric(height, inner[1], h_out, growth, max_size))
    pts, cells = _block(xy, xy, z)
    cells = _outside(pts, cells, inner[0], bottom, inner[1])
    all_points.append(pts)
    all_cells.append(cells + offset)
    levels.append(np.full(len(cells), len(boxes)))
    coords = np.concatenate(all_points)
    cells_all = np.concatenate(all_cells)
    level = np.concatenate(levels)
    # Merge coincident nodes and keep only the nodes some element uses.
    keys = np.round(coords / KEY_TOL).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    cells_all = inverse.ravel()[cells_all]
    used = np.unique(cells_all)
    order = used[np.argsort(first[used])]  # numbering in order of first appearance
    new_id = np.full(len(first), -1, dtype=np.int64)
    new_id[order] = np.arange(len(order))
    cells_all = new_id[cells_all]
    points = coords[first[order]]
    key_of = {_key(p): i for i, p in enumerate(points)}
    parts = []
    for k, (h, a, d) in enumerate(boxes):
        fine_nodes = np.unique(cells_all[level == k])
        coarse = np.zeros(len(points), dtype=bool)
        coarse[np.unique(cells_all[level == k + 1])] = True
        parts.append(_hanging_on_box(points, key_of, fine_nodes, coarse, 2.0 * h, a, bottom, d))
    hanging = HangingNodes.join(parts)
    if np.isin(hanging.masters[hanging.weights != 0.0], hanging.nodes).any():
        raise AssertionError("a hanging node's master hangs itself: the levels are too close")
    return NestedGel(
        points=points,
        cells=cells_all,
        hanging=hanging,
        sizes=(*tuple(h for h, _, _ in boxes), h_out),
        level=level,
    )
