"""Grids of modulus ratios for master curves."""

from __future__ import annotations

import numpy as np

STIFFEST_RATIO = 100.0
SOFTEST_RATIO = 0.01


def log_ratio_grid(
    high: float = STIFFEST_RATIO, low: float = SOFTEST_RATIO, per_decade: int = 6
) -> np.ndarray:
    """Modulus ratios E_cell/E_gel from ``high`` down to ``low``, evenly spaced in log10.

    Parameters
    ----------
    high, low : float
        End points (both included), ``high > low > 0``.
    per_decade : int
        Points per decade.

    Returns
    -------
    numpy.ndarray
        Descending ratios 10^(k/per_decade) inside [low, high], rounded to 6
        significant digits so that file round trips and checkpoint keys are exact.

    Examples
    --------
    >>> log_ratio_grid(10.0, 0.1, per_decade=2).tolist()
    [10.0, 3.16228, 1.0, 0.316228, 0.1]
    """
    if not (high > low > 0):
        raise ValueError(f"need high > low > 0, got high={high!r}, low={low!r}")
    if per_decade < 1:
        raise ValueError(f"per_decade must be >= 1, got {per_decade!r}")
    # Anchored on decades (10^(k/per_decade)), so grids of different spans share points
    # and checkpoints of a wider build reuse a narrower one's solves.
    eps = 1e-9
    k_high = int(np.floor(np.log10(high) * per_decade + eps))
    k_low = int(np.ceil(np.log10(low) * per_decade - eps))
    ks = np.arange(k_high, k_low - 1, -1)
    return np.array([float(f"{10.0 ** (k / per_decade):.6g}") for k in ks])
