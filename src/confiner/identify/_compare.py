"""Comparing conditions: E_cell of groups of cells against a reference group.

Cell moduli are log-normal to a good approximation (a cell population spans a
factor of several, never goes negative, and scatters symmetrically in log
space), so every statistic is computed on y = ln E_cell:

- per group: n, the geometric mean exp(mean y) with its t interval, the median
  and the log-SD (standard deviation of y);
- per group against the reference: the ratio of geometric means
  exp(mean y_g - mean y_ref) with a Welch interval (unequal variances,
  Welch-Satterthwaite degrees of freedom), the Welch t-test p-value on y,
  Hedges' g on y (standardised mean difference, small-sample corrected) with a
  normal-approximation interval, and the Mann-Whitney U test as a
  distribution-free companion; Holm's step-down correction when more than one
  group is compared with the reference;
- where cells come from replicates (``dish`` or ``experiment``), a linear mixed
  model ln E ~ group + (1 | replicate) (statsmodels ``MixedLM``, REML): cells of
  one dish share a dish effect, so they are not independent, and the model's
  fixed effect is the ratio of conditions with the dish-to-dish scatter in its
  error bar.

Replicates are nested in groups: a replicate is the pair (group, replicate
label), so dishes labelled 1, 2, 3 in each condition are six dishes. (An
experiment day that held both conditions is treated as two replicates, which
is valid and only slightly conservative.)
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from scipy import special, stats

from confiner._errors import MeasurementTableError
from confiner._order import natural_order

REPLICATE_COLUMNS = ("dish", "experiment")
"""Columns recognised as replicates, in order of preference."""


@dataclass(frozen=True)
class GroupSummary:
    """E_cell of one group (cells with status ``ok``).

    Attributes
    ----------
    group : str
    n : int
        Cells.
    geometric_mean_pa, geometric_mean_low_pa, geometric_mean_high_pa : float
        exp(mean ln E) and its t interval (Pa); NaN interval for n < 2.
    median_pa : float
        Median E_cell (Pa).
    log_sd : float
        Standard deviation of ln E (dimensionless; 0.3 is a spread of about
        x/÷ 1.35 per SD).
    n_replicates : int
        Distinct replicates (0 without a replicate column).
    """

    group: str
    n: int
    geometric_mean_pa: float
    geometric_mean_low_pa: float
    geometric_mean_high_pa: float
    median_pa: float
    log_sd: float
    n_replicates: int = 0


@dataclass(frozen=True)
class GroupContrast:
    """One group against the reference, on ln E.

    Attributes
    ----------
    group, reference : str
    ratio, ratio_low, ratio_high : float
        Ratio of geometric means (group / reference) and its Welch interval.
    welch_df : float
        Welch-Satterthwaite degrees of freedom.
    p_welch, p_welch_holm : float
        Two-sided Welch t-test on ln E, raw and Holm-adjusted (equal to the raw
        value when only one group is compared).
    hedges_g, hedges_g_low, hedges_g_high : float
        Standardised mean difference of ln E (pooled SD, small-sample factor
        J) and its normal-approximation interval.
    p_mann_whitney, p_mann_whitney_holm : float
        Two-sided Mann-Whitney U test (on E or ln E alike: it uses ranks).
    """

    group: str
    reference: str
    ratio: float
    ratio_low: float
    ratio_high: float
    welch_df: float
    p_welch: float
    p_welch_holm: float
    hedges_g: float
    hedges_g_low: float
    hedges_g_high: float
    p_mann_whitney: float
    p_mann_whitney_holm: float


@dataclass(frozen=True)
class MixedContrast:
    """Fixed effect of one group against the reference in the mixed model."""

    group: str
    reference: str
    ratio: float
    ratio_low: float
    ratio_high: float
    p_value: float
    p_value_holm: float


@dataclass(frozen=True)
class MixedModelResult:
    """ln E ~ group + (1 | replicate), or why it was not fitted.

    Attributes
    ----------
    replicate : str
        The replicate column.
    fitted : bool
        False when the model was not fitted (``note`` says why); ``contrasts``
        are then empty, or hold the fallback's numbers (``method`` says which).
    method : str
        ``"MixedLM (REML), random intercept per replicate"`` or the fallback:
        ``"Welch t-test on replicate means of ln E"``.
    contrasts : list of MixedContrast
    replicate_sd, residual_sd : float
        SD of the replicate effect and of cells within a replicate (ln E).
    df : float
        Degrees of freedom of the t intervals and p-values (replicates minus
        groups: the replicates, not the cells, carry the group effect).
    note : str
        Boundary fit, convergence problem, fallback, or what to install.
    """

    replicate: str
    fitted: bool
    method: str
    contrasts: list[MixedContrast] = field(default_factory=list)
    replicate_sd: float = math.nan
    residual_sd: float = math.nan
    df: float = math.nan
    note: str = ""


@dataclass(frozen=True)
class Comparison:
    """Outcome of :func:`compare_groups`.

    Attributes
    ----------
    by : str
        Grouping column.
    reference : str
        The reference group.
    confidence : float
        Level of every interval.
    groups : list of GroupSummary
        In natural order.
    contrasts : list of GroupContrast
        Every other group against the reference.
    holm : bool
        Whether Holm's correction applies (more than one contrast).
    mixed : MixedModelResult or None
        None when there is no replicate column.
    n_used : int
        Cells used.
    excluded : dict of str to int
        Cells left out, by reason (their status, or a missing modulus or group).
    """

    by: str
    reference: str
    confidence: float
    groups: list[GroupSummary]
    contrasts: list[GroupContrast]
    holm: bool
    mixed: MixedModelResult | None
    n_used: int
    excluded: dict[str, int]

    @property
    def n_excluded(self) -> int:
        """Cells left out in total."""
        return sum(self.excluded.values())

    def excluded_text(self) -> str:
        """One line: how many cells were left out and why."""
        if not self.excluded:
            return "no cell excluded"
        parts = ", ".join(f"{v} {k}" for k, v in sorted(self.excluded.items()))
        return f"{self.n_excluded} cell(s) excluded: {parts}"

    def to_dict(self) -> dict[str, Any]:
        """Plain data (JSON-ready after NaN cleaning)."""
        out = asdict(self)
        out["n_excluded"] = self.n_excluded
        return out


def holm(p_values: Sequence[float]) -> np.ndarray:
    """Holm's step-down adjusted p-values (family-wise error control).

    Examples
    --------
    >>> holm([0.01, 0.04, 0.03]).round(3).tolist()
    [0.03, 0.06, 0.06]
    """
    p = np.asarray(p_values, dtype=float)
    out = np.full(p.shape, np.nan)
    finite = np.flatnonzero(np.isfinite(p))
    if not len(finite):
        return out
    order = finite[np.argsort(p[finite], kind="stable")]
    m = len(order)
    adjusted = np.maximum.accumulate((m - np.arange(m)) * p[order])
    out[order] = np.minimum(adjusted, 1.0)
    return out


def welch_ratio(
    y: np.ndarray, y_ref: np.ndarray, confidence: float = 0.95
) -> tuple[float, float, float, float, float]:
    """Welch comparison of two samples of ln E.

    Returns
    -------
    ratio, low, high, df, p : float
        exp(mean y - mean y_ref), its interval, the Welch-Satterthwaite degrees
        of freedom and the two-sided p-value.
    """
    n1, n2 = len(y), len(y_ref)
    nan = math.nan
    if n1 < 2 or n2 < 2:
        return nan, nan, nan, nan, nan
    v1, v2 = float(np.var(y, ddof=1)) / n1, float(np.var(y_ref, ddof=1)) / n2
    diff = float(np.mean(y) - np.mean(y_ref))
    se = math.sqrt(v1 + v2)
    if se == 0.0:
        return math.exp(diff), nan, nan, nan, nan
    df = (v1 + v2) ** 2 / (v1**2 / (n1 - 1) + v2**2 / (n2 - 1))
    t_crit = float(stats.t.ppf(0.5 + 0.5 * confidence, df))
    p = float(2.0 * stats.t.sf(abs(diff) / se, df))
    return math.exp(diff), math.exp(diff - t_crit * se), math.exp(diff + t_crit * se), df, p


def hedges_g(
    y: np.ndarray, y_ref: np.ndarray, confidence: float = 0.95
) -> tuple[float, float, float]:
    """Hedges' g of ``y`` against ``y_ref`` with its interval.

    g = J (mean y - mean y_ref) / s_pooled with the exact small-sample factor
    J = Gamma(m/2) / (sqrt(m/2) Gamma((m-1)/2)), m = n1 + n2 - 2, and the
    standard error sqrt((n1+n2)/(n1 n2) + g^2 / (2 (n1+n2))) (Hedges & Olkin
    1985) for a normal-approximation interval.
    """
    n1, n2 = len(y), len(y_ref)
    nan = math.nan
    m = n1 + n2 - 2
    if n1 < 2 or n2 < 2:
        return nan, nan, nan
    pooled = math.sqrt(
        ((n1 - 1) * float(np.var(y, ddof=1)) + (n2 - 1) * float(np.var(y_ref, ddof=1))) / m
    )
    if pooled == 0.0:
        return nan, nan, nan
    j = math.exp(special.gammaln(m / 2) - special.gammaln((m - 1) / 2)) / math.sqrt(m / 2)
    g = j * float(np.mean(y) - np.mean(y_ref)) / pooled
    se = math.sqrt((n1 + n2) / (n1 * n2) + g**2 / (2.0 * (n1 + n2)))
    z = float(stats.norm.ppf(0.5 + 0.5 * confidence))
    return g, g - z * se, g + z * se


def _summary(name: str, y: np.ndarray, confidence: float, n_rep: int) -> GroupSummary:
    n = len(y)
    nan = math.nan
    mean = float(np.mean(y))
    if n < 2:
        return GroupSummary(name, n, math.exp(mean), nan, nan, math.exp(mean), nan, n_rep)
    sd = float(np.std(y, ddof=1))
    half = float(stats.t.ppf(0.5 + 0.5 * confidence, n - 1)) * sd / math.sqrt(n)
    return GroupSummary(
        name,
        n,
        math.exp(mean),
        math.exp(mean - half),
        math.exp(mean + half),
        float(np.median(np.exp(y))),
        sd,
        n_rep,
    )


def _usable(
    results: pd.DataFrame, by: str, replicate: str | None
) -> tuple[pd.DataFrame, dict[str, int]]:
    """The ``ok`` cells with a positive modulus and a group; reasons for the others."""
    status = (
        results["status"].astype(str).str.split(":").str[0].str.strip()
        if "status" in results.columns
        else pd.Series("ok", index=results.index)
    )
    e = pd.to_numeric(results["e_cell_pa"], errors="coerce")
    label = results[by]
    no_group = label.isna() | (label.astype(str).str.strip() == "")
    reason = pd.Series("", index=results.index, dtype=object)
    reason[status != "ok"] = status[status != "ok"]
    rest = reason == ""
    reason[rest & ~(np.isfinite(e) & (e > 0))] = "ok but no positive e_cell_pa"
    reason[(reason == "") & no_group] = f"no {by}"
    if replicate is not None:
        rep = results[replicate]
        no_rep = rep.isna() | (rep.astype(str).str.strip() == "")
        reason[(reason == "") & no_rep] = f"no {replicate}"
    excluded = {str(k): int(v) for k, v in reason[reason != ""].value_counts().items()}
    keep = results[reason == ""]
    frame = pd.DataFrame(
        {
            "group": keep[by].astype(str).str.strip().to_numpy(),
            "y": np.log(pd.to_numeric(keep["e_cell_pa"]).to_numpy(dtype=float)),
        }
    )
    if replicate is not None:
        frame["replicate"] = keep[replicate].astype(str).str.strip().to_numpy()
    return frame, excluded


def compare_groups(
    results: pd.DataFrame,
    by: str = "group",
    replicate: str | None = None,
    reference: str | None = None,
    confidence: float = 0.95,
) -> Comparison:
    """Compare E_cell between groups of cells (see the module docstring for the methods).

    Parameters
    ----------
    results : pandas.DataFrame
        Identification results: ``e_cell_pa`` (Pa), ``status`` and the
        grouping column. Only cells with status ``ok`` are used; the others
        are counted in :attr:`Comparison.excluded` by reason.
    by : str
        Grouping column (default ``group``).
    replicate : str, optional
        Replicate column; default: ``dish`` or else ``experiment`` when the
        frame has one. The mixed model is fitted when every group has at
        least two replicates.
    reference : str, optional
        The group the others are compared with; default: the first group in
        natural order (``"gel 5"`` before ``"gel 15"``).
    confidence : float
        Level of every interval, in (0, 1).

    Returns
    -------
    Comparison

    Raises
    ------
    MeasurementTableError
        A named column is missing, the reference is not a group, or fewer than
        one usable cell remain.

    Examples
    --------
    >>> import pandas as pd
    >>> frame = pd.DataFrame({"group": ["a"] * 3 + ["b"] * 3, "status": "ok",
    ...                       "e_cell_pa": [100.0, 120, 90, 200, 260, 180]})
    >>> cmp = compare_groups(frame)
    >>> cmp.reference, round(cmp.contrasts[0].ratio, 3)
    ('a', 2.054)
    """
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1) (e.g. 0.95), got {confidence!r}")
    for name in ("e_cell_pa", by):
        if name not in results.columns:
            raise MeasurementTableError(
                f"column {name!r} is not in the results; they have "
                f"{', '.join(map(repr, results.columns))} (choose the grouping column with --by)"
            )
    if replicate is None:
        replicate = next((c for c in REPLICATE_COLUMNS if c in results.columns), None)
    elif replicate not in results.columns:
        raise MeasurementTableError(
            f"replicate column {replicate!r} is not in the results; they have "
            f"{', '.join(map(repr, results.columns))}"
        )
    frame, excluded = _usable(results, by, replicate)
    if frame.empty:
        raise MeasurementTableError(
            f"no cell can be compared: {sum(excluded.values())} row(s), none with status ok, "
            f"a positive e_cell_pa and a {by}"
        )
    names = natural_order(frame["group"])
    if reference is None:
        reference = names[0]
    elif str(reference) not in names:
        raise MeasurementTableError(
            f"reference {reference!r} is not a {by}; the groups are {', '.join(names)}"
        )
    reference = str(reference)
    samples = {g: frame.loc[frame["group"] == g, "y"].to_numpy() for g in names}
    reps = {
        g: (frame.loc[frame["group"] == g, "replicate"].nunique() if replicate else 0)
        for g in names
    }
    groups = [_summary(g, samples[g], confidence, reps[g]) for g in names]
    others = [g for g in names if g != reference]
    raw: list[tuple[str, tuple[float, ...], tuple[float, ...], float]] = []
    for g in others:
        welch = welch_ratio(samples[g], samples[reference], confidence)
        effect = hedges_g(samples[g], samples[reference], confidence)
        p_mw = (
            float(stats.mannwhitneyu(samples[g], samples[reference]).pvalue)
            if len(samples[g]) and len(samples[reference])
            else math.nan
        )
        raw.append((g, welch, effect, p_mw))
    use_holm = len(others) > 1
    p_w = [r[1][4] for r in raw]
    p_m = [r[3] for r in raw]
    p_w_adj = holm(p_w) if use_holm else np.asarray(p_w, dtype=float)
    p_m_adj = holm(p_m) if use_holm else np.asarray(p_m, dtype=float)
    contrasts = [
        GroupContrast(
            group=g,
            reference=reference,
            ratio=w[0],
            ratio_low=w[1],
            ratio_high=w[2],
            welch_df=w[3],
            p_welch=w[4],
            p_welch_holm=float(p_w_adj[i]),
            hedges_g=e[0],
            hedges_g_low=e[1],
            hedges_g_high=e[2],
            p_mann_whitney=pm,
            p_mann_whitney_holm=float(p_m_adj[i]),
        )
        for i, (g, w, e, pm) in enumerate(raw)
    ]
    mixed = None
    if replicate is not None:
        mixed = _mixed(frame, replicate, names, reference, reps, confidence, use_holm)
    return Comparison(
        by=by,
        reference=reference,
        confidence=confidence,
        groups=groups,
        contrasts=contrasts,
        holm=use_holm,
        mixed=mixed,
        n_used=len(frame),
        excluded=excluded,
    )


_MIXED_METHOD = "MixedLM (REML), random intercept per replicate"
_FALLBACK_METHOD = "Welch t-test on replicate means of ln E"


def _mixed(
    frame: pd.DataFrame,
    replicate: str,
    names: list[str],
    reference: str,
    reps: dict[str, int],
    confidence: float,
    use_holm: bool,
) -> MixedModelResult:
    few = [g for g in names if reps[g] < 2]
    if few or len(names) < 2:
        why = f"group(s) {', '.join(few)} have fewer than 2 replicates" if few else "only one group"
        return MixedModelResult(replicate, False, "", note=f"mixed model not fitted: {why}")
    others = [g for g in names if g != reference]
    cluster = frame["group"] + "\x1f" + frame["replicate"]
    n_clusters = int(cluster.nunique())
    df = float(n_clusters - len(names))
    try:
        from statsmodels.regression.mixed_linear_model import MixedLM
        from statsmodels.tools.sm_exceptions import ConvergenceWarning
    except ImportError:
        return MixedModelResult(
            replicate,
            False,
            "",
            note="mixed model not fitted: it needs statsmodels "
            "(pip install 'confiner[stats]' or pip install statsmodels)",
        )
    exog = np.column_stack(
        [np.ones(len(frame))] + [(frame["group"] == g).to_numpy(float) for g in others]
    )
    notes: list[str] = []
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            fit = MixedLM(frame["y"].to_numpy(), exog, groups=cluster.to_numpy()).fit(reml=True)
            params = np.asarray(fit.fe_params, dtype=float)
            cov = np.asarray(fit.cov_params(), dtype=float)[: len(params), : len(params)]
            rep_var = float(np.asarray(fit.cov_re, dtype=float).ravel()[0])
            resid_var = float(fit.scale)
        converged = bool(getattr(fit, "converged", True))
        messages = [str(w.message) for w in caught if issubclass(w.category, ConvergenceWarning)]
        if not converged or not np.all(np.isfinite(params)) or not np.all(np.isfinite(cov)):
            raise np.linalg.LinAlgError("; ".join(messages) or "the optimiser did not converge")
        # A replicate SD under 0.1 % of the cell SD is zero to the optimiser's precision.
        if rep_var <= 1e-6 * max(resid_var, 1e-300):
            notes.append(
                "boundary fit: the replicate variance is estimated at 0 (no dish-to-dish "
                "scatter beyond the cell scatter), so the model equals a test ignoring replicates"
            )
        elif messages:
            notes.append("statsmodels warned: " + "; ".join(sorted(set(messages))))
    except (np.linalg.LinAlgError, ValueError) as exc:
        return _replicate_means(frame, replicate, others, reference, confidence, use_holm, exc)
    t_crit = float(stats.t.ppf(0.5 + 0.5 * confidence, df))
    rows = []
    for k, g in enumerate(others, start=1):
        b, se = float(params[k]), math.sqrt(float(cov[k, k]))
        p = float(2.0 * stats.t.sf(abs(b) / se, df)) if se > 0 else math.nan
        rows.append((g, b, se, p))
    p_adj = holm([r[3] for r in rows]) if use_holm else np.array([r[3] for r in rows])
    contrasts = [
        MixedContrast(
            g,
            reference,
            math.exp(b),
            math.exp(b - t_crit * se),
            math.exp(b + t_crit * se),
            p,
            float(p_adj[i]),
        )
        for i, (g, b, se, p) in enumerate(rows)
    ]
    return MixedModelResult(
        replicate,
        True,
        _MIXED_METHOD,
        contrasts,
        math.sqrt(max(rep_var, 0.0)),
        math.sqrt(resid_var),
        df,
        "; ".join(notes),
    )


def _replicate_means(
    frame: pd.DataFrame,
    replicate: str,
    others: list[str],
    reference: str,
    confidence: float,
    use_holm: bool,
    exc: Exception,
) -> MixedModelResult:
    """Fallback when MixedLM fails: one mean of ln E per replicate, Welch between groups."""
    means = frame.groupby(["group", "replicate"])["y"].mean().reset_index()
    ref = means.loc[means["group"] == reference, "y"].to_numpy()
    rows = [
        welch_ratio(means.loc[means["group"] == g, "y"].to_numpy(), ref, confidence) for g in others
    ]
    p = [r[4] for r in rows]
    p_adj = holm(p) if use_holm else np.asarray(p, dtype=float)
    contrasts = [
        MixedContrast(g, reference, r[0], r[1], r[2], r[4], float(p_adj[i]))
        for i, (g, r) in enumerate(zip(others, rows, strict=True))
    ]
    return MixedModelResult(
        replicate,
        False,
        _FALLBACK_METHOD,
        contrasts,
        note=f"the mixed model could not be fitted ({exc}); fell back to a Welch t-test on "
        "the replicate means of ln E",
    )
