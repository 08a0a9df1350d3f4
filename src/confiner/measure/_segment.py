"""Segmentation: background correction, threshold, watershed split of touching cells."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from confiner._errors import ConfigError

Polarity = Literal["auto", "bright", "dark"]
Threshold = Literal["otsu", "local"]


@dataclass(frozen=True)
class SegmentOptions:
    """How cells are told from the background.

    Attributes
    ----------
    polarity : {"auto", "bright", "dark"}
        Cells brighter (fluorescence, phase) or darker (bright field) than the
        background; ``"auto"`` takes the minority phase of an Otsu split as the cells.
    threshold : {"otsu", "local"}
        Global Otsu threshold on the corrected image, or a local (block) threshold.
    local_block_px : int
        Odd block size of the local threshold (px).
    background_degree : int
        Degree of the polynomial surface fitted to the background pixels and
        subtracted (uneven illumination); -1 turns the correction off.
    smooth_px : float
        Gaussian smoothing before thresholding (px); the measurement itself uses
        the unsmoothed image.
    min_diameter_px : float
        Objects with a smaller area-equivalent diameter are dropped (px).
    split_touching : bool
        Split touching cells by a watershed (markers from the distance transform).
    split_depth_px : float
        Two distance-transform maxima are separate cells when the saddle between
        them is at least this much lower (px; the watershed's h-maxima depth).
    """

    polarity: Polarity = "auto"
    threshold: Threshold = "otsu"
    local_block_px: int = 101
    background_degree: int = 2
    smooth_px: float = 1.0
    min_diameter_px: float = 8.0
    split_touching: bool = True
    split_depth_px: float = 2.0

    def __post_init__(self) -> None:
        if self.polarity not in ("auto", "bright", "dark"):
            raise ConfigError(f"polarity {self.polarity!r}: choose auto, bright or dark")
        if self.threshold not in ("otsu", "local"):
            raise ConfigError(f"threshold {self.threshold!r}: choose otsu or local")
        if self.local_block_px < 3 or self.local_block_px % 2 == 0:
            raise ConfigError(f"local_block_px {self.local_block_px}: must be odd and >= 3")
        if not -1 <= self.background_degree <= 4:
            raise ConfigError(f"background_degree {self.background_degree}: allowed -1..4")
        if not (self.smooth_px >= 0 and self.min_diameter_px > 0 and self.split_depth_px > 0):
            raise ConfigError(
                f"smooth_px {self.smooth_px}, min_diameter_px {self.min_diameter_px}, "
                f"split_depth_px {self.split_depth_px}: must be >= 0, > 0, > 0"
            )


@dataclass(frozen=True)
class Segmentation:
    """One frame's segmentation.

    Attributes
    ----------
    labels : ndarray of int, shape (rows, cols)
        0 = background, 1..n = cells.
    corrected : ndarray of float64
        Background-subtracted image with cells bright (sign flipped for dark cells).
    threshold : float
        Global threshold on ``corrected``.
    sign : int
        +1 bright cells, -1 dark cells.
    """

    labels: NDArray[np.int64]
    corrected: NDArray[np.float64]
    threshold: float
    sign: int


def _poly_background(
    image: NDArray[np.float64], exclude: NDArray[np.bool_], degree: int
) -> NDArray[np.float64]:
    """Least-squares polynomial surface through the pixels not in ``exclude``."""
    rows, cols = image.shape
    step = max(1, int(np.sqrt(rows * cols / 40000)))
    yy, xx = np.mgrid[0:rows:step, 0:cols:step]
    keep = ~exclude[::step, ::step]
    if keep.sum() < 10 * (degree + 1) ** 2:
        return np.full(
            image.shape, float(np.median(image[~exclude] if (~exclude).any() else image))
        )
    u, v = xx[keep] / cols - 0.5, yy[keep] / rows - 0.5
    powers = [(i, j) for i in range(degree + 1) for j in range(degree + 1 - i)]
    A = np.stack([u**i * v**j for i, j in powers], axis=1)
    coef, *_ = np.linalg.lstsq(A, image[::step, ::step][keep], rcond=None)
    U, V = np.meshgrid(np.arange(cols) / cols - 0.5, np.arange(rows) / rows - 0.5)
    return sum(
        (c * U**i * V**j for c, (i, j) in zip(coef, powers, strict=True)), np.zeros(image.shape)
    )


def _markers(dist: NDArray[np.float64], depth: float) -> NDArray[np.int64]:
    """One marker per distance-transform maximum that a saddle ``depth`` deep separates.

    The marker is the dome top (within ``depth`` of its maximum): h-maxima's own
    mask can cut one flat ridge into several markers. The grey reconstruction is
    done per connected object, on its bounding box (5x faster on a sparse field).
    """
    from scipy import ndimage as ndi
    from skimage.morphology import reconstruction

    comps, _ = ndi.label(dist > 0)
    markers = np.zeros(dist.shape, dtype=np.int64)
    count = 0
    for k, sl in enumerate(ndi.find_objects(comps), start=1):
        if sl is None:
            continue
        inside = comps[sl] == k
        d = np.where(inside, dist[sl], 0.0)
        residue = np.where(inside, d - reconstruction(d - depth, d), 0.0)
        tops, n_tops = ndi.label(residue > 1e-9)
        if not n_tops:
            continue
        height = np.asarray(ndi.maximum(residue, tops, np.arange(1, n_tops + 1)))
        keep = np.flatnonzero(height >= depth - 1e-9) + 1
        lut = np.zeros(n_tops + 1, dtype=np.int64)
        lut[keep] = count + np.arange(1, len(keep) + 1)
        count += len(keep)
        view = markers[sl]
        view[tops > 0] = np.maximum(view[tops > 0], lut[tops[tops > 0]])
    # Number the markers in raster order of their first pixel (cells then read
    # top to bottom, left to right, whatever the objects' order).
    values, first = np.unique(markers.ravel(), return_index=True)
    order = values[np.argsort(first)]
    order = order[order > 0]
    lut = np.zeros(count + 1, dtype=np.int64)
    lut[order] = np.arange(1, len(order) + 1)
    return lut[markers]


def segment(image: NDArray[np.float64], options: SegmentOptions | None = None) -> Segmentation:
    """Segment the cells of one grey-level frame.

    Parameters
    ----------
    image : ndarray, shape (rows, cols)
        Intensities (any units).
    options : SegmentOptions, optional

    Returns
    -------
    Segmentation
        Labels may be empty (no cell found); the caller reports that.

    Notes
    -----
    1. Otsu split of the smoothed image; the minority phase (or the given
       polarity) is the cells, flipped so that cells are bright.
    2. A polynomial surface (``background_degree``) is fitted to the pixels away
       from the cells and subtracted; steps 1-2 are done twice.
    3. Threshold (Otsu or local), holes filled, objects below
       ``min_diameter_px`` dropped.
    4. Touching cells: one marker per h-maximum of the distance transform
       (``split_depth_px``), then a watershed of the negated smoothed image, so
       that the split follows the intensity valley between the cells (for two
       tangent discs that is their tangent line; the distance transform's own
       split line was up to a pixel off and biased the left cell by +0.8 %).
    """
    from scipy import ndimage as ndi
    from skimage.filters import threshold_local, threshold_otsu
    from skimage.segmentation import watershed

    opts = options or SegmentOptions()
    work = np.asarray(image, dtype=np.float64)
    smooth = ndi.gaussian_filter(work, opts.smooth_px) if opts.smooth_px > 0 else work
    t0 = threshold_otsu(smooth)
    if opts.polarity == "auto":
        sign = 1 if (smooth > t0).mean() <= 0.5 else -1
    else:
        sign = 1 if opts.polarity == "bright" else -1
    corrected = sign * work
    smooth = sign * smooth
    mask = smooth > sign * t0
    for _ in range(2):
        if opts.background_degree >= 0:
            exclude = ndi.binary_dilation(mask, iterations=int(3 + 3 * opts.smooth_px))
            bg = _poly_background(smooth, exclude, opts.background_degree)
            corrected, smooth = sign * work - bg, smooth - bg
        thr = float(threshold_otsu(smooth))
        mask = smooth > thr
    if opts.threshold == "local":
        mask = smooth > threshold_local(smooth, opts.local_block_px, offset=0.0)
        mask &= smooth > 0.5 * thr  # the local threshold never picks flat background
    mask = ndi.binary_fill_holes(mask)
    comps, n = ndi.label(mask)
    if n:
        sizes = np.bincount(comps.ravel())
        small = sizes < np.pi * (opts.min_diameter_px / 2) ** 2
        small[0] = False
        mask &= ~small[comps]
    if opts.split_touching and mask.any():
        dist = ndi.distance_transform_edt(mask)
        markers = _markers(dist, opts.split_depth_px)
        labels = watershed(-smooth, markers, mask=mask)
    else:
        labels, _ = ndi.label(mask)
    # Keep numbering compact (a watershed basin without pixels leaves a gap).
    uniq = np.unique(labels)
    lut = np.zeros(int(labels.max()) + 1, dtype=np.int64)
    lut[uniq] = np.arange(len(uniq))
    return Segmentation(lut[labels], corrected, thr, sign)
