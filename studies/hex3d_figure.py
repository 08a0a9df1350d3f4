"""The 3D figure of docs/3d.md: the quarter model's mesh, read back from its VTU file.

Usage: ``python studies/hex3d_figure.py [--out docs/img/3d_quarter.png]``. The cell
(default 3D resolution) bonded to the glass and pressed at its cap (z >= 0.45,
u_z = -0.08 D0, no contact yet) is solved, written with ``write_state_vtu`` and
read back with meshio; the picture draws the faces of the deformed cell (coloured
by |u|) and of a small gel box above it (1.5 x 1.5 x 1 D0, undeformed, shifted up
by 0.3 D0 to show the cell's top).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import meshio
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from confiner.fem import HEX27, Region, SolidBody, ThreeD
from confiner.materials import NeoHooke
from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d
from confiner.model import Problem
from confiner.results import ResultMesh, write_state_vtu
from confiner.solver import NewtonSettings, SteppingSettings, make_linear_solver, ramp

# Quad9 faces drawn as 8-point polygons (corners and mid-edge nodes in turn).
_OUTLINE = [0, 4, 1, 5, 2, 6, 3, 7]


def solve_pressed_cell(spec: MeshSpec3D) -> tuple[ResultMesh, np.ndarray]:
    mesh = build_confiner_mesh_3d(spec, gel_height=1.0, gel_half_width=1.5, initial_gap=0.3)
    cells = mesh.regions["cell"]
    body = SolidBody(Region(mesh.points, cells, HEX27), ThreeD(), NeoHooke.from_youngs(1.0, 0.45))
    p = mesh.points
    fixed = np.ones((len(p), 3), dtype=bool)  # the gel's nodes stay where they are
    cell = np.unique(cells)
    fixed[cell] = False
    fixed[mesh.boundaries["cell_base"]] = True
    fixed[mesh.boundaries["cell_symmetry_x"], 0] = True
    fixed[mesh.boundaries["cell_symmetry_y"], 1] = True
    cap = cell[p[cell, 2] >= 0.45]
    fixed[cap, 2] = True
    pattern = np.zeros((len(p), 3))
    pattern[cap, 2] = -0.08
    problem = Problem(p, [body], [], fixed.ravel(), pattern.ravel(), np.array([], dtype=int))
    result = ramp(
        problem,
        1.0,
        make_linear_solver("auto"),
        NewtonSettings(),
        SteppingSettings(initial_step=1.0, max_step=1.0),
    )
    assert result.converged, result.reason
    result_mesh = ResultMesh(
        points=p,
        regions=dict(mesh.regions),
        cell_regions=("cell",),
        cell_surface=mesh.boundaries["cell_surface"],
        kinematics="3d",
        element=mesh.element,
    )
    return result_mesh, problem.displacement(result.q, 1.0)


def outer_faces(cells: np.ndarray) -> np.ndarray:
    """Faces used by one element only (quad9 node lists)."""
    faces = cells[:, HEX27.facets].reshape(-1, 9)
    key = np.sort(faces, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return faces[counts[inverse.ravel()] == 1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default="docs/img/3d_quarter.png")
    args = ap.parse_args()
    result_mesh, u = solve_pressed_cell(MeshSpec3D(gel_size=0.25))
    with tempfile.TemporaryDirectory() as folder:
        back = meshio.read(write_state_vtu(result_mesh, u, Path(folder) / "quarter.vtu"))
    cells = back.cells[0].data
    body = back.point_data["body"]
    x = back.points + back.point_data["displacement"]
    size = np.linalg.norm(back.point_data["displacement"], axis=1)
    fig = plt.figure(figsize=(12, 5.5))
    cell_cells = cells[body[cells[:, 0]] == 0]
    faces = outer_faces(cell_cells)
    colours = plt.cm.viridis(size[faces[:, -1]] / size.max())
    gel = outer_faces(cells[body[cells[:, 0]] == 1])
    views = [(22, 35, "outer surface"), (22, 215, "symmetry planes x = 0, y = 0: the O-grid")]
    for k, (elev, azim, title) in enumerate(views):
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        ax.add_collection3d(
            Poly3DCollection(
                x[faces[:, _OUTLINE]], facecolors=colours, edgecolors="k", linewidths=0.3
            )
        )
        if k == 0:
            ax.add_collection3d(
                Poly3DCollection(x[gel[:, _OUTLINE]], facecolors=(0.6, 0.8, 1.0, 0.15),
                                 edgecolors=(0.2, 0.3, 0.6, 0.4), linewidths=0.3)
            )  # fmt: skip
        ax.set(xlim=(0, 1.5), ylim=(0, 1.5), zlim=(0, 1.6), xlabel="x / D0", ylabel="y / D0",
               zlabel="z / D0", title=title)  # fmt: skip
        ax.set_box_aspect((1.5, 1.5, 1.6))
        ax.view_init(elev=elev, azim=azim)
    fig.suptitle("3D quarter model (hex27): the cell pressed at its cap, u_z = -0.08 D0 "
                 "(colour |u| / D0, 0 to 0.08), and a gel box above it")  # fmt: skip
    fig.savefig(args.out, dpi=110, bbox_inches="tight")
    print(f"wrote {args.out}; {len(cell_cells)} cell elements, max |u| {size.max():.4f}")


if __name__ == "__main__":
    main()
