"""Deformed configuration of a result, coloured by displacement (seed figs 8-10, 13)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from confiner.results._result import Result

# Quad9 split into 8 triangles around the centre node (VTK node order).
_TRIANGLES = np.array(
    [[0, 4, 8], [4, 1, 8], [1, 5, 8], [5, 2, 8], [2, 6, 8], [6, 3, 8], [3, 7, 8], [7, 0, 8]]
)


def _triangles(cells: NDArray[np.int64]) -> NDArray[np.int64]:
    return cells[:, _TRIANGLES].reshape(-1, 3)


def plot_deformed(result: Result, path: str | Path | None = None) -> Figure:
    """Draw the deformed cell and gel, mirrored about the axis, coloured by |u| / D0.

    Left: close-up of the cell; right: the whole model. Returns the figure and,
    if ``path`` is given, saves it (format from the suffix: png, svg, pdf).
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.tri import Triangulation

    mesh = result.mesh
    if mesh is None or not result.steps:
        raise ValueError("the result holds no deformed state to plot")
    u = result.steps[-1].u
    x = mesh.positions(u)
    mag = np.linalg.norm(u.reshape(-1, 2), axis=1)
    fig, axes = plt.subplots(
        1, 2, figsize=(12, 4.2), gridspec_kw={"width_ratios": [1.6, 1]}, layout="constrained"
    )
    vmax = float(mag.max()) or 1.0
    for ax, zoom in zip(axes, (True, False), strict=True):
        gel = [c for name, c in mesh.regions.items() if name not in mesh.cell_regions]
        for cells in [*gel, *(mesh.regions[name] for name in mesh.cell_regions)]:
            tri = _triangles(cells)
            for sign in (1.0, -1.0):
                t = Triangulation(sign * x[:, 0], x[:, 1], tri)
                pc = ax.tripcolor(t, mag, shading="gouraud", cmap="viridis", vmin=0, vmax=vmax)
        surf = x[mesh.cell_surface]
        for sign in (1.0, -1.0):
            ax.plot(sign * surf[:, 0], surf[:, 1], color="w", lw=1.0)
        ax.axhline(0.0, color="0.2", lw=2)
        ax.set_aspect("equal")
        ax.set_xlabel("r / D0" if mesh.kinematics == "axisymmetric" else "x / D0")
        ax.set_ylabel("z / D0")
        if zoom:
            half = max(1.0, 0.75 * result.lambda_d)
            ax.set_xlim(-half, half)
            ax.set_ylim(-0.05, 1.0)
            ax.set_title(
                f"E_cell/E_gel = {result.config.modulus_ratio:g}: "
                f"lambda_d = {result.lambda_d:.4f}, height = {result.height:.3f}",
                fontsize=10,
            )
        else:
            ax.set_title(
                f"whole model ({mesh.kinematics}), piston travel {result.displacement:.3g} D0",
                fontsize=10,
            )
    fig.colorbar(pc, ax=axes, label="|u| / D0", shrink=0.9)
    if path is not None:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, dpi=150)
    return fig
