"""Synthetic micrographs with known cell sizes (tests, documentation, demos)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True)
class SyntheticCell:
    """One elliptical cell in pixel units.

    Attributes
    ----------
    x, y : float
        Centre (px; x = column, y = row, pixel centres at integers).
    a, b : float
        Semi-axes (px); ``a == b`` is a disc. The area-equivalent diameter is
        ``2 sqrt(a b)``.
    angle : float
        Orientation of the ``a`` axis (radians, from +x towards +y).
    """

    x: float
    y: float
    a: float
    b: float | None = None
    angle: float = 0.0

    @property
    def semi_minor(self) -> float:
        """The second semi-axis (px); equal to ``a`` for a disc."""
        return self.a if self.b is None else self.b

    @property
    def diameter_px(self) -> float:
        """Area-equivalent diameter ``2 sqrt(a b)`` (px)."""
        return 2.0 * float(np.sqrt(self.a * self.semi_minor))

    def shifted(self, dx: float, dy: float, scale: float = 1.0) -> SyntheticCell:
        """The same cell moved by ``(dx, dy)`` px and widened by ``scale``."""
        return SyntheticCell(
            self.x + dx, self.y + dy, self.a * scale, self.semi_minor * scale, self.angle
        )


def _coverage(cell: SyntheticCell, shape: tuple[int, int], sub: int) -> tuple:
    """Fraction of each pixel inside the ellipse (``sub x sub`` sub-samples per pixel)."""
    r = max(cell.a, cell.semi_minor) + 1.0
    r0, r1 = max(int(np.floor(cell.y - r)), 0), min(int(np.ceil(cell.y + r)) + 1, shape[0])
    c0, c1 = max(int(np.floor(cell.x - r)), 0), min(int(np.ceil(cell.x + r)) + 1, shape[1])
    offs = (np.arange(sub) + 0.5) / sub - 0.5
    yy = (np.arange(r0, r1)[:, None] + offs[None, :]).ravel()
    xx = (np.arange(c0, c1)[:, None] + offs[None, :]).ravel()
    dx = xx[None, :] - cell.x
    dy = yy[:, None] - cell.y
    ca, sa = np.cos(cell.angle), np.sin(cell.angle)
    u = (dx * ca + dy * sa) / cell.a
    v = (-dx * sa + dy * ca) / cell.semi_minor
    inside = (u * u + v * v <= 1.0).astype(float)
    frac = inside.reshape(r1 - r0, sub, c1 - c0, sub).mean(axis=(1, 3))
    return (slice(r0, r1), slice(c0, c1)), frac


def synthetic_image(
    cells: Sequence[SyntheticCell],
    shape: tuple[int, int] = (256, 256),
    *,
    background: float = 0.2,
    cell_level: float = 0.8,
    blur_px: float = 1.5,
    noise: float = 0.0,
    illumination: float = 0.0,
    seed: int = 0,
    subsamples: int = 8,
) -> NDArray[np.float64]:
    """A grey-level micrograph of uniform bright cells on a dark background.

    Parameters
    ----------
    cells : sequence of SyntheticCell
        The cells (px); overlapping cells are merged (coverage capped at 1).
    shape : (int, int)
        Image rows and columns (px).
    background, cell_level : float
        Grey levels outside and inside the cells (arbitrary units).
    blur_px : float
        Standard deviation of the Gaussian point-spread function (px).
    noise : float
        Standard deviation of additive Gaussian noise (same units as the levels).
    illumination : float
        Uneven illumination: the whole image (background and cells) is multiplied
        by ``1 + illumination * (x / W - 0.5)``, a linear ramp from left to right.
    seed : int
        Seed of the noise.
    subsamples : int
        Sub-samples per pixel side for the anti-aliased edges.

    Returns
    -------
    ndarray of float64, shape ``shape``

    Notes
    -----
    Blurring conserves the integral, so without noise and illumination
    ``sum((image - background) / (cell_level - background))`` is the cells'
    total area in px² (up to the blur that leaves the image).
    """
    from scipy.ndimage import gaussian_filter

    cover = np.zeros(shape)
    for cell in cells:
        window, frac = _coverage(cell, shape, subsamples)
        cover[window] = np.maximum(cover[window], frac)
    image = background + (cell_level - background) * cover
    if blur_px > 0:
        image = gaussian_filter(image, blur_px, mode="nearest")
    if illumination:
        ramp = 1.0 + illumination * (np.arange(shape[1]) / shape[1] - 0.5)
        image = image * ramp[None, :]
    if noise > 0:
        image = image + np.random.default_rng(seed).normal(0.0, noise, shape)
    return image
