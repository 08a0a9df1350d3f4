"""Quality-control figures: an overlay per frame and the Df-vs-D0 chart."""

from __future__ import annotations

import io
import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from confiner.measure._table import diameters_of

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from confiner.measure._pipeline import FrameMeasurement

#: Outline colours: accepted cells, flagged cells.
OK_COLOUR, FLAG_COLOUR = "#00d000", "#ff8c00"


def _new_figure(width_in: float, height_in: float) -> Figure:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width_in, height_in))
    FigureCanvasAgg(fig)
    return fig


def overlay_figure(frame: FrameMeasurement, *, width_in: float = 6.0) -> Figure:
    """The frame in grey with each cell's edge, id and flags.

    Green outlines are accepted cells, orange ones flagged (their flag codes are
    printed under the id).
    """
    rows, cols = frame.image.shape
    band = 0.25  # title band (inches)
    height = width_in * rows / cols + band
    fig = _new_figure(width_in, height)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0 - band / height))
    lo, hi = np.percentile(frame.image, [0.5, 99.5])
    ax.imshow(frame.image, cmap="gray", vmin=lo, vmax=hi, interpolation="nearest")
    for shape in frame.shapes:
        flag = frame.flags.get(shape.label, "ok")
        colour = OK_COLOUR if flag == "ok" else FLAG_COLOUR
        c = shape.contour
        ax.plot(np.r_[c[:, 1], c[0, 1]], np.r_[c[:, 0], c[0, 0]], color=colour, lw=1.0)
        text = frame.ids.get(shape.label, f"#{shape.label}")
        if flag != "ok":
            text += "\n" + flag.replace(";", ", ")
        ax.text(
            shape.x_px, shape.y_px, text, color=colour, fontsize=7, ha="center", va="center",
            fontweight="bold",
        )  # fmt: skip
    ax.set_xlim(-0.5, cols - 0.5)
    ax.set_ylim(rows - 0.5, -0.5)
    ax.set_axis_off()
    n_flag = sum(frame.flags.get(s.label, "ok") != "ok" for s in frame.shapes)
    title = f"{frame.title}: {len(frame.shapes)} cells, {n_flag} flagged"
    fig.text(0.5, 1.0 - 0.5 * band / height, title, fontsize=9, ha="center", va="center")
    return fig


def chart_figure(rows: Sequence[Mapping[str, Any]]) -> Figure:
    """Df against D0 (µm), accepted and flagged cells, with the line Df = D0."""
    fig = _new_figure(4.5, 4.0)
    ax = fig.add_subplot()
    pts = [
        (*diameters_of(r), r.get("sigma_d_um", math.nan), r["measure_flag"] == "ok")
        for r in rows
        if all(math.isfinite(d) for d in diameters_of(r))
    ]
    for ok, colour, label in ((True, "tab:blue", "accepted"), (False, FLAG_COLOUR, "flagged")):
        sel = [p for p in pts if p[3] is ok]
        if sel:
            d0, df, sd, _ = map(np.array, zip(*sel, strict=True))
            ax.errorbar(d0, df, xerr=sd, yerr=sd, fmt="o", ms=4, color=colour, label=label)
    if pts:
        lo = min(min(p[0], p[1]) for p in pts)
        hi = max(max(p[0], p[1]) for p in pts)
        pad = 0.05 * (hi - lo + 1.0)
        ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "k--", lw=0.8, label="Df = D0")
        ax.legend(fontsize=8)
    ax.set_xlabel("D0 (µm)")
    ax.set_ylabel("Df (µm)")
    ax.set_title(f"{len(pts)} cells measured in both frames", fontsize=9)
    fig.tight_layout()
    return fig


def png_bytes(fig: Figure, dpi: int = 110) -> bytes:
    """The figure as PNG bytes."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()
