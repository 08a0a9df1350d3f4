"""The diameter uncertainty from the edge: pixel size and blur."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

#: Fraction of the cell-background contrast by which the true boundary's grey level is
#: uncertain (a real cell edge is not an ideal blurred step: halo, membrane, texture).
LEVEL_UNCERTAINTY = 0.2

#: Edge shift per unit error in the threshold level, in blur widths: a Gaussian edge
#: has slope C / (σ √(2π)) at its half level, so a level error ΔC moves it by Δ σ √(2π).
KAPPA = LEVEL_UNCERTAINTY * math.sqrt(2.0 * math.pi)


def diameter_sigma_um(pixel_size_um: ArrayLike, blur_px: ArrayLike) -> NDArray[np.float64]:
    """Standard uncertainty of a measured diameter (µm).

    Parameters
    ----------
    pixel_size_um : array_like
        Pixel side (µm).
    blur_px : array_like
        Gaussian width of the cell's edge (px), as measured by :func:`measure_cells`.

    Returns
    -------
    ndarray
        ``sigma_d = sqrt(2) * p * sqrt(1/12 + (kappa * blur)^2)`` (µm).

    Notes
    -----
    A diameter is the distance between two opposite edges, each placed with an
    independent standard uncertainty ``sigma_e``, so ``sigma_d = sqrt(2) sigma_e``.
    Each edge carries the uniform quantisation of one pixel (variance ``p²/12``)
    and the shift from not knowing the boundary's grey level better than
    ``LEVEL_UNCERTAINTY`` = 20 % of the contrast: on a Gaussian edge of width σ
    that is ``kappa σ p`` with ``kappa = 0.2 sqrt(2π) = 0.50``. A sharp edge at
    0.1 µm per pixel gives 0.041 µm; a 2 px blur 0.148 µm. Noise is averaged
    over the perimeter and neglected. ``confiner identify`` applies the same
    ``sigma_d_um`` independently to D0 and Df.

    Examples
    --------
    >>> round(float(diameter_sigma_um(0.1, 0.0)), 4)
    0.0408
    >>> round(float(diameter_sigma_um(0.1, 2.0)), 4)
    0.1476
    """
    p = np.asarray(pixel_size_um, dtype=float)
    b = np.asarray(blur_px, dtype=float)
    return np.sqrt(2.0) * p * np.sqrt(1.0 / 12.0 + (KAPPA * b) ** 2)
