"""Charts drawn from a master curve (units at the edge: Pa, kPa, µm).

Format from the file name: PNG, SVG or PDF.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from confiner.curves import CurveInterpolant, MasterCurve

DEFAULT_GELS_KPA = (1.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0)
"""The seed's gels (figure 11)."""


def _save(fig: plt.Figure, path: str | os.PathLike[str]) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return path


def _label(curve: MasterCurve) -> str:
    return str(curve.metadata.get("label", curve.table_id))


def _dense(interp: CurveInterpolant, n: int = 300) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = interp.log_ratio_range
    ratio = np.logspace(lo, hi, n)
    return ratio, interp.lambda_d(ratio)


def plot_curve(curve: MasterCurve, path: str | os.PathLike[str]) -> Path:
    """The master curve: computed points and the monotone interpolant."""
    interp = CurveInterpolant(curve)
    ratio, lam = _dense(interp)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx(ratio, lam, "-", color="C0", label="PCHIP interpolant")
    ok = curve.converged
    ax.semilogx(curve.ratio[ok], curve.lambda_d[ok], "o", color="C0", ms=4, label="FE solves")
    if (~ok).any():
        for r in curve.ratio[~ok]:
            ax.axvline(r, color="C3", lw=0.8, ls=":")
    ax.set_xlabel("E_cell / E_gel")
    ax.set_ylabel("lambda_d = Df / D0")
    ax.set_title(_label(curve), fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    return _save(fig, path)


def plot_abacus(
    curve: MasterCurve,
    path: str | os.PathLike[str],
    *,
    gels_kpa: Sequence[float] = DEFAULT_GELS_KPA,
    cells: pd.DataFrame | None = None,
) -> Path:
    """The seed's figure 11: lambda_d against E_cell (Pa), one line per gel.

    ``cells`` (batch-identification output) are overlaid, coloured by their gel,
    with their intervals.
    """
    interp = CurveInterpolant(curve)
    ratio, lam = _dense(interp)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    cmap = plt.get_cmap("viridis")
    gels = list(gels_kpa)
    for i, gel in enumerate(gels):
        color = cmap(i / max(len(gels) - 1, 1))
        ax.semilogx(ratio * gel * 1e3, lam, color=color, label=f"E_gel {gel:g} kPa")
    if cells is not None and len(cells):
        ok = cells[cells["status"].astype(str) == "ok"]
        e = ok["e_cell_pa"].to_numpy(dtype=float)
        err = np.vstack(
            [e - ok["e_cell_low_pa"].to_numpy(float), ok["e_cell_high_pa"].to_numpy(float) - e]
        )
        ax.errorbar(
            e,
            ok["lambda_d"].to_numpy(float),
            xerr=err,
            fmt="o",
            ms=4,
            color="k",
            ecolor="0.5",
            lw=0.8,
            label=f"cells (n = {len(ok)})",
        )
    ax.set_xlabel("E_cell (Pa)")
    ax.set_ylabel("lambda_d = Df / D0")
    ax.set_title(f"Abacus: {_label(curve)}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, path)


def plot_gel_sweep(
    curve: MasterCurve,
    path: str | os.PathLike[str],
    *,
    e_cell_pa: float,
    gels_kpa: Sequence[float] | None = None,
) -> Path:
    """The seed's figure 12: predicted lambda_d against E_gel for one E_cell."""
    interp = CurveInterpolant(curve)
    lo, hi = interp.log_ratio_range
    # E_gel range covered by the table at this E_cell (ratio = E_cell / E_gel).
    gel_lo, gel_hi = e_cell_pa / 10**hi / 1e3, e_cell_pa / 10**lo / 1e3
    gel = np.logspace(np.log10(gel_lo), np.log10(gel_hi), 300)
    lam = interp.lambda_d(e_cell_pa / (gel * 1e3))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx(gel, lam, "-", color="C0")
    if gels_kpa:
        g = np.asarray(gels_kpa, dtype=float)
        g = g[(g >= gel_lo) & (g <= gel_hi)]
        ax.semilogx(g, interp.lambda_d(e_cell_pa / (g * 1e3)), "o", color="C0")
    ax.set_xlabel("E_gel (kPa)")
    ax.set_ylabel("lambda_d = Df / D0")
    ax.set_title(f"E_cell = {e_cell_pa:g} Pa, {_label(curve)}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    return _save(fig, path)


def plot_population(
    cells: pd.DataFrame, path: str | os.PathLike[str], *, by: str = "group"
) -> Path:
    """E_cell of every identified cell with its interval, one column per group."""
    ok = cells[cells["status"].astype(str) == "ok"].copy()
    if by not in ok.columns:
        ok[by] = "all"
    groups = sorted(ok[by].astype(str).unique())
    fig, ax = plt.subplots(figsize=(max(4.0, 1.3 * len(groups) + 2), 4.5))
    rng = np.random.default_rng(0)
    for i, g in enumerate(groups):
        sub = ok[ok[by].astype(str) == g]
        e = sub["e_cell_pa"].to_numpy(float)
        lo, hi = sub["e_cell_low_pa"].to_numpy(float), sub["e_cell_high_pa"].to_numpy(float)
        x = i + 0.25 * (rng.random(len(e)) - 0.5)
        ax.errorbar(
            x,
            e,
            yerr=np.vstack([e - lo, hi - e]),
            fmt="o",
            ms=3,
            color=f"C{i % 10}",
            ecolor="0.7",
            lw=0.6,
        )
        if len(e):
            med = float(np.exp(np.mean(np.log(e))))
            ax.hlines(med, i - 0.3, i + 0.3, color="k", lw=2)
    ax.set_yscale("log")
    ax.set_xticks(
        range(len(groups)), [f"{g}\n(n = {int((ok[by].astype(str) == g).sum())})" for g in groups]
    )
    ax.set_ylabel("E_cell (Pa)")
    ax.set_title("Identified cell moduli (bar: geometric mean; whiskers: interval)", fontsize=9)
    ax.grid(True, axis="y", which="both", alpha=0.3)
    return _save(fig, path)
