"""What a microscope measures on a 3D cell: its widest footprint, its height, its lowest point.

The 3D counterparts of :func:`confiner.results.lateral_diameter` and
:func:`confiner.results.cell_height`, on a grid of points over every quad9 face of the
cell's surface (the faces' nodes and the points between them, so that a face bulging
between its nodes is seen).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from confiner.contact._mortar3d import NEAREST_TOLERANCE, FaceSurface, surface_projection
from confiner.fem._quad9 import sample_grid
from confiner.fem._quad9 import shape_functions as quad9_shape_functions
from confiner.mesh import ConfinerMesh3D
from confiner.results._validity import Penetration, _ContactPoints

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Sample points per direction on each face (nodes included).
PER_FACE_DIRECTION = 9


def sample_faces(x: Array, faces: IntArray, per_direction: int = PER_FACE_DIRECTION) -> Array:
    """Positions of a regular grid of points on every quad9 face, shape (F * m, 3)."""
    N, _ = quad9_shape_functions(sample_grid(per_direction))
    return np.einsum("ga,fai->fgi", N, x[faces]).reshape(-1, 3)


def lateral_diameter_3d(x: Array, faces: IntArray) -> float:
    """Largest footprint diameter / D0: twice the largest distance from the z axis."""
    p = sample_faces(x, faces)
    return float(2.0 * np.hypot(p[:, 0], p[:, 1]).max())


def cell_height_3d(x: Array, faces: IntArray) -> float:
    """Height / D0: the highest point of the cell's surface above the glass z = 0."""
    return float(sample_faces(x, faces)[:, 2].max())


def lowest_point_3d(x: Array, faces: IntArray) -> float:
    """The lowest point of the surface (negative: below the glass)."""
    return float(sample_faces(x, faces)[:, 2].min())


#: How far (D0) from the other body's extent in z a node is checked against its faces.
NEAR = 0.05


def deepest_penetration_3d(
    x: Array, contacts: Sequence[_ContactPoints], mesh: ConfinerMesh3D, pair: Any
) -> Penetration:
    """The deepest penetration of a 3D state and where it is (the 2D checks' 3D form).

    Parameters
    ----------
    x : ndarray, shape (n, 3)
        Current nodal positions (D0).
    contacts : sequence
        Contact sets (``name``, ``point_gaps(x)``): the depth below zero of their
        contact points' gaps.
    mesh : ConfinerMesh3D
        The model's mesh (its cell surface and gel bottom faces).
    pair : MortarContact3D
        The gel-cell pair (the cell's weighted gaps on the gel's C1 master): its
        slave's nodes are checked against the master surface it holds them on.

    Returns
    -------
    Penetration
        The deepest of the checks (validity) and, in ``unchecked``, the measure that
        is reported but not checked.

    Notes
    -----
    The checks, as in 2D (:func:`confiner.results._validity.deepest_penetration`):
    the contact points' gaps of every pair; the sampled cell surface and gel bottom
    against the glass; the master's nodes (the gel bottom's) against the slave's
    faces (the cell's quad9 surface); and, in 3D also, the slave's nodes against the
    master's C1 surface. The slave's nodes against the master's own quad9 faces are
    measured and reported, not checked, as in 2D the slave's points against the
    master's quadratic edges are not: the contact holds the cell on the gel's C1
    surface, which departs from its quad9 faces by the surface's discretisation error
    where the gel folds round the cell (docs/3d.md, the contact).
    """
    depths = {
        f"the {c.name} contact points": max(0.0, -float(np.min(c.point_gaps(x)))) for c in contacts
    }
    cell_faces, gel_faces = mesh.faces["cell_surface"], mesh.faces["gel_bottom"]
    depths["the cell surface below the glass"] = max(0.0, -lowest_point_3d(x, cell_faces))
    depths["the gel surface below the glass"] = max(0.0, -lowest_point_3d(x, gel_faces))
    cell_nodes, gel_nodes = np.unique(cell_faces), np.unique(gel_faces)
    near_gel = cell_nodes[x[cell_nodes, 2] > x[gel_nodes, 2].min() - NEAR]
    near_cell = gel_nodes[x[gel_nodes, 2] < x[cell_nodes, 2].max() + NEAR]
    near_cell = near_cell[np.hypot(*x[near_cell, :2].T) < np.hypot(*x[cell_nodes, :2].T).max()]
    depths["gel nodes inside the cell"] = _depth_below(x[near_cell], x, FaceSurface(cell_faces))
    unchecked: dict[str, float] = {}
    if len(near_gel):
        unchecked["cell nodes inside the gel's quad9 faces"] = _depth_below(
            x[near_gel], x, FaceSurface(gel_faces)
        )
        depths["cell nodes inside the gel's contact surface"] = _depth_below(
            x[near_gel], x, pair.master
        )
    site = max(depths, key=lambda k: depths[k])
    return Penetration(depths[site], site, unchecked, depths)


def _depth_below(p: Array, x: Array, surface: Any) -> float:
    """The deepest of points ``p`` below ``surface`` (>= 0): the signed gaps along its
    outward normal, of the points whose projection lies on a patch (not beyond the
    surface's edge, where the gap of an extrapolated patch means nothing), each on
    the nearest such patch (a point on a soft cell's top also projects inside the
    faces of its flank rolled onto the glass beneath, at a gap of minus its height)."""
    if not len(p):
        return 0.0
    _, xi, gap = surface_projection(p, x, surface, nearest=True)
    lo, hi = surface.box
    tol = NEAREST_TOLERANCE * (hi - lo)
    on = np.all((xi >= lo - tol) & (xi <= hi + tol), axis=1)
    return max(0.0, -float(gap[on].min())) if np.any(on) else 0.0


def beyond_the_master(x: Array, pair: Any) -> float:
    """How far (D0) the gel-cell contact reaches beyond the gel's master surface.

    The master is one structured grid (the nested gel's fine box, out to
    ``gel_near_radius``); a cell node that carries contact pressure outside its
    current lateral extent would meet an extrapolated edge face. Returns the largest
    such distance in x or y, 0 when the contact stays on the master.
    """
    master_nodes = np.unique(pair.master.ids)
    xy = x[master_nodes, :2]
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    pressed = pair.pressure(x) > 0.0
    if not np.any(pressed):
        return 0.0
    p = pair.positions(x)[pressed, :2]
    return float(max(0.0, (p - hi).max(), (lo - p).max()))


def footprint_3d(x: Array, reference: Array, faces: IntArray, symmetry: str) -> dict[str, float]:
    """The cell's outline seen from above, against its initial outline.

    The surface samples are projected on the glass (mirrored into the whole cell for a
    quarter or half model); their convex hull is the outline a microscope sees of a
    convex cell. The same samples of the reference state are the initial outline, so
    the hull's polygon error cancels in the ratios (1 exactly before loading).

    Parameters
    ----------
    x, reference : ndarray, shape (n_points, 3)
        Current and reference nodal positions.
    faces : ndarray of int, shape (F, 9)
        The cell's surface faces.
    symmetry : str
        The model's symmetry.

    Returns
    -------
    dict
        ``lambda_x``, ``lambda_y``: the diameters along x (the long axis) and y over
        their initial values; ``area_ratio``: the projected area over the initial
        one; ``lambda_area``: its square root, the change of the area-equivalent
        diameter. A half or whole model (a cell that need not be symmetric about
        x = 0: a neighbour along +x) adds ``lambda_plus_x`` and ``lambda_minus_x``,
        the outline's reach along +x and -x over its initial one.
    """
    from scipy.spatial import ConvexHull

    def outline(points: Array) -> Array:
        p = sample_faces(points, faces)[:, :2]
        if symmetry in ("quarter", "half"):
            p = np.concatenate([p, p * [1.0, -1.0]])
        if symmetry == "quarter":
            p = np.concatenate([p, p * [-1.0, 1.0]])
        return p

    now, before = outline(x), outline(reference)
    ratio = float(ConvexHull(now).volume / ConvexHull(before).volume)  # 2D: areas
    extent = np.abs(now).max(axis=0) / np.abs(before).max(axis=0)
    out = {
        "lambda_x": float(extent[0]),
        "lambda_y": float(extent[1]),
        "area_ratio": ratio,
        "lambda_area": float(np.sqrt(ratio)),
    }
    if symmetry != "quarter":
        out["lambda_plus_x"] = float(now[:, 0].max() / before[:, 0].max())
        out["lambda_minus_x"] = float(now[:, 0].min() / before[:, 0].min())
    return out
