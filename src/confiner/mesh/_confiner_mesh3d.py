"""The three-dimensional confiner mesh: the hemispherical cell and a graded gel box.

Lengths in D0. The cell is the hemisphere of radius 0.5 on the glass z = 0
(:mod:`confiner.mesh._hemisphere`); the gel the box above it, z in [h, h + H]
with h the cell's top, x and y in [0, L] (quarter), [-L, L] x [0, L] (half) or
[-L, L]^2 (none). The gel's layout (``gel_layout``):

- ``"transition"`` (default): nested levels, uniform elements of ``gel_size`` over
  the cell (out to ``gel_near_radius``, down to ``gel_near_depth``), each level
  around it twice the size and ``gel_layers`` elements thick, the nodes of a fine
  level on a coarse face hanging (:mod:`confiner.mesh._nested_gel`); the 2D model's
  transition layers do the same job with 3:1 templates;
- ``"tensor"``: a graded tensor grid, uniform ``gel_size`` over the cell, then
  growing by ``gel_growth`` up to ``gel_max_size`` (its fine columns run through the
  whole slab: several times the elements). A gel box too narrow for the transition's
  fine box (a dense culture's unit cell) gets the tensor grid.

A half or full model is the quarter mirrored about x = 0 and then y = 0, so the three
describe the same discretisation of a symmetric problem.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confiner.fem._element import HEX27
from confiner.mesh._confiner_mesh import CELL_RADIUS
from confiner.mesh._cortex_3d import with_cortex_3d
from confiner.mesh._ellipsoid import Ellipsoid
from confiner.mesh._grading import uniform_then_geometric, with_midpoints
from confiner.mesh._hemisphere import hemisphere_octant_grids, hemisphere_to_cap
from confiner.mesh._hex_block import boundary_faces, merge_hex_blocks, mirrored_with_map
from confiner.mesh._nested_gel import HangingNodes, nested_boxes, nested_gel

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: The symmetry of a 3D model: which planes bound it.
SYMMETRIES = ("quarter", "half", "none")

#: The cell shapes of the 3D mesh (``geometry.cell_shape``).
CELL_SHAPES_3D = ("attached_hemisphere", "suspended_sphere")

#: The 3D gel's layouts (``mesh.gel_layout``).
GEL_LAYOUTS_3D = ("transition", "tensor")


@dataclass(frozen=True)
class MeshSpec3D:
    """Resolution of the 3D confiner mesh (lengths in D0).

    Parameters
    ----------
    cell_core : int
        Elements along each edge of the cell's core cube (and of each shell patch).
    cell_shell : int
        Elements across the cell's shell, core to surface.
    core_fraction : float
        Side of the core cube as a fraction of the cell radius.
    shell_ratio : float
        Growth of the shell's element sizes outwards (< 1: finer at the surface).
    cell_grading : float
        Growth of the cell's element sizes away from the axis and the base (> 1:
        finer at the pole and the base's rim; 1: uniform, the presets).
    gel_size : float
        Gel element size over the cell.
    gel_near_radius, gel_near_depth : float
        Extent (x and y) and depth of the uniformly fine gel region.
    gel_growth : float
        Growth factor of gel elements beyond it (tensor layout; the transition's
        outer level beyond its last box).
    gel_max_size : float
        Largest gel element.
    gel_layout : {"transition", "tensor"}
        Nested levels with hanging nodes, or the graded tensor grid (module).
    gel_layers : int
        Elements of each transition level beyond the level inside it.
    rim_split : bool
        Split the cell's bonded rim corner in the x and y shells, so that two
        elements share the rim (:mod:`confiner.mesh._hemisphere`; the corner is k
        elements square, k = min(cell_core, cell_shell) rounded down to even; needs
        both >= 2): what lets a soft cell's flank roll onto the glass.
    """

    cell_core: int = 4
    cell_shell: int = 3
    core_fraction: float = 0.45
    shell_ratio: float = 0.8
    gel_size: float = 0.125
    gel_near_radius: float = 1.0
    gel_near_depth: float = 0.5
    gel_growth: float = 1.6
    gel_max_size: float = 10.0
    gel_layout: str = "tensor"
    gel_layers: int = 2
    cell_grading: float = 1.0
    rim_split: bool = False

    def __post_init__(self) -> None:
        if self.gel_layout not in GEL_LAYOUTS_3D:
            raise ValueError(f"gel_layout must be one of {GEL_LAYOUTS_3D}, got {self.gel_layout!r}")
        if self.gel_layers < 1:
            raise ValueError(f"gel_layers must be >= 1, got {self.gel_layers}")
        if self.cell_core < 1 or self.cell_shell < 1:
            raise ValueError(
                f"cell_core and cell_shell must be >= 1, got {self.cell_core}, {self.cell_shell}"
            )
        if self.rim_split and min(self.cell_core, self.cell_shell) < 2:
            raise ValueError(
                "rim_split needs cell_core and cell_shell >= 2, got "
                f"{self.cell_core}, {self.cell_shell}"
            )
        if not 0.1 <= self.core_fraction <= 0.55:
            raise ValueError(f"core_fraction must be in [0.1, 0.55], got {self.core_fraction}")

    def refined(self, factor: float) -> MeshSpec3D:
        """A spec with element sizes divided by ``factor`` (counts multiplied)."""
        core = max(1, round(self.cell_core * factor))
        shell = max(1, round(self.cell_shell * factor))
        return MeshSpec3D(
            cell_core=core,
            cell_shell=shell,
            core_fraction=self.core_fraction,
            shell_ratio=self.shell_ratio ** (1.0 / factor),
            gel_size=self.gel_size / factor,
            gel_near_radius=self.gel_near_radius,
            gel_near_depth=self.gel_near_depth,
            gel_growth=self.gel_growth ** (1.0 / factor),
            gel_max_size=self.gel_max_size / factor,
            gel_layout=self.gel_layout,
            gel_layers=self.gel_layers,
            cell_grading=self.cell_grading ** (1.0 / factor),
            rim_split=self.rim_split and min(core, shell) >= 2,
        )


#: 3D resolutions by name (the transition layout); each refinement halves every
#: element size. The gel's fine box over the cell is 2 elements deep: the levels
#: below it carry the depth. The default cell has 8 core elements (surface elements
#: of ~0.05 D0), finer than the gel's 0.0625 D0 at the cell: the weighted gaps' slave
#: finer than their master, which the penetration checks need (its result on the
#: seed's gel at E_cell/E_gel = 1 passes them, 6 / 3's does not; docs/3d.md, the contact).
#: The flattest spherical cap (``geometry.cell_height``, h0 / D0) the 3D mesh is made for:
#: the hemisphere's mesh laid on the cap keeps its elements' Jacobian ratio (min / max
#: within an element) at 0.19 or more on the default preset down to 0.25, and 0.03 at
#: 0.2 (near the axis, where the ray map flattens the core most).
MIN_CAP_HEIGHT_3D = 0.25

#: Every preset splits the cell's bonded rim (``rim_split``): with one element at the
#: rim, a soft cell's flank rolling onto the glass folds it (E_cell/E_gel = 0.3 on the
#: default mesh: the line search stops at 0.45 D0 of travel; split, it converges).
MESH_PRESETS_3D: dict[str, MeshSpec3D] = {
    "coarse": MeshSpec3D(
        cell_core=2,
        cell_shell=2,
        gel_size=0.125,
        gel_near_depth=0.25,
        rim_split=True,
        gel_layout="transition",
    ),
    "default": MeshSpec3D(
        cell_core=8,
        cell_shell=4,
        gel_size=0.0625,
        gel_near_depth=0.125,
        rim_split=True,
        gel_layout="transition",
    ),
}
#: The fine cell (10 core / 5 shell elements) under the default's gel: 104,564 unknowns
#: on the seed's gel with its rim split (100,692 before, valid there at E_cell/E_gel = 1
#: with a third of the penetration bound to spare, 6.7e-4 D0, against the default's
#: 5 %, in 17 min, 6.2 GB; docs/3d.md).
#: (The default refined twice over, 16 / 8 under a 0.03125 gel, would have ~8x the
#: default's unknowns: beyond 2 cores and 8 GB.)
MESH_PRESETS_3D["fine"] = dataclasses.replace(
    MESH_PRESETS_3D["default"], cell_core=10, cell_shell=5
)

#: The tensor layout's resolutions (``mesh.gel_layout = "tensor"``; the 3D results of
#: confiner 0.3's first 3D tables).
TENSOR_PRESETS_3D: dict[str, MeshSpec3D] = {
    "coarse": MeshSpec3D(cell_core=2, cell_shell=2, gel_size=0.25),
    "default": MeshSpec3D(),
    "fine": MeshSpec3D().refined(2.0),
}


@dataclass(frozen=True)
class ConfinerMesh3D:
    """Nodes, named regions and named boundaries of a 3D confiner model.

    Attributes
    ----------
    points : ndarray, shape (n, 3)
        Node coordinates in D0.
    regions : mapping of str to ndarray
        Hexahedron27 connectivity of ``"cell"`` (or of the cortex-shell cell's
        ``"interior"`` and ``"cortex"``) and ``"gel"``.
    boundaries : mapping of str to ndarray
        Node sets (sorted): ``cell_base``, ``cell_surface``, ``gel_bottom``,
        ``gel_top``, ``gel_outer`` and, where the model has that symmetry plane,
        ``cell_symmetry_x`` / ``gel_symmetry_x`` (the plane x = 0) and
        ``cell_symmetry_y`` / ``gel_symmetry_y`` (y = 0).
    faces : mapping of str to ndarray
        Quad9 faces (outward node lists, shape (F, 9)) of ``cell_surface``,
        ``cell_base``, ``gel_bottom`` and ``gel_top``, and ``gel_contact``: the part
        of the gel's bottom that is one structured grid (the transition layout's
        fine box; the tensor layout's whole bottom), the gel-cell pair's master.
    symmetry : str
        ``"quarter"``, ``"half"`` or ``"none"``.
    hanging : HangingNodes or None
        The gel's hanging nodes (transition layout), or None.
    gel_layout : str
        The layout the gel was built with.
    cell_regions : tuple of str
        The regions that make the cell.
    """

    points: Array
    regions: Mapping[str, IntArray]
    boundaries: Mapping[str, IntArray]
    faces: Mapping[str, IntArray]
    symmetry: str
    hanging: HangingNodes | None = None
    gel_layout: str = "tensor"
    cell_regions: tuple[str, ...] = ("cell",)

    @property
    def n_points(self) -> int:
        """Number of nodes."""
        return len(self.points)

    @property
    def cell_surface(self) -> IntArray:
        """The cell's outer surface nodes (sorted)."""
        return self.boundaries["cell_surface"]

    @property
    def element(self) -> str:
        """The element type of every region."""
        return HEX27.name


def _rim_corner(spec: MeshSpec3D) -> int:
    """Elements across the split rim corner (0: not split): the largest even number
    that fits the shell and the core."""
    return 2 * (min(spec.cell_core, spec.cell_shell) // 2) if spec.rim_split else 0


def _graded(spec: MeshSpec3D, length: float, near: float) -> Array:
    """Element boundaries on [0, length]: uniform ``gel_size`` over ``near``, then growing."""
    return uniform_then_geometric(length, near, spec.gel_size, spec.gel_growth, spec.gel_max_size)


def _tensor_block(x: Array, y: Array, z: Array) -> Array:
    """The node grid (mid-nodes included) of the element boundaries x, y, z."""
    gx, gy, gz = np.meshgrid(with_midpoints(x), with_midpoints(y), with_midpoints(z), indexing="ij")
    return np.stack([gx, gy, gz], axis=-1)


def _gel_grid(spec: MeshSpec3D, bottom: float, height: float, half_width: float) -> Array:
    xy = _graded(spec, half_width, spec.gel_near_radius)
    return _tensor_block(xy, xy, bottom + _graded(spec, height, spec.gel_near_depth))


def _neighbour_gel_grid(
    spec: MeshSpec3D, bottom: float, height: float, half_width: float, plane: float
) -> Array:
    """The half model's gel with a neighbour along +x: x from -L to the mid-plane
    ``plane``, y from 0 to L (one tensor block, the cell's side graded as the
    quarter's)."""
    far = _graded(spec, half_width, spec.gel_near_radius)
    near = _graded(spec, plane, spec.gel_near_radius)
    x = np.concatenate([-far[::-1], near[1:]])
    return _tensor_block(x, far, bottom + _graded(spec, height, spec.gel_near_depth))


def _symmetric(
    points: Array, cells: IntArray, symmetry: str, hanging: HangingNodes | None = None
) -> tuple[Array, IntArray, HangingNodes | None]:
    axes = {"quarter": (), "half": (0,), "none": (0, 1)}[symmetry]
    for axis in axes:
        n = len(points)
        points, cells, node_id = mirrored_with_map(points, cells, axis=axis)
        if hanging is not None:
            hanging = HangingNodes.join(
                [hanging.renumbered(node_id[:n]), hanging.renumbered(node_id[n:])]
            )
    return points, cells, hanging


def _nested_fits(spec: MeshSpec3D, gel_height: float, gel_half_width: float) -> bool:
    try:
        nested_boxes(
            gel_half_width, gel_height, spec.gel_size, spec.gel_near_radius,
            spec.gel_near_depth, spec.gel_layers, spec.gel_max_size,
        )  # fmt: skip
    except ValueError:
        return False
    return True


def build_confiner_mesh_3d(
    spec: MeshSpec3D | None = None,
    symmetry: str = "quarter",
    gel_height: float = 39.0,
    gel_half_width: float = 50.0,
    initial_gap: float = 0.0,
    cell_aspect: float = 1.0,
    neighbour_distance: float | None = None,
    cell_height: float = CELL_RADIUS,
    cortex_thickness: float | None = None,
    cell_shape: str = "attached_hemisphere",
) -> ConfinerMesh3D:
    """Mesh the hemispherical cell (or a spherical cap, or the resting sphere) and the
    gel box in 3D.

    Parameters
    ----------
    spec : MeshSpec3D, optional
        Resolution (default :class:`MeshSpec3D`).
    symmetry : {"quarter", "half", "none"}
        Quarter: x, y >= 0 with the symmetry planes x = 0 and y = 0; half: y >= 0
        with the plane y = 0; none: the whole cell and gel.
    gel_height : float
        Gel thickness in D0.
    gel_half_width : float
        Half the gel box's side in D0 (the 2D model's gel radius).
    initial_gap : float
        Gap between the cell's top and the gel's bottom in D0.
    cell_aspect : float
        Footprint aspect ratio: the hemisphere stretched by sqrt(aspect) along x and
        shrunk by it along y (a half-ellipsoid of the same height and footprint area).
    neighbour_distance : float, optional
        Centre distance (D0) of an identical cell along +x (``symmetry = "half"``): the
        gel ends at the mid-plane x = distance / 2, a symmetry plane (boundary
        ``gel_neighbour_plane``), and runs to x = -L on the other side; the gel is then
        the tensor grid.
    cell_height : float
        The attached cell's height at its centre (D0): 0.5 the hemisphere; below it a
        spherical cap on the same footprint (``geometry.cell_height``, docs/cell_shape.md):
        the hemisphere's mesh laid on it along the rays from the base's centre, smoothly
        near it (:func:`~confiner.mesh._hemisphere.hemisphere_to_cap`), before the
        stretch of ``cell_aspect``. The gel starts at its top.
    cortex_thickness : float, optional
        The cortex-shell cell (any of the shapes above): a layer of this normal
        thickness (D0) on the free surface, the regions ``"cortex"`` (two hexahedra27
        through it) and ``"interior"`` instead of ``"cell"``, laid along the rays from
        the base's centre (the sphere's centre) after the cap and the stretch
        (:func:`~confiner.mesh._cortex_3d.with_cortex_3d`).
    cell_shape : {"attached_hemisphere", "suspended_sphere"}
        The attached cell (the hemisphere, or the cap of ``cell_height``), or the
        sphere of diameter 1 resting on the glass at its south pole: the
        hemisphere's O-grid (without a rim split) and its mirror image about the
        equator, held by contact alone. The sphere has no ``cell_base``; its nodes on
        the z axis are ``cell_axis``, its equator's node on +x ``cell_equator_x`` (the
        supports that hold its rigid motions in a half or whole model).

    Examples
    --------
    >>> mesh = build_confiner_mesh_3d(MeshSpec3D(cell_core=1, cell_shell=1, gel_size=0.5),
    ...                               gel_height=1.0, gel_half_width=1.0)
    >>> mesh.points.shape[1], sorted(mesh.regions), mesh.symmetry
    (3, ['cell', 'gel'], 'quarter')
    """
    spec = MeshSpec3D() if spec is None else spec
    if symmetry not in SYMMETRIES:
        raise ValueError(
            f"symmetry must be one of {', '.join(SYMMETRIES)}, got {symmetry!r}; "
            "'quarter' is the default"
        )
    R = CELL_RADIUS
    if gel_half_width <= R:
        raise ValueError(f"gel_half_width must exceed the cell radius {R}, got {gel_half_width}")
    if not 0.0 < cell_height <= R:
        raise ValueError(f"cell_height must be in (0, {R}], got {cell_height!r}")
    if cell_shape not in CELL_SHAPES_3D:
        raise ValueError(
            f"cell_shape must be one of {', '.join(CELL_SHAPES_3D)}, got {cell_shape!r}"
        )
    sphere = cell_shape == "suspended_sphere"
    if sphere and cell_height != R:
        raise ValueError("the suspended sphere has no cell_height (it is a sphere of diameter 1)")
    cell_grids = hemisphere_octant_grids(
        R, spec.cell_core, spec.cell_shell, spec.core_fraction, spec.shell_ratio,
        spec.cell_grading, 0 if sphere else _rim_corner(spec),
    )  # fmt: skip
    cell_pts, cell_cells = merge_hex_blocks(cell_grids)
    if sphere:  # the lower half: the hemisphere's mirror image about its base
        cell_pts, cell_cells, _ = mirrored_with_map(cell_pts, cell_cells, axis=2)
    cell_pts, cell_cells, _ = _symmetric(cell_pts, cell_cells, symmetry)
    cell_parts = {"cell": cell_cells}
    stretch = np.array([np.sqrt(cell_aspect), 1.0 / np.sqrt(cell_aspect), 1.0])
    if cell_height != R:  # a spherical cap: the points moved along rays, smoothly in the core
        cell_pts = hemisphere_to_cap(cell_pts, R, cell_height, inner=spec.core_fraction * R)
    if sphere:  # resting on the glass at its south pole
        cell_pts = cell_pts + np.array([0.0, 0.0, R])
    cell_pts = cell_pts * stretch
    # The cell's surface: on the sphere of the cap (the hemisphere's: centre 0, radius R;
    # the suspended sphere's: centre R above the glass), stretched.
    sphere_radius = 0.5 * (R * R + cell_height * cell_height) / cell_height
    sphere_centre = np.array([0.0, 0.0, R if sphere else cell_height - sphere_radius])
    if cortex_thickness is not None:  # along the rays from the base's (sphere's) centre
        free_surface = Ellipsoid.sphere(sphere_radius, float(sphere_centre[2])).stretched(stretch)
        ray_origin = np.array([0.0, 0.0, R if sphere else 0.0])
        cell_pts, interior, cortex = with_cortex_3d(
            cell_pts, cell_cells, free_surface, cortex_thickness, origin=ray_origin
        )
        cell_parts = {"cortex": cortex, "interior": interior}
        cell_cells = np.concatenate([cortex, interior])
    top = 2.0 * R if sphere else cell_height
    bottom = top + initial_gap
    layout = spec.gel_layout
    if layout == "transition" and not _nested_fits(spec, gel_height, gel_half_width):
        layout = "tensor"  # a narrow box (a culture's unit cell): no room for the levels
    hanging: HangingNodes | None = None
    plane = None if neighbour_distance is None else 0.5 * neighbour_distance
    if plane is not None:
        if symmetry != "half":
            raise ValueError(f"a neighbour needs symmetry 'half', got {symmetry!r}")
        if plane <= R * np.sqrt(cell_aspect):
            raise ValueError(f"neighbour_distance {neighbour_distance} overlaps the cells")
        layout = "tensor"
        gel_pts, gel_cells = merge_hex_blocks(
            [_neighbour_gel_grid(spec, bottom, gel_height, gel_half_width, plane)]
        )
        fine_level = np.ones(len(gel_cells), dtype=bool)
    elif layout == "transition":
        gel = nested_gel(
            bottom, gel_height, gel_half_width, spec.gel_size, spec.gel_near_radius,
            spec.gel_near_depth, spec.gel_layers, spec.gel_growth, spec.gel_max_size,
        )  # fmt: skip
        gel_pts, gel_cells, hanging = _symmetric(gel.points, gel.cells, symmetry, gel.hanging)
        fine_level = np.tile(gel.level == 0, len(gel_cells) // len(gel.cells))
    else:
        gel_pts, gel_cells, _ = _symmetric(
            *merge_hex_blocks([_gel_grid(spec, bottom, gel_height, gel_half_width)]), symmetry
        )
        fine_level = np.ones(len(gel_cells), dtype=bool)
    offset = len(cell_pts)
    points = np.concatenate([cell_pts, gel_pts])
    gel_cells = gel_cells + offset
    if hanging is not None:
        hanging = HangingNodes(hanging.nodes + offset, hanging.masters + offset, hanging.weights)
    tol = 1e-9
    x, y, z = points.T
    is_cell = np.arange(len(points)) < offset
    sets = {
        "cell_base": is_cell & (np.abs(z) < tol) & (not sphere),
        "cell_surface": is_cell
        & (np.abs(np.linalg.norm(points / stretch - sphere_centre, axis=1) - sphere_radius) < tol),
        "gel_bottom": ~is_cell & (np.abs(z - bottom) < tol),
        "gel_top": ~is_cell & (np.abs(z - bottom - gel_height) < tol),
        "gel_outer": ~is_cell
        & ((np.abs(np.abs(x) - gel_half_width) < tol) | (np.abs(np.abs(y) - gel_half_width) < tol)),
    }
    if plane is not None:
        sets["gel_neighbour_plane"] = ~is_cell & (np.abs(x - plane) < tol)
    if sphere:  # the axis through the centre, and the equator's node on +x
        sets["cell_axis"] = is_cell & (np.abs(x) < tol) & (np.abs(y) < tol)
        sets["cell_equator_x"] = (
            is_cell & (np.abs(y) < tol) & (np.abs(z - R) < tol) & (np.abs(x - R * stretch[0]) < tol)
        )
    planes = {"quarter": ("x", "y"), "half": ("y",), "none": ()}[symmetry]
    for name in planes:
        on_plane = np.abs(points[:, "xyz".index(name)]) < tol
        sets[f"cell_symmetry_{name}"] = is_cell & on_plane
        sets[f"gel_symmetry_{name}"] = ~is_cell & on_plane
    faces = {
        "cell_surface": boundary_faces(cell_cells, sets["cell_surface"]),
        "cell_base": boundary_faces(cell_cells, sets["cell_base"]),
        "gel_bottom": boundary_faces(gel_cells, sets["gel_bottom"]),
        "gel_top": boundary_faces(gel_cells, sets["gel_top"]),
        "gel_contact": boundary_faces(gel_cells[fine_level], sets["gel_bottom"]),
    }
    return ConfinerMesh3D(
        points=points,
        regions={**cell_parts, "gel": gel_cells},
        boundaries={k: np.flatnonzero(v) for k, v in sets.items()},
        faces=faces,
        symmetry=symmetry,
        hanging=hanging,
        gel_layout=layout,
        cell_regions=tuple(cell_parts),
    )
