"""Pairing cells between two frames: global drift, then nearest centroids."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from confiner.measure._shape import CellShape


def phase_drift_px(before: NDArray[np.float64], after: NDArray[np.float64]) -> tuple[float, float]:
    """Global shift of ``after`` relative to ``before`` by phase cross-correlation (px, x, y).

    Examples
    --------
    >>> img = np.zeros((64, 64)); img[20:30, 10:25] = 1.0
    >>> tuple(round(v, 1) for v in phase_drift_px(img, np.roll(img, (3, -5), axis=(0, 1))))
    (-5.0, 3.0)
    """
    from skimage.registration import phase_cross_correlation

    shift, _, _ = phase_cross_correlation(before, after, upsample_factor=10)
    # skimage gives the shift that registers `after` onto `before`: the drift's opposite.
    return -float(shift[1]), -float(shift[0])


def _assign(
    p0: NDArray[np.float64], p1: NDArray[np.float64], gate: NDArray[np.float64]
) -> list[tuple[int, int]]:
    from scipy.optimize import linear_sum_assignment

    if len(p0) == 0 or len(p1) == 0:
        return []
    dist = np.linalg.norm(p0[:, None, :] - p1[None, :, :], axis=-1)
    big = 1e6 + dist.max()
    cost = np.where(dist <= gate[:, None], dist, big)
    rows, cols = linear_sum_assignment(cost)
    return [(int(i), int(j)) for i, j in zip(rows, cols, strict=True) if cost[i, j] < big]


def _pair_from(
    p0: NDArray[np.float64],
    p1: NDArray[np.float64],
    gate: NDArray[np.float64],
    drift: NDArray[np.float64],
) -> tuple[list[tuple[int, int]], NDArray[np.float64]]:
    """Assign from a drift estimate, refine the drift on the pairs, assign again."""
    pairs: list[tuple[int, int]] = []
    for _ in range(2):
        pairs = _assign(p0, p1 - drift, gate)
        if not pairs:
            break
        i, j = np.array(pairs).T
        drift = np.median(p1[j] - p0[i], axis=0)
    return pairs, drift


def pair_cells(
    before: Sequence[CellShape],
    after: Sequence[CellShape],
    drift_px: tuple[float, float] = (0.0, 0.0),
    *,
    max_offset: float = 0.5,
) -> tuple[list[tuple[int, int]], tuple[float, float]]:
    """Pair cells of two frames by nearest centroid after removing the drift.

    Parameters
    ----------
    before, after : sequence of CellShape
    drift_px : (float, float)
        First estimate of the global shift ``after - before`` (px; x, y), e.g. from
        :func:`phase_drift_px`.
    max_offset : float
        A pair's centroids, drift removed, are at most this many before-diameters apart.

    Returns
    -------
    pairs : list of (int, int)
        Indices into ``before`` and ``after`` (one-to-one, minimum total distance).
    drift_px : (float, float)
        The drift refined as the median displacement of the pairs.

    Notes
    -----
    The one-to-one assignment minimises the summed distances (Hungarian method).
    The drift is then re-estimated from the matched pairs and the assignment
    redone once, so a phase-correlation estimate biased by the cells' widening
    does not decide the pairs. This is done from ``drift_px`` and from no drift;
    the start that pairs more cells wins, on a tie the smaller drift (a cell
    that left the field must not pull the correlation onto another cell).
    """
    p0 = np.array([[c.x_px, c.y_px] for c in before]).reshape(-1, 2)
    p1 = np.array([[c.x_px, c.y_px] for c in after]).reshape(-1, 2)
    gate = max_offset * np.array([c.diameter_px for c in before])
    tries = [
        _pair_from(p0, p1, gate, start) for start in (np.asarray(drift_px, float), np.zeros(2))
    ]
    # Most pairs first, then the smaller drift.
    pairs, drift = min(tries, key=lambda t: (-len(t[0]), float(np.hypot(*t[1]))))
    return pairs, (float(drift[0]), float(drift[1]))


def pair_by_labels(
    before: Sequence[CellShape], after: Sequence[CellShape]
) -> list[tuple[int, int]]:
    """Pairs of cells that carry the same label in both frames (user label images)."""
    index = {c.label: j for j, c in enumerate(after)}
    return [(i, index[c.label]) for i, c in enumerate(before) if c.label in index]
