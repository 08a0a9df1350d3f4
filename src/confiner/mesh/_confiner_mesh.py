"""The meshes of the confiner problem: cell (O-grid) and gel slab (graded grid).

All lengths are in initial cell diameters D0. The attached cell is a hemisphere of
radius 0.5 on the glass plane z = 0; the suspended cell a sphere of diameter 1
resting on it (centre at z = 0.5). The gel occupies [0, gel_radius] x
[h, h + gel_height] in the (r, z) meridian plane (or the (x, y) plane in plane
strain), with h the cell height.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from confiner.mesh._block import (
    Block,
    arc,
    block_cells,
    line,
    merge_blocks,
    transfinite_block,
)
from confiner.mesh._grading import geometric, uniform_then_geometric
from confiner.mesh._transition import quads_to_quad9, transition_gel_corners

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

CELL_RADIUS = 0.5
GEL_LAYOUTS = ("transition", "tensor")


@dataclass(frozen=True)
class MeshSpec:
    """Resolution of the confiner mesh (dimensionless, lengths in D0).

    Parameters
    ----------
    cell_core : int
        Elements along the core's top edge (and the arc from 45 to 90 degrees).
    cell_shell : int
        Elements per half-edge in the lower region: the arc from 0 to 45 degrees
        has 2 cell_shell elements, the upper shell 2 cell_shell radially.
    core_fraction : float
        Side of the core square as a fraction of the cell radius.
    gel_size : float
        Element size of the gel near the cell.
    gel_near_radius, gel_near_depth : float
        Radial extent and depth of the uniformly fine gel region next to the cell.
    gel_growth : float
        Growth factor of gel elements beyond the fine region.
    gel_max_size : float
        Largest gel element.
    gel_layout : {"transition", "tensor"}
        ``"transition"``: the fine region next to the cell, then L-shaped rings that
        coarsen 3:1 through layers of transition templates, then a tensor grid with
        geometric growth (``mesh/_transition.py``). ``"tensor"``: one tensor-product
        grid, uniform fine columns and rows with geometric growth beyond (the fine
        columns run up through the whole slab, the fine rows out to its rim).
    """

    cell_core: int = 6
    cell_shell: int = 3
    core_fraction: float = 0.55
    gel_size: float = 0.04
    gel_near_radius: float = 1.4
    gel_near_depth: float = 0.5
    gel_growth: float = 1.35
    gel_max_size: float = 6.0
    gel_layout: str = "transition"

    def __post_init__(self) -> None:
        if self.gel_layout not in GEL_LAYOUTS:
            raise ValueError(f"gel_layout must be one of {GEL_LAYOUTS}, got {self.gel_layout!r}")

    def refined(self, factor: float) -> MeshSpec:
        """A spec with element sizes divided by ``factor`` (counts multiplied)."""
        return MeshSpec(
            cell_core=max(1, round(self.cell_core * factor)),
            cell_shell=max(1, round(self.cell_shell * factor)),
            core_fraction=self.core_fraction,
            gel_size=self.gel_size / factor,
            gel_near_radius=self.gel_near_radius,
            gel_near_depth=self.gel_near_depth,
            gel_growth=self.gel_growth ** (1.0 / factor),
            gel_max_size=self.gel_max_size / factor,
            gel_layout=self.gel_layout,
        )


MESH_PRESETS: dict[str, MeshSpec] = {
    # Coarse keeps the gel finer than the cell along the contact (slave finer than
    # master) and grows the gel fast: quick, still valid (penetration < 1e-3 D0).
    "coarse": MeshSpec(
        cell_core=4,
        cell_shell=2,
        gel_size=0.05,
        gel_near_radius=1.2,
        gel_near_depth=0.4,
        gel_growth=1.5,
        gel_max_size=8.0,
    ),
    "default": MeshSpec(),
    "fine": MeshSpec().refined(2.0),
    # The seed thesis's mesh size (fig. 5): ~16.4k nodes, ~4.0k quad9.
    "seed": MeshSpec().refined(2.45),
}


#: The boundaries every confiner mesh names (ordered node lists).
BOUNDARIES = (
    "cell_axis", "cell_base", "cell_surface", "gel_axis", "gel_top", "gel_bottom", "gel_outer",
)  # fmt: skip


@dataclass(frozen=True)
class ConfinerMesh:
    """Nodes, named regions (element sets) and named boundaries of a confiner model.

    Parameters
    ----------
    points : ndarray, shape (n, 2)
        Node coordinates in D0.
    regions : mapping of str to ndarray
        Quad9 connectivity of each region: ``"cell"`` and ``"gel"``, or the parts of
        a cell split by :meth:`split_region`.
    boundaries : mapping of str to ndarray
        Ordered node lists (:data:`BOUNDARIES`), each running along the boundary
        with its body on the left (the cell's axis and base by height and radius).
    cell_regions : tuple of str
        The regions that together are the cell (bonded to each other).
    """

    points: Array
    regions: Mapping[str, IntArray]
    boundaries: Mapping[str, IntArray]
    cell_regions: tuple[str, ...] = ("cell",)

    @property
    def n_points(self) -> int:
        """Number of nodes."""
        return len(self.points)

    @property
    def cell_cells(self) -> IntArray:
        """Connectivity of the whole cell (every cell region)."""
        return np.concatenate([self.regions[name] for name in self.cell_regions])

    @property
    def gel_cells(self) -> IntArray:
        """Connectivity of the gel."""
        return self.regions["gel"]

    @property
    def cell_axis(self) -> IntArray:
        """Cell nodes on the axis (r = 0), by height."""
        return self.boundaries["cell_axis"]

    @property
    def cell_base(self) -> IntArray:
        """Cell nodes on the glass (attached cell), by radius; none for the sphere."""
        return self.boundaries["cell_base"]

    @property
    def cell_surface(self) -> IntArray:
        """The cell's free surface, from the base (or lower pole) to the top."""
        return self.boundaries["cell_surface"]

    @property
    def gel_axis(self) -> IntArray:
        """Gel nodes on the axis, by height."""
        return self.boundaries["gel_axis"]

    @property
    def gel_top(self) -> IntArray:
        """Gel nodes under the piston, by radius."""
        return self.boundaries["gel_top"]

    @property
    def gel_bottom(self) -> IntArray:
        """The gel's bottom face, by radius."""
        return self.boundaries["gel_bottom"]

    @property
    def gel_outer(self) -> IntArray:
        """The gel's outer side, by height."""
        return self.boundaries["gel_outer"]

    @property
    def cell_surface_edges(self) -> IntArray:
        """Quadratic edges (3 nodes each) of the cell surface, in order."""
        return _edges(self.cell_surface)

    @property
    def gel_bottom_edges(self) -> IntArray:
        """Quadratic edges of the gel's bottom face, in order."""
        return _edges(self.gel_bottom)

    @property
    def cell_nodes(self) -> IntArray:
        """Every node of the cell."""
        return np.unique(self.cell_cells)

    @property
    def gel_nodes(self) -> IntArray:
        """Every node of the gel."""
        return np.unique(self.gel_cells)

    def region_edges(self, name: str) -> IntArray:
        """Ordered quadratic edges of a boundary (``"cell_surface"``, ``"gel_bottom"``, ...)."""
        return _edges(self.boundaries[name])

    def split_region(
        self,
        name: str,
        parts: Mapping[str, Callable[[Array], NDArray[np.bool_]] | NDArray[np.bool_]],
    ) -> ConfinerMesh:
        """Split region ``name`` into bonded parts.

        Parameters
        ----------
        name : str
            The region to split (e.g. ``"cell"``).
        parts : mapping of str to callable or boolean array
            For each new region, which of the region's elements it takes: a mask
            over them, or a test of their centroids (array (E, 2) in D0). Every
            element must be taken exactly once.

        Returns
        -------
        ConfinerMesh
            The same nodes (the parts share the nodes on their interface: bonded),
            with ``name`` replaced by the parts. Splitting a cell region keeps the
            parts in ``cell_regions``.

        Examples
        --------
        >>> import numpy as np
        >>> mesh = build_confiner_mesh(MESH_PRESETS["coarse"])
        >>> shell = mesh.split_region("cell", {
        ...     "cortex": lambda c: np.hypot(c[:, 0], c[:, 1]) > 0.4,
        ...     "interior": lambda c: np.hypot(c[:, 0], c[:, 1]) <= 0.4})
        >>> sorted(shell.regions), shell.cell_regions
        (['cortex', 'gel', 'interior'], ('cortex', 'interior'))
        """
        cells = self.regions[name]
        centroids = self.points[cells].mean(axis=1)
        picks = {
            part: np.asarray(test(centroids) if callable(test) else test, dtype=bool)
            for part, test in parts.items()
        }
        for part, pick in picks.items():
            if pick.shape != (len(cells),):
                raise ValueError(
                    f"part {part!r} picks {pick.shape} elements; region {name!r} has {len(cells)}"
                )
        count = np.sum(list(picks.values()), axis=0)
        if np.any(count != 1):
            raise ValueError(
                f"splitting {name!r}: {int(np.sum(count == 0))} elements in no part and "
                f"{int(np.sum(count > 1))} in more than one"
            )
        clash = set(parts) & (set(self.regions) - {name})
        if clash:
            raise ValueError(f"region names {sorted(clash)} exist already")
        regions = {k: v for k, v in self.regions.items() if k != name}
        regions.update({part: cells[pick] for part, pick in picks.items()})
        cell_regions = self.cell_regions
        if name in cell_regions:
            at = cell_regions.index(name)
            cell_regions = (*cell_regions[:at], *parts, *cell_regions[at + 1 :])
        return ConfinerMesh(self.points, regions, dict(self.boundaries), cell_regions)


def _edges(ordered: IntArray) -> IntArray:
    n = (len(ordered) - 1) // 2
    idx = 2 * np.arange(n)
    return np.column_stack([ordered[idx], ordered[idx + 1], ordered[idx + 2]])


def _cell_blocks(spec: MeshSpec) -> list[Block]:
    """Quarter disc of the cell: a core, an upper shell and a lower region in six quads.

    The lower region (core edge to arc, 0 to 45 degrees) is cut along the line from
    the bonded corner C = (R, 0) to the core corner K into two triangles, each split
    into three quads through its centroid. C is then shared by two elements whose
    angles (about 50 and 40 degrees) can open as the surface rolls onto the glass;
    with a single element at C its 90-degree corner goes to 180 degrees and the
    element degenerates (the limit of soft bonded cells).
    """
    R = CELL_RADIUS
    a = spec.core_fraction * R
    n = spec.cell_shell
    m = spec.cell_core
    origin, A0, C, K = (0.0, 0.0), (a, 0.0), (R, 0.0), (a, a)
    Q = (R / np.sqrt(2.0), R / np.sqrt(2.0))

    def mid(p: tuple[float, float], q: tuple[float, float]) -> tuple[float, float]:
        return (0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]))

    def centroid(*pts: tuple[float, float]) -> tuple[float, float]:
        return (sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts))

    m1, m2, m3 = mid(A0, C), mid(C, K), mid(K, A0)
    m4 = (R * np.cos(np.pi / 8), R * np.sin(np.pi / 8))
    m5 = mid(Q, K)
    G1 = centroid(A0, C, K)
    G2 = centroid(C, Q, K, m4)
    u_n = geometric(n, 1.0)

    def quad(p0, p1, p2, p3, bottom=None, right=None, top=None, left=None):
        return transfinite_block(
            bottom or line(p0, p1),
            right or line(p1, p2),
            top or line(p3, p2),
            left or line(p0, p3),
            u_n,
            u_n,
        )

    lower = [
        quad(A0, m1, G1, m3),
        quad(m1, C, m2, G1),
        quad(G1, m2, K, m3),
        quad(C, m4, G2, m2, bottom=arc(origin, R, 0.0, np.pi / 8)),
        quad(m4, Q, m5, G2, bottom=arc(origin, R, np.pi / 8, np.pi / 4)),
        quad(G2, m5, K, m2),
    ]
    core = transfinite_block(
        line(origin, A0),
        line(A0, K),
        line((0, a), K),
        line(origin, (0, a)),
        geometric(m, 1.0),
        geometric(2 * n, 1.0),
    )
    upper = transfinite_block(
        line((0, a), K),
        line(K, Q),
        arc(origin, R, np.pi / 2, np.pi / 4),
        line((0, a), (0, R)),
        geometric(m, 1.0),
        geometric(2 * n, 1.0),
    )
    return [core, upper, *lower]


@dataclass(frozen=True)
class CellMesh:
    """The mesh of a cell alone: what a cell-shape builder returns.

    Attributes
    ----------
    points : ndarray, shape (n, 2)
        Node coordinates in D0 (axis r = 0, glass z = 0).
    cells : ndarray, shape (E, 9)
        Counter-clockwise quad9 connectivity.
    surface, base, axis : ndarray of int
        Ordered node lists: the free surface (from the base or lower pole up), the
        nodes on the glass (empty for a cell that only rests on it), the axis.
    top : float
        Height of the cell's top in D0 (where the gel starts).
    """

    points: Array
    cells: IntArray
    surface: IntArray
    base: IntArray
    axis: IntArray
    top: float = field(default=2 * CELL_RADIUS)


CellShapeBuilder = Callable[..., CellMesh]
"""``builder(spec, **parameters)``: a :class:`MeshSpec` and the shape's own parameters
(``spherical_cap``: ``height``), if it has any."""

#: Cell-shape builders by configuration name (``geometry.cell_shape``).
CELL_SHAPES: dict[str, CellShapeBuilder] = {}


def register_cell_shape(name: str) -> Callable[[CellShapeBuilder], CellShapeBuilder]:
    """Register a cell-shape builder under ``name`` (a decorator).

    A builder takes the mesh resolution (:class:`MeshSpec`) and returns a
    :class:`CellMesh` whose axis is r = 0 and whose lowest point is on the glass.
    """

    def add(builder: CellShapeBuilder) -> CellShapeBuilder:
        if name in CELL_SHAPES:
            raise ValueError(f"a cell shape named {name!r} is registered already")
        CELL_SHAPES[name] = builder
        return builder

    return add


def _cell_from_blocks(blocks: list[Block], centre: float, top: float, has_base: bool) -> CellMesh:
    R = CELL_RADIUS
    points, grids = merge_blocks(blocks)
    cells = np.concatenate([block_cells(g) for g in grids])
    cells = _counter_clockwise(points, cells)
    radius = np.hypot(points[:, 0], points[:, 1] - centre)
    on_arc = np.flatnonzero(np.abs(radius - R) < 1e-9)
    surface = on_arc[np.argsort(np.arctan2(points[on_arc, 1] - centre, points[on_arc, 0]))]
    if has_base:
        on_base = np.flatnonzero(np.abs(points[:, 1]) < 1e-12)
        base = on_base[np.argsort(points[on_base, 0])]
    else:
        base = np.zeros(0, dtype=np.int64)
    on_axis = np.flatnonzero(np.abs(points[:, 0]) < 1e-12)
    axis = on_axis[np.argsort(points[on_axis, 1])]
    return CellMesh(points, cells, surface, base, axis, top)


@register_cell_shape("attached_hemisphere")
def attached_hemisphere(spec: MeshSpec) -> CellMesh:
    """A hemisphere of radius 0.5 on the glass, its base on z = 0."""
    return _cell_from_blocks(_cell_blocks(spec), centre=0.0, top=CELL_RADIUS, has_base=True)


@register_cell_shape("suspended_sphere")
def suspended_sphere(spec: MeshSpec) -> CellMesh:
    """A sphere of diameter 1 resting on the glass (centre at z = 0.5), no base.

    The hemisphere's quarter disc and its mirror image about the equator, lifted
    so that the lower pole touches the glass; the surface runs from the lower pole
    to the upper pole.
    """
    R = CELL_RADIUS
    blocks = _cell_blocks(spec)
    mirrored = [Block(b.grid * np.array([1.0, -1.0])) for b in blocks]
    lifted = [Block(b.grid + np.array([0.0, R])) for b in [*blocks, *mirrored]]
    return _cell_from_blocks(lifted, centre=R, top=2 * R, has_base=False)


_FLIP = np.array([0, 3, 2, 1, 7, 6, 5, 4, 8])


def _counter_clockwise(points: Array, cells: IntArray) -> IntArray:
    """Reorder quad9 connectivity so every element is counter-clockwise."""
    p = points[cells[:, :4]]
    area = 0.5 * np.sum(
        p[:, :, 0] * np.roll(p[:, :, 1], -1, 1) - np.roll(p[:, :, 0], -1, 1) * p[:, :, 1], axis=1
    )
    out = cells.copy()
    out[area < 0] = cells[area < 0][:, _FLIP]
    return out


def _gel_mesh(
    spec: MeshSpec, bottom: float, height: float, radius: float
) -> tuple[Array, IntArray, dict[str, IntArray]]:
    """Gel nodes, elements and boundaries in the layout of ``spec``.

    The transition layout falls back to the tensor grid where its fine region does
    not fit in the slab.
    """
    if spec.gel_layout == "transition":
        corners = transition_gel_corners(
            radius,
            height,
            spec.gel_size,
            spec.gel_near_radius,
            spec.gel_near_depth,
            spec.gel_max_size,
            spec.gel_growth,
        )
        if corners is not None:
            points, cells = quads_to_quad9(corners)
            points[:, 1] += bottom
            return points, cells, _rectangle_sides(points, bottom, height, radius)
    return _gel_block(spec, bottom, height, radius)


def _rectangle_sides(
    points: Array, bottom: float, height: float, radius: float, tol: float = 1e-9
) -> dict[str, IntArray]:
    """Ordered node lists of the slab's sides (bottom and top by r, axis and outer by z)."""
    r, z = points[:, 0], points[:, 1]

    def side(on: NDArray[np.bool_], by: Array) -> IntArray:
        ids = np.flatnonzero(on)
        return ids[np.argsort(by[ids], kind="stable")]

    return {
        "bottom": side(np.abs(z - bottom) < tol, r),
        "top": side(np.abs(z - bottom - height) < tol, r),
        "axis": side(np.abs(r) < tol, z),
        "outer": side(np.abs(r - radius) < tol, z),
    }


def _gel_block(
    spec: MeshSpec, bottom: float, height: float, radius: float
) -> tuple[Array, IntArray, dict[str, IntArray]]:
    r_edges = uniform_then_geometric(
        radius, spec.gel_near_radius, spec.gel_size, spec.gel_growth, spec.gel_max_size
    )
    z_edges = uniform_then_geometric(
        height, spec.gel_near_depth, spec.gel_size, spec.gel_growth, spec.gel_max_size
    )
    block = transfinite_block(
        line((0, bottom), (radius, bottom)),
        line((radius, bottom), (radius, bottom + height)),
        line((0, bottom + height), (radius, bottom + height)),
        line((0, bottom), (0, bottom + height)),
        r_edges / radius,
        z_edges / height,
    )
    points, (g,) = merge_blocks([block])
    sets = {"bottom": g[:, 0], "top": g[:, -1], "axis": g[0, :], "outer": g[-1, :]}
    return points, block_cells(g), sets


def build_confiner_mesh(
    spec: MeshSpec,
    gel_height: float = 39.0,
    gel_radius: float = 50.0,
    initial_gap: float = 0.0,
    cell_shape: str = "attached_hemisphere",
    cell_parameters: Mapping[str, float] | None = None,
    cell_parts: Callable[[CellMesh], tuple[CellMesh, Mapping[str, NDArray[np.bool_]]]]
    | None = None,
) -> ConfinerMesh:
    """Mesh the cell and the gel slab.

    Parameters
    ----------
    spec : MeshSpec
        Resolution.
    gel_height, gel_radius : float
        Gel slab size in D0.
    initial_gap : float
        Gap between the cell top and the gel bottom in D0 (0: touching).
    cell_shape : str
        A registered cell shape (:data:`CELL_SHAPES`): ``"attached_hemisphere"``
        (radius 0.5 on the glass) or ``"suspended_sphere"`` (diameter 1 resting on it),
        ``"spherical_cap"`` (``mesh/_cap.py``).
    cell_parameters : mapping, optional
        The builder's shape parameters (``{"height": 0.3}`` for ``"spherical_cap"``).
    cell_parts : callable, optional
        Remeshes the built cell into bonded parts (the cortex layer,
        :func:`confiner.mesh.with_cortex`): returns the new cell and its
        ``split_region`` masks.
    """
    if cell_shape not in CELL_SHAPES:
        raise ValueError(f"cell_shape must be one of {tuple(CELL_SHAPES)}, got {cell_shape!r}")
    cell = CELL_SHAPES[cell_shape](spec, **(cell_parameters or {}))
    parts: Mapping[str, NDArray[np.bool_]] | None = None
    if cell_parts is not None:
        cell, parts = cell_parts(cell)
    gel_pts, gel_cells, gel_sets = _gel_mesh(spec, cell.top + initial_gap, gel_height, gel_radius)
    offset = len(cell.points)
    boundaries = {
        "cell_axis": cell.axis,
        "cell_base": cell.base,
        "cell_surface": cell.surface,
        **{f"gel_{side}": gel_sets[side] + offset for side in ("axis", "top", "bottom", "outer")},
    }
    mesh = ConfinerMesh(
        points=np.concatenate([cell.points, gel_pts]),
        regions={"cell": cell.cells, "gel": gel_cells + offset},
        boundaries=boundaries,
    )
    return mesh if parts is None else mesh.split_region("cell", parts)
