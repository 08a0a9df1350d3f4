"""Mechano-adaptation check (seed section 4.1): does one E_cell explain every gel?

If cells do not adapt to their substrate, the moduli identified on gels of
different stiffness scatter around one value. A trend of ln E_cell with
ln E_gel means the cells stiffen (slope > 0) or soften (slope < 0) with the gel,
or that the model misses something that scales with the gel. Cell-to-cell
scatter dominates the measurement error, so ordinary least squares in log
space is used and its residual scatter sets the error bars.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats


@dataclass
class AdaptationReport:
    """Outcome of :func:`adaptation_check` for one group of cells.

    Attributes
    ----------
    group : str
        Group name (``"all"`` without a group column).
    n_cells, n_gels : int
        Cells with status ``ok`` and distinct gel moduli among them.
    e_cell_pa, e_cell_low_pa, e_cell_high_pa : float
        Best single modulus (geometric mean) and its 95 % interval.
    exponent, exponent_low, exponent_high : float
        b in E_cell ~ E_gel^b and its 95 % interval (0: no adaptation).
    p_trend : float
        Two-sided p-value of b != 0.
    p_anova : float
        One-way ANOVA of ln E_cell between gels (any gel dependence, not only a trend).
    verdict : str
        ``stiffens with gel``, ``softens with gel``, ``consistent with one E_cell``
        or why no test was possible.
    """

    group: str
    n_cells: int
    n_gels: int
    e_cell_pa: float
    e_cell_low_pa: float
    e_cell_high_pa: float
    exponent: float
    exponent_low: float
    exponent_high: float
    p_trend: float
    p_anova: float
    verdict: str

    def to_dict(self) -> dict[str, Any]:
        """Plain data."""
        return asdict(self)


def _one_group(name: str, e_cell: np.ndarray, e_gel: np.ndarray, alpha: float) -> AdaptationReport:
    y, x = np.log(e_cell), np.log(e_gel)
    n, gels = len(y), np.unique(e_gel)
    nan = float("nan")
    if n < 2:
        return AdaptationReport(name, n, len(gels), *(nan,) * 8, "too few cells (need >= 2)")
    mean, sem = float(y.mean()), float(y.std(ddof=1) / np.sqrt(n))
    t_mean = float(stats.t.ppf(1 - alpha / 2, n - 1))
    e_best = (
        float(np.exp(mean)),
        float(np.exp(mean - t_mean * sem)),
        float(np.exp(mean + t_mean * sem)),
    )
    if len(gels) < 2 or n < 3:
        reason = "one gel only: no trend test" if len(gels) < 2 else "too few cells for a trend"
        return AdaptationReport(name, n, len(gels), *e_best, nan, nan, nan, nan, nan, reason)
    fit = stats.linregress(x, y)
    t_b = float(stats.t.ppf(1 - alpha / 2, n - 2))
    b, se = float(fit.slope), float(fit.stderr)
    samples = [y[e_gel == g] for g in gels]
    p_anova = float(stats.f_oneway(*samples).pvalue) if all(len(s) >= 2 for s in samples) else nan
    p = float(fit.pvalue)
    if p < alpha:
        verdict = "stiffens with gel" if b > 0 else "softens with gel"
    else:
        verdict = "consistent with one E_cell"
    return AdaptationReport(
        name, n, len(gels), *e_best, b, b - t_b * se, b + t_b * se, p, p_anova, verdict
    )


def adaptation_check(
    results: pd.DataFrame, *, by: str | None = "group", alpha: float = 0.05
) -> list[AdaptationReport]:
    """Test, per group, whether one E_cell explains the cells on every gel.

    Parameters
    ----------
    results : pandas.DataFrame
        Output of batch identification (``e_cell_pa``, ``e_gel_kpa``, ``status``).
    by : str or None
        Grouping column (ignored if absent; ``None``: all cells together).
    alpha : float
        Significance level (and 1 - confidence of the intervals).

    Returns
    -------
    list of AdaptationReport
    """
    ok = results[results["status"].astype(str) == "ok"]
    e_cell = pd.to_numeric(ok["e_cell_pa"], errors="coerce").to_numpy(dtype=float)
    e_gel = pd.to_numeric(ok["e_gel_kpa"], errors="coerce").to_numpy(dtype=float)
    keep = np.isfinite(e_cell) & np.isfinite(e_gel) & (e_cell > 0) & (e_gel > 0)
    if by is not None and by in ok.columns:
        labels = ok[by].astype(str).to_numpy()
        names = sorted(set(labels[keep]))
        return [
            _one_group(g, e_cell[keep & (labels == g)], e_gel[keep & (labels == g)], alpha)
            for g in names
        ]
    return [_one_group("all", e_cell[keep], e_gel[keep], alpha)]
