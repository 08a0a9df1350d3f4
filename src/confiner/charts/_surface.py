"""Charts of a master surface: the abacus at given pressures, and lambda_d against the
second axis (e.g. P/E_gel) for given cells. Format from the file name (PNG, SVG, PDF)."""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import cast

import matplotlib.pyplot as plt
import numpy as np

from confiner._errors import OutOfTableRangeWarning, UsageError
from confiner.charts._charts import describe_curve, finish_lambda_chart
from confiner.curves import MasterCurve, MasterSurface, SurfaceInterpolant


def _describe(surface: MasterSurface) -> str:
    """The model in words, the swept configuration value named as the second axis."""
    text = describe_curve(cast(MasterCurve, surface))
    load = surface.metadata.get("config", {}).get("load", {})
    if surface.axis == "load.pressure_ratio" and load.get("mode") == "pressure":
        text = text.replace(f"pressure {load.get('pressure_ratio'):g} E_gel", "pressure-driven")
    return text


def _label(surface: MasterSurface) -> str:
    return "P/E_gel" if surface.axis == "load.pressure_ratio" else surface.axis


def _within(
    name: str, given: Sequence[float], lo: float, hi: float, *, log: bool = True
) -> list[float]:
    """The values asked for, each inside the surface's range (else a one-line error)."""
    out = [float(v) for v in given]
    bad = [v for v in out if not lo <= v <= hi]
    if bad:
        raise UsageError(
            f"{name} {bad[0]:g} is outside the surface's valid range {lo:g}..{hi:g}; "
            "choose values inside it"
        )
    return out


def plot_surface_abacus(
    surface: MasterSurface,
    path: str | os.PathLike[str],
    *,
    values: Sequence[float] | None = None,
    n: int = 300,
) -> Path:
    """lambda_d against E_cell/E_gel, one line per second-axis value (e.g. per P/E_gel).

    Parameters
    ----------
    surface : MasterSurface
    path : path
        Image file (.png, .svg, .pdf).
    values : sequence of float, optional
        Second-axis values (dimensionless, e.g. P/E_gel) inside the valid region.
        Default: the surface's grid values there.
    n : int
        Points per line.

    Returns
    -------
    pathlib.Path
    """
    interp = SurfaceInterpolant(surface)
    lo, hi = interp.axis_range
    grid = surface.grid()[1]
    default = [float(v) for v in grid[(grid >= lo) & (grid <= hi)]]
    chosen = _within(_label(surface), values if values is not None else default, lo, hi)
    ratio = np.logspace(*interp.log_ratio_range, n)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    cmap = plt.get_cmap("viridis")
    for i, v in enumerate(chosen):
        color = cmap(0.85 * i / max(len(chosen) - 1, 1))
        ax.semilogx(
            ratio, interp.curve_lambda(v, ratio), color=color, label=f"{_label(surface)} {v:g}"
        )
    ratios, vals, lam, status = surface.grid()
    ok = status == "converged"
    for j, v in enumerate(vals):
        if any(np.isclose(v, c) for c in chosen):
            ax.semilogx(ratios[ok[:, j]], lam[ok[:, j], j], "o", ms=3, color="k")
    ax.plot([], [], "o", ms=3, color="k", label="FE solves")
    title = f"Abacus by {_label(surface)}: {_describe(surface)}"
    return finish_lambda_chart(fig, ax, path, xlabel="E_cell / E_gel", title=title)


def plot_surface_against_axis(
    surface: MasterSurface,
    path: str | os.PathLike[str],
    *,
    ratios: Sequence[float] | None = None,
    n: int = 200,
) -> Path:
    """lambda_d against the second axis (e.g. P/E_gel) for given cells, one line per
    E_cell/E_gel.

    Parameters
    ----------
    surface : MasterSurface
    path : path
        Image file (.png, .svg, .pdf).
    ratios : sequence of float, optional
        Modulus ratios E_cell/E_gel inside the valid region. Default: up to 6 of the
        surface's grid ratios there.
    n : int
        Points per line.

    Returns
    -------
    pathlib.Path
    """
    interp = SurfaceInterpolant(surface)
    r_lo, r_hi = (10.0**e for e in interp.log_ratio_range)
    if ratios is None:
        grid = surface.grid()[0]
        inside = grid[(grid >= r_lo * (1 - 1e-12)) & (grid <= r_hi * (1 + 1e-12))]
        ratios = inside[
            np.unique(np.linspace(0, len(inside) - 1, min(6, len(inside))).round().astype(int))
        ]
    chosen = _within("E_cell/E_gel", ratios, r_lo * (1 - 1e-12), r_hi * (1 + 1e-12))
    lo, hi = interp.axis_range
    axis = np.geomspace(lo, hi, n) if interp.core.log_axis else np.linspace(lo, hi, n)
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    cmap = plt.get_cmap("plasma")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", OutOfTableRangeWarning)
        for i, r in enumerate(chosen):
            color = cmap(0.85 * i / max(len(chosen) - 1, 1))
            lam = interp.lambda_d(np.full(axis.shape, min(max(r, r_lo), r_hi)), axis)
            ax.plot(axis, lam, color=color, label=f"E_cell/E_gel {r:g}")
    if interp.core.log_axis:
        ax.set_xscale("log")
    what = " (pressure / gel modulus)" if surface.axis == "load.pressure_ratio" else ""
    title = f"lambda_d against {_label(surface)}: {_describe(surface)}"
    return finish_lambda_chart(fig, ax, path, xlabel=_label(surface) + what, title=title)
