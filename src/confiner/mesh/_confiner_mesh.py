"""The meshes of the confiner problem: cell (O-grid) and gel slab (graded grid).

All lengths are in initial cell diameters D0. The cell is a hemisphere of radius
0.5 on the glass plane z = 0; the gel occupies [0, gel_radius] x [0.5, 0.5 + gel_height]
in the (r, z) meridian plane (or the (x, y) plane in plane strain).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confiner.mesh._block import arc, block_cells, line, merge_blocks, transfinite_block
from confiner.mesh._grading import geometric, uniform_then_geometric

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

CELL_RADIUS = 0.5


@dataclass(frozen=True)
class MeshSpec:
    """Resolution of the confiner mesh (dimensionless, lengths in D0).

    Parameters
    ----------
    cell_core : int
        Elements per side of the square core of the cell O-grid.
    cell_shell : int
        Elements across each curved shell block of the cell (core to surface).
    core_fraction : float
        Side of the core square as a fraction of the cell radius.
    shell_ratio : float
        Size ratio of successive shell elements toward the surface (< 1 refines).
    base_ratio : float
        Size ratio of successive elements away from the base (> 1 refines at the
        bonded corner).
    gel_size : float
        Element size of the gel near the cell.
    gel_near_radius, gel_near_depth : float
        Radial extent and depth of the uniformly fine gel region next to the cell.
    gel_growth : float
        Growth factor of gel elements beyond the fine region.
    gel_max_size : float
        Largest gel element.
    """

    cell_core: int = 6
    cell_shell: int = 6
    core_fraction: float = 0.55
    shell_ratio: float = 0.85
    base_ratio: float = 1.12
    gel_size: float = 0.05
    gel_near_radius: float = 1.4
    gel_near_depth: float = 0.5
    gel_growth: float = 1.35
    gel_max_size: float = 6.0

    def refined(self, factor: float) -> MeshSpec:
        """A spec with element sizes divided by ``factor`` (counts multiplied)."""
        return MeshSpec(
            cell_core=max(1, round(self.cell_core * factor)),
            cell_shell=max(1, round(self.cell_shell * factor)),
            core_fraction=self.core_fraction,
            shell_ratio=self.shell_ratio ** (1.0 / factor),
            base_ratio=self.base_ratio ** (1.0 / factor),
            gel_size=self.gel_size / factor,
            gel_near_radius=self.gel_near_radius,
            gel_near_depth=self.gel_near_depth,
            gel_growth=self.gel_growth ** (1.0 / factor),
            gel_max_size=self.gel_max_size / factor,
        )


MESH_PRESETS: dict[str, MeshSpec] = {
    # Coarse keeps the gel finer than the cell along the contact (slave finer than
    # master) and grows the gel fast: quick, still valid (penetration < 1e-3 D0).
    "coarse": MeshSpec(
        cell_core=4,
        cell_shell=4,
        gel_size=0.05,
        gel_near_radius=1.2,
        gel_near_depth=0.4,
        gel_growth=1.5,
        gel_max_size=8.0,
    ),
    "default": MeshSpec(),
    "fine": MeshSpec().refined(1.5),
    "seed": MeshSpec().refined(1.65),  # ~16.6k nodes, ~4.1k quad9, as the seed thesis (fig. 5)
}


@dataclass(frozen=True)
class ConfinerMesh:
    """Nodes, elements and named boundaries of the cell and gel meshes.

    Ordered node lists run along the boundary with the body on the left.
    """

    points: Array
    cell_cells: IntArray
    gel_cells: IntArray
    cell_axis: IntArray
    cell_base: IntArray
    cell_surface: IntArray
    gel_axis: IntArray
    gel_top: IntArray
    gel_bottom: IntArray
    gel_outer: IntArray

    @property
    def n_points(self) -> int:
        """Number of nodes."""
        return len(self.points)

    @property
    def cell_surface_edges(self) -> IntArray:
        """Quadratic edges (3 nodes) of the free cell surface, corner to top."""
        return _edges(self.cell_surface)

    @property
    def gel_bottom_edges(self) -> IntArray:
        """Quadratic edges (3 nodes) of the gel bottom, axis outward."""
        return _edges(self.gel_bottom)

    @property
    def cell_nodes(self) -> IntArray:
        """Node ids of the cell."""
        return np.unique(self.cell_cells)

    @property
    def gel_nodes(self) -> IntArray:
        """Node ids of the gel."""
        return np.unique(self.gel_cells)


def _edges(ordered: IntArray) -> IntArray:
    n = (len(ordered) - 1) // 2
    idx = 2 * np.arange(n)
    return np.column_stack([ordered[idx], ordered[idx + 1], ordered[idx + 2]])


def _cell_blocks(spec: MeshSpec) -> tuple[Array, IntArray, dict[str, IntArray]]:
    R = CELL_RADIUS
    a = spec.core_fraction * R
    diag = arc((0.0, 0.0), R, np.pi / 4, np.pi / 4)(np.array([0.0]))[0]
    s_core = geometric(spec.cell_core, 1.0)
    t_base = geometric(spec.cell_core, spec.base_ratio)  # fine near the base
    s_shell = geometric(spec.cell_shell, spec.shell_ratio)  # fine near the surface
    core = transfinite_block(
        line((0, 0), (a, 0)),
        line((a, 0), (a, a)),
        line((0, a), (a, a)),
        line((0, 0), (0, a)),
        s_core,
        t_base,
    )
    lower = transfinite_block(
        line((a, 0), (R, 0)),
        arc((0, 0), R, 0.0, np.pi / 4),
        line((a, a), diag),
        line((a, 0), (a, a)),
        s_shell,
        t_base,
    )
    upper = transfinite_block(
        line((0, a), (a, a)),
        line((a, a), diag),
        arc((0, 0), R, np.pi / 2, np.pi / 4),
        line((0, a), (0, R)),
        s_core,
        s_shell,
    )
    points, (g_core, g_low, g_up) = merge_blocks([core, lower, upper])
    cells = np.concatenate([block_cells(g) for g in (g_core, g_low, g_up)])
    surface = np.concatenate([g_low[-1, :], g_up[::-1, -1][1:]])
    base = np.concatenate([g_core[:, 0], g_low[1:, 0]])
    axis = np.concatenate([g_core[0, :], g_up[0, 1:]])
    return points, cells, {"surface": surface, "base": base, "axis": axis}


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
    spec: MeshSpec, gel_height: float = 39.0, gel_radius: float = 50.0, initial_gap: float = 0.0
) -> ConfinerMesh:
    """Mesh the attached hemispherical cell and the gel slab.

    Parameters
    ----------
    spec : MeshSpec
        Resolution.
    gel_height, gel_radius : float
        Gel slab size in D0.
    initial_gap : float
        Gap between the cell top and the gel bottom in D0 (0: touching).
    """
    cell_pts, cell_cells, cell_sets = _cell_blocks(spec)
    gel_pts, gel_cells, gel_sets = _gel_block(
        spec, CELL_RADIUS + initial_gap, gel_height, gel_radius
    )
    offset = len(cell_pts)
    return ConfinerMesh(
        points=np.concatenate([cell_pts, gel_pts]),
        cell_cells=cell_cells,
        gel_cells=gel_cells + offset,
        cell_axis=cell_sets["axis"],
        cell_base=cell_sets["base"],
        cell_surface=cell_sets["surface"],
        gel_axis=gel_sets["axis"] + offset,
        gel_top=gel_sets["top"] + offset,
        gel_bottom=gel_sets["bottom"] + offset,
        gel_outer=gel_sets["outer"] + offset,
    )
