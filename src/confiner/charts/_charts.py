"""Charts drawn from a master curve (units at the edge: Pa, kPa, µm).

Format from the file name: PNG, SVG or PDF.
"""

from __future__ import annotations

import io
import os
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from confiner._errors import OutputFileError
from confiner._files import write_atomic
from confiner._order import natural_order
from confiner.curves import CurveInterpolant, MasterCurve

DEFAULT_GELS_KPA = (1.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0)
"""The seed's gels (figure 11)."""


def _save(fig: plt.Figure, path: str | os.PathLike[str]) -> Path:
    """Render to memory, then write atomically (format from the suffix)."""
    path = Path(path)
    fmt = path.suffix.lower().lstrip(".") or "png"
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format=fmt, dpi=150, bbox_inches="tight")
    except ValueError as exc:
        raise OutputFileError(f"{path}: cannot write a chart as {fmt!r} ({exc})") from None
    finally:
        plt.close(fig)
    return write_atomic(path, buf.getvalue())


def finish_lambda_chart(
    fig: plt.Figure,
    ax: plt.Axes,
    path: str | os.PathLike[str],
    *,
    xlabel: str,
    title: str,
    legend_fontsize: float | None = 8,
) -> Path:
    """Label a chart of lambda_d against ``xlabel``, title it, grid and legend it, save it.

    Parameters
    ----------
    fig, ax : matplotlib Figure and Axes
        The chart, its lines drawn.
    path : path
        Image file (.png, .svg, .pdf).
    xlabel, title : str
        The x axis' label and the title (small type).
    legend_fontsize : float, optional
        The legend's type size (None: matplotlib's default).

    Returns
    -------
    pathlib.Path
    """
    ax.set_xlabel(xlabel)
    ax.set_ylabel("lambda_d = Df / D0")
    ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=legend_fontsize)
    return _save(fig, path)


def describe_curve(curve: MasterCurve) -> str:
    """The model behind a master curve in words (cell, base, kinematics, load, nu).

    Falls back to the table's label when the curve has no configuration.
    """
    config = curve.metadata.get("config")
    if not isinstance(config, dict):
        return str(curve.metadata.get("label", curve.table_id))
    geometry, load = config.get("geometry", {}), config.get("load", {})
    shape = str(geometry.get("cell_shape", "attached_hemisphere")).replace("_", " ")
    parts = [shape]
    if shape.startswith("attached"):
        parts[0] += f", {geometry.get('cell_base', 'bonded')} base"
    parts.append(str(config.get("model", {}).get("kinematics", "axisymmetric")).replace("_", " "))
    if load.get("mode", "displacement") == "displacement":
        parts.append(f"piston travel {load.get('displacement', 0.5):g} D0")
    else:
        parts.append(f"pressure {load.get('pressure_ratio'):g} E_gel")
    nu_cell, nu_gel = config.get("cell", {}).get("nu"), config.get("gel", {}).get("nu")
    if nu_cell is not None:
        parts.append(f"nu cell {nu_cell:g}, gel {nu_gel:g}")
    return ", ".join(parts)


def group_labels(values: pd.Series) -> pd.Series:
    """Group values as text; numbers without trailing zeros (5.0 -> "5")."""
    return values.map(lambda v: f"{v:g}" if isinstance(v, float | np.floating) else str(v))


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
    return finish_lambda_chart(
        fig, ax, path, xlabel="E_cell / E_gel", title=describe_curve(curve), legend_fontsize=None
    )


def plot_abacus(
    curve: MasterCurve,
    path: str | os.PathLike[str],
    *,
    gels_kpa: Sequence[float] | None = None,
    cells: pd.DataFrame | None = None,
) -> Path:
    """The seed's figure 11: lambda_d against E_cell (Pa), one line per gel.

    Parameters
    ----------
    curve : MasterCurve
    path : path
        Image file (.png, .svg, .pdf).
    gels_kpa : sequence of float, optional
        Gel moduli (kPa) to draw. Default: the gels of ``cells``, else the seed's
        gels (:data:`DEFAULT_GELS_KPA`).
    cells : pandas.DataFrame, optional
        Batch-identification output: cells with status ``ok`` are overlaid with
        their intervals, each in the colour of its gel's line; how many cells were
        left out (other statuses) is stated in the legend.

    Returns
    -------
    pathlib.Path

    Notes
    -----
    The E_cell axis spans the cells (times and divided by 10) when there are any,
    else the range where the curves are resolved (lambda_d >= 1.01).
    """
    interp = CurveInterpolant(curve)
    ratio, lam = _dense(interp)
    ok = None
    if cells is not None and len(cells):
        ok = cells[cells["status"].astype(str) == "ok"]
    if gels_kpa is None:
        if ok is not None and "e_gel_kpa" in ok.columns and len(ok):
            gels_kpa = sorted({float(g) for g in ok["e_gel_kpa"].astype(float)})
        else:
            gels_kpa = DEFAULT_GELS_KPA
    gels = list(gels_kpa)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    cmap = plt.get_cmap("viridis")

    def color_of(i: int) -> object:
        return cmap(0.85 * i / max(len(gels) - 1, 1))

    for i, gel in enumerate(gels):
        ax.semilogx(ratio * gel * 1e3, lam, color=color_of(i), label=f"E_gel {gel:g} kPa")
    resolved = ratio[lam >= 1.01]
    x_lo = float(resolved.min() * min(gels) * 1e3) if resolved.size else None
    x_hi = float(ratio.max() * max(gels) * 1e3)
    if ok is not None:
        e = ok["e_cell_pa"].to_numpy(dtype=float)
        gel_of = ok["e_gel_kpa"].to_numpy(float) if "e_gel_kpa" in ok.columns else None
        for i, gel in enumerate(gels):
            sel = np.isclose(gel_of, gel) if gel_of is not None else np.ones(len(e), bool)
            if not sel.any():
                continue
            err = np.vstack(
                [
                    e[sel] - ok["e_cell_low_pa"].to_numpy(float)[sel],
                    ok["e_cell_high_pa"].to_numpy(float)[sel] - e[sel],
                ]
            )
            ax.errorbar(
                e[sel],
                ok["lambda_d"].to_numpy(float)[sel],
                xerr=err,
                fmt="o",
                ms=4,
                color=color_of(i),
                mec="k",
                mew=0.5,
                ecolor="0.6",
                lw=0.8,
                label=f"cells on {gel:g} kPa (n = {int(sel.sum())})",
            )
        left_out = len(cells) - len(ok) if cells is not None else 0
        if left_out:
            ax.plot([], [], " ", label=f"{left_out} cell(s) not ok: not shown")
        if len(e):
            x_lo, x_hi = float(np.nanmin(e)) / 10, float(np.nanmax(e)) * 10
    if x_lo is not None:
        ax.set_xlim(x_lo, x_hi)
    return finish_lambda_chart(
        fig, ax, path, xlabel="E_cell (Pa)", title=f"Abacus: {describe_curve(curve)}"
    )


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
    ax.semilogx(gel, lam, "-", color="C0", label="master curve")
    if gels_kpa:
        g = np.asarray(gels_kpa, dtype=float)
        g = g[(g >= gel_lo) & (g <= gel_hi)]
        ax.semilogx(
            g,
            interp.lambda_d(e_cell_pa / (g * 1e3)),
            "o",
            color="C0",
            label="gels " + ", ".join(f"{v:g}" for v in g) + " kPa",
        )
    return finish_lambda_chart(
        fig,
        ax,
        path,
        xlabel="E_gel (kPa)",
        title=f"E_cell = {e_cell_pa:g} Pa; {describe_curve(curve)}",
    )


def plot_population(
    cells: pd.DataFrame,
    path: str | os.PathLike[str],
    *,
    by: str = "group",
    confidence: float | None = None,
) -> Path:
    """E_cell of every identified cell with its interval, one column per group.

    Parameters
    ----------
    cells : pandas.DataFrame
        Batch-identification output; only cells with status ``ok`` are drawn, and
        how many others were left out is written under the chart.
    path : path
        Image file.
    by : str
        Grouping column (groups in natural order: gels 1, 5, 15); absent: one group.
    confidence : float, optional
        The level of the cells' intervals, for the caption (from the results'
        provenance).
    """
    ok = cells[cells["status"].astype(str) == "ok"].copy()
    ok[by] = group_labels(ok[by]) if by in ok.columns else "all"
    groups = natural_order(list(ok[by].unique()))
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
    ax.set_xlabel(by)
    level = f"{confidence:.0%} " if confidence else ""
    ax.set_title(
        f"Identified cell moduli (bar: geometric mean; whiskers: each cell's {level}interval)",
        fontsize=9,
    )
    left_out = len(cells) - len(ok)
    if left_out:
        kinds = cells.loc[cells["status"].astype(str) != "ok", "status"].astype(str)
        counts = kinds.str.split(":").str[0].value_counts()
        text = ", ".join(f"{v} {k}" for k, v in counts.items())
        fig.text(0.01, 0.01, f"not shown: {text}", fontsize=7, color="0.3")
    ax.grid(True, axis="y", which="both", alpha=0.3)
    return _save(fig, path)
