"""The comparison chart: E_cell per group, every cell, geometric mean and interval."""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from confiner.charts._charts import _save
from confiner.identify._compare import Comparison, compare_groups

_MARKERS = "osD^vP*Xph<>"


def _p_text(p: float) -> str:
    if not np.isfinite(p):
        return "p n/a"
    return "p < 0.001" if p < 1e-3 else f"p = {p:.3f}"


def plot_comparison(
    results: pd.DataFrame,
    path: str | os.PathLike[str],
    *,
    by: str = "group",
    replicate: str | None = None,
    reference: str | None = None,
    confidence: float = 0.95,
    comparison: Comparison | None = None,
) -> Path:
    """E_cell of every cell by group, with each group's geometric mean and interval.

    Parameters
    ----------
    results : pandas.DataFrame
        Identification results (``e_cell_pa`` in Pa, ``status``, the grouping
        column; optionally a replicate column, drawn as marker shapes).
    path : path
        Image file (.png, .svg or .pdf).
    by, replicate, reference, confidence
        As in :func:`confiner.identify.compare_groups`.
    comparison : Comparison, optional
        A comparison already computed from ``results`` (else computed here).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    cmp = comparison or compare_groups(
        results, by=by, replicate=replicate, reference=reference, confidence=confidence
    )
    rep_col = cmp.mixed.replicate if cmp.mixed is not None else None
    ok = results[results["status"].astype(str).str.split(":").str[0].str.strip() == "ok"]
    e_all = pd.to_numeric(ok["e_cell_pa"], errors="coerce")
    ok = ok[np.isfinite(e_all) & (e_all > 0)]
    names = [g.group for g in cmp.groups]
    fig, ax = plt.subplots(figsize=(max(4.5, 1.6 * len(names) + 2.5), 4.8))
    rng = np.random.default_rng(0)
    labels = ok[by].astype(str).str.strip()
    for i, summary in enumerate(cmp.groups):
        sub = ok[labels == summary.group]
        e = pd.to_numeric(sub["e_cell_pa"]).to_numpy(float)
        reps = sub[rep_col].astype(str).str.strip().to_numpy() if rep_col else np.full(len(e), "")
        x = i - 0.12 + 0.24 * (rng.random(len(e)) - 0.5)
        for k, rep in enumerate(sorted(set(reps))):
            m = reps == rep
            ax.plot(
                x[m],
                e[m],
                _MARKERS[k % len(_MARKERS)],
                ms=4,
                color=f"C{i % 10}",
                alpha=0.75,
                mec="none",
            )
        gm, lo, hi = (
            summary.geometric_mean_pa,
            summary.geometric_mean_low_pa,
            summary.geometric_mean_high_pa,
        )
        if np.isfinite(lo):
            ax.errorbar(
                [i + 0.22], [gm], yerr=[[gm - lo], [hi - gm]], fmt="D", color="k", ms=6, capsize=4
            )
        else:
            ax.plot([i + 0.22], [gm], "D", color="k", ms=6)
    ax.set_yscale("log")
    ax.set_xticks(
        range(len(names)),
        [
            f"{g.group}\n(n = {g.n}" + (f", {rep_col}s: {g.n_replicates}" if rep_col else "") + ")"
            for g in cmp.groups
        ],
    )
    ax.set_xlim(-0.6, len(names) - 0.4)
    ax.set_xlabel(cmp.by)
    ax.set_ylabel("E_cell (Pa)")
    level = f"{cmp.confidence:.0%}"
    lines = [f"dots: cells; diamond: geometric mean with {level} interval (t on ln E)"]
    for c in cmp.contrasts:
        text = (
            f"{c.group} / {c.reference}: x{c.ratio:.3g} [{c.ratio_low:.3g}, {c.ratio_high:.3g}], "
            f"Welch {_p_text(c.p_welch_holm if cmp.holm else c.p_welch)}"
        )
        mixed = next(
            (m for m in (cmp.mixed.contrasts if cmp.mixed else []) if m.group == c.group), None
        )
        if mixed is not None and cmp.mixed is not None and cmp.mixed.fitted:
            p = mixed.p_value_holm if cmp.holm else mixed.p_value
            text += f"; mixed model x{mixed.ratio:.3g}, {_p_text(p)}"
        lines.append(text)
    if cmp.holm:
        lines.append("p-values Holm-adjusted")
    lines.append(cmp.excluded_text())
    if rep_col:
        lines.append(f"marker shape: {rep_col} within a group")
    ax.set_title("\n".join(lines), fontsize=7.5, loc="left")
    ax.grid(True, axis="y", which="both", alpha=0.3)
    return _save(fig, path)
