"""Per-cell shape measures from a sub-pixel edge contour (pixel units)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

#: Sub-pixel edge: the iso-line half-way between the cell's and its surroundings' levels.
#: The blur is read from the intensity slope there (Gaussian edge: slope = C / (σ √(2π))),
#: after removing the smoothing of the gradient (GRADIENT_SMOOTH_PX, in quadrature).
GRADIENT_SMOOTH_PX = 1.0


@dataclass(frozen=True)
class CellShape:
    """Shape measures of one segmented cell (px).

    Attributes
    ----------
    label : int
        Label in the frame's segmentation.
    x_px, y_px : float
        Centroid of the edge polygon (column, row; pixel centres at integers).
    area_px2 : float
        Area inside the sub-pixel edge contour (px²).
    diameter_px : float
        Area-equivalent diameter ``d = sqrt(4 A / π)`` with the blur's curvature
        shift removed, ``d + 2 σ² / d`` (px; see :func:`measure_cells`).
    feret_min_px, feret_max_px : float
        Smallest and largest caliper widths of the contour (px), curvature-corrected.
    ellipse_major_px, ellipse_minor_px : float
        Full axes of the ellipse with the contour's area moments (px), same correction.
    orientation : float
        Angle of the major axis from +x towards +y (radians).
    blur_px : float
        Gaussian edge width estimated from the intensity slope on the contour (px).
    contrast : float
        Cell level minus surroundings level (corrected intensity units).
    touches_border : bool
        The cell reaches the image edge (its size is truncated).
    neighbours : tuple of int
        Labels of cells whose masks touch this one (split by the watershed).
    saturated_fraction : float
        Fraction of the cell's pixels at the detector maximum.
    contour : ndarray, shape (n, 2)
        Edge polygon, (row, col) in image pixels.
    """

    label: int
    x_px: float
    y_px: float
    area_px2: float
    diameter_px: float
    feret_min_px: float
    feret_max_px: float
    ellipse_major_px: float
    ellipse_minor_px: float
    orientation: float
    blur_px: float
    contrast: float
    touches_border: bool
    neighbours: tuple[int, ...]
    saturated_fraction: float
    contour: NDArray[np.float64] = field(repr=False)


def polygon_moments(xy: NDArray[np.float64]) -> tuple[float, float, float, NDArray[np.float64]]:
    """Area, centroid and central second-moment matrix of a simple polygon.

    Parameters
    ----------
    xy : ndarray, shape (n, 2)
        Vertices (x, y), either orientation, not repeated at the end.

    Returns
    -------
    area, cx, cy : float
        Unsigned area and centroid.
    cov : ndarray, shape (2, 2)
        ``[[mu20, mu11], [mu11, mu02]]``, the area-normalised central moments.

    Examples
    --------
    >>> sq = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]])
    >>> a, cx, cy, cov = polygon_moments(sq)
    >>> float(a), float(cx), float(cy), round(float(cov[0, 0]), 6)  # mu20 = w^2/12
    (2.0, 1.0, 0.5, 0.333333)
    """
    x, y = xy[:, 0], xy[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    c = x * y1 - x1 * y
    a = c.sum() / 2.0
    cx = ((x + x1) * c).sum() / (6.0 * a)
    cy = ((y + y1) * c).sum() / (6.0 * a)
    ixx = ((x * x + x * x1 + x1 * x1) * c).sum() / (12.0 * a)
    iyy = ((y * y + y * y1 + y1 * y1) * c).sum() / (12.0 * a)
    ixy = ((x * y1 + 2 * x * y + 2 * x1 * y1 + x1 * y) * c).sum() / (24.0 * a)
    cov = np.array([[ixx - cx * cx, ixy - cx * cy], [ixy - cx * cy, iyy - cy * cy]])
    return abs(a), cx, cy, cov


def feret_diameters(xy: NDArray[np.float64]) -> tuple[float, float]:
    """Minimum and maximum caliper (Feret) widths of a point set (rotating calipers).

    Examples
    --------
    >>> sq = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 1.0], [0.0, 1.0]])
    >>> tuple(round(v, 6) for v in feret_diameters(sq))
    (1.0, 3.162278)
    """
    from scipy.spatial import ConvexHull

    hull = xy[ConvexHull(xy).vertices]
    edges = np.roll(hull, -1, axis=0) - hull
    normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    proj = hull @ normals.T
    fmin = float((proj.max(axis=0) - proj.min(axis=0)).min())
    fmax = max(float(np.hypot(*(hull - q).T).max()) for q in hull)  # O(n) memory
    return fmin, fmax


def _outer_contour(patch: NDArray[np.float64], level: float) -> NDArray[np.float64] | None:
    from skimage.measure import find_contours

    best, best_area = None, 0.0
    for cont in find_contours(patch, level):
        if len(cont) < 8 or not np.allclose(cont[0], cont[-1]):
            continue
        area = polygon_moments(cont[:-1, ::-1])[0]
        if area > best_area:
            best, best_area = cont[:-1], area
    return best


def measure_cells(
    corrected: NDArray[np.float64],
    labels: NDArray[np.int64],
    saturated: NDArray[np.bool_] | None = None,
    *,
    margin_px: int = 10,
) -> list[CellShape]:
    """Measure every labelled cell on its sub-pixel edge.

    Parameters
    ----------
    corrected : ndarray, shape (rows, cols)
        Background-corrected image with cells bright (from :func:`segment`).
    labels : ndarray of int
        Cell labels (0 = background); a user's label image works too.
    saturated : ndarray of bool, optional
        Saturated pixels.
    margin_px : int
        Pixels around each cell searched for its edge and its surroundings' level.

    Notes
    -----
    Per cell, the surroundings level ``b`` is the median of the pixels within
    ``margin_px`` that belong to no cell, the cell level ``c`` the median of its
    pixels at least max(3, 2.5 σ) px inside its mask (σ: the edge blur, from a
    first pass); the edge is the iso-line ``(b + c) / 2`` of the image around
    the cell (other cells' pixels set to ``b``, so that a touching pair is cut
    along the watershed line), traced with marching squares.
    The area is the polygon's, so the diameter is not quantised to pixels.

    A Gaussian blur of width σ moves the half-level line of a disc of radius R
    inwards by ``σ² / (2 R)`` to first order (the blurred step is not symmetric
    on a curved edge), so the area-equivalent diameter is corrected to
    ``d + 2 σ² / d`` with the blur measured on the same edge; for σ = 3 px and
    a 30 px cell that is 0.6 px (2 %). The Feret widths and ellipse axes get the
    same shift (exact for a disc, first order for a near-round cell).
    """
    from scipy import ndimage as ndi
    from skimage.segmentation import expand_labels

    rows, cols = labels.shape
    grown = expand_labels(labels, margin_px)
    grad = np.hypot(*np.gradient(ndi.gaussian_filter(corrected, GRADIENT_SMOOTH_PX)))
    free = grown == 0
    global_bg = float(np.median(corrected[free])) if free.any() else float(corrected.min())
    shapes: list[CellShape] = []
    objects = ndi.find_objects(labels)
    for lab, sl in enumerate(objects, start=1):
        if sl is None:
            continue
        r0, r1 = max(sl[0].start - margin_px, 0), min(sl[0].stop + margin_px, rows)
        c0, c1 = max(sl[1].start - margin_px, 0), min(sl[1].stop + margin_px, cols)
        win = (slice(r0, r1), slice(c0, c1))
        own = labels[win] == lab
        patch = corrected[win]
        ring = grown[win] == 0
        bg = float(np.median(patch[ring])) if ring.sum() >= 20 else global_bg
        work = np.pad(np.where(grown[win] == lab, patch, bg), 1, constant_values=bg)
        depth, blur, fg, cont = 3, 0.0, bg, None
        for _ in range(2):  # the cell level from pixels >= 2.5 blur widths inside the edge
            inner = ndi.binary_erosion(own, iterations=depth)
            fg = float(np.median(patch[inner if inner.any() else own]))
            if fg <= bg:
                break
            cont = _outer_contour(work, 0.5 * (bg + fg))
            if cont is None:
                break
            cont = cont - 1.0 + np.array([r0, c0])
            slope = float(np.median(ndi.map_coordinates(grad, cont.T, order=1)))
            seen = (fg - bg) / (slope * math.sqrt(2 * math.pi)) if slope > 0 else math.inf
            blur = math.sqrt(max(seen**2 - GRADIENT_SMOOTH_PX**2, 0.0))
            new_depth = max(3, math.ceil(2.5 * blur)) if math.isfinite(blur) else depth
            if new_depth == depth:
                break
            depth = new_depth
        if cont is None or fg <= bg:
            continue
        xy = cont[:, ::-1]
        area, cx, cy, cov = polygon_moments(xy)
        evals, evecs = np.linalg.eigh(cov)
        fmin, fmax = feret_diameters(xy)
        touches = bool(
            sl[0].start == 0 or sl[1].start == 0 or sl[0].stop == rows or sl[1].stop == cols
        )
        near = ndi.binary_dilation(own, structure=np.ones((3, 3), bool)) & ~own
        neigh = tuple(int(v) for v in np.unique(labels[win][near]) if v not in (0, lab))
        sat = float(saturated[win][own].mean()) if saturated is not None else 0.0
        major = evecs[:, 1]
        d_raw = math.sqrt(4.0 * area / math.pi)
        shift = 2.0 * blur**2 / d_raw  # the blur's curvature shift, see Notes
        shapes.append(
            CellShape(
                label=lab,
                x_px=float(cx),
                y_px=float(cy),
                area_px2=float(area),
                diameter_px=d_raw + shift,
                feret_min_px=fmin + shift,
                feret_max_px=fmax + shift,
                ellipse_major_px=4.0 * math.sqrt(max(evals[1], 0.0)) + shift,
                ellipse_minor_px=4.0 * math.sqrt(max(evals[0], 0.0)) + shift,
                orientation=math.atan2(major[1], major[0]),
                blur_px=blur,
                contrast=fg - bg,
                touches_border=touches,
                neighbours=neigh,
                saturated_fraction=sat,
                contour=cont,
            )
        )
    return shapes
