"""The outputs over time as a chart: lambda_d, height and piston force against time (s)."""

from __future__ import annotations

import io
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from confiner._errors import OutputFileError
from confiner._files import write_atomic

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: The panels, top to bottom: (column, axis label); a column the rows lack is left out.
PANELS: tuple[tuple[str, str], ...] = (
    ("displacement", "piston travel / D0"),
    ("lambda_d", "lambda_d = D / D0"),
    ("height", "height / D0"),
    ("piston_force", "piston force / (E_gel D0^2)"),
    ("interior_pressure", "interior pressure / E_gel"),
)


def plot_history(
    rows: Sequence[Mapping[str, float]],
    path: str | os.PathLike[str] | None = None,
    *,
    title: str | None = None,
) -> Figure:
    """Draw the outputs over time, one panel each, against the time in seconds.

    Parameters
    ----------
    rows : sequence of mapping
        History rows (``Result.history``, or a history file read back): ``time_s``
        (s) and the columns of :data:`PANELS` that are present.
    path : path, optional
        Where to save it (png, svg or pdf, from the suffix; written atomically).
    title : str, optional
        A title over the panels.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    if not rows:
        raise ValueError("no history rows to draw (the solve had no converged step)")
    time_key = "time_s" if "time_s" in rows[0] else "time"
    panels = [(k, label) for k, label in PANELS if all(k in row for row in rows)]
    fig, axes = plt.subplots(
        len(panels), 1, figsize=(6.4, 1.9 * len(panels) + 0.6), sharex=True, layout="constrained"
    )
    axes = [axes] if len(panels) == 1 else list(axes)
    t = [float(row[time_key]) for row in rows]
    for ax, (key, label) in zip(axes, panels, strict=True):
        ax.plot(t, [float(row[key]) for row in rows], "o-", ms=3, lw=1.2)
        ax.set_ylabel(label, fontsize=9)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time (s)" if time_key == "time_s" else "time / t_s")
    if title:
        axes[0].set_title(title, fontsize=10)
    if path is not None:
        out = Path(path)
        fmt = out.suffix.lower().lstrip(".") or "png"
        buf = io.BytesIO()
        try:
            fig.savefig(buf, format=fmt, dpi=150)
        except ValueError as exc:
            raise OutputFileError(f"{out}: cannot write a chart as {fmt!r} ({exc})") from None
        finally:
            plt.close(fig)
        write_atomic(out, buf.getvalue())
    return fig
