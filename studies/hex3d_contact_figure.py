"""The 3D figure of docs/3d.md with contact: the deformed quarter model, mirrored to
the whole cell, coloured by the gel-cell contact pressure, under the gel's deformed
bottom surface (one quadrant of it cut away).

Usage: ``python studies/hex3d_contact_figure.py [--preset coarse]
[--out docs/img/hex3d_contact.png]``. The attached bonded hemisphere at E_cell/E_gel
= 1 under a gel 3 D0 thick (box half-width 10 D0) pressed by 0.5 D0, the setting of
the 3D-against-axisymmetric table; about 2 min on the coarse mesh (13.6k DOF).
Matplotlib only (no PyVista needed); the full fields are in the VTU (``confiner
simulate --set model.kinematics=3d --vtu F``).
"""

from __future__ import annotations

import argparse

import numpy as np


def _face_quads(x, faces, values, per: int = 5):
    """Small quads (4 corners each) and their mean value, sampled on every quad9 face."""
    from confiner.fem._quad9 import sample_grid, shape_functions

    N, _ = shape_functions(sample_grid(per))
    pos = np.einsum("ga,fai->fgi", N, x[faces]).reshape(len(faces), per, per, 3)
    val = np.einsum("ga,fa->fg", N, values[faces]).reshape(len(faces), per, per)
    quads, colours = [], []
    for i in range(per - 1):
        for j in range(per - 1):
            corners = pos[:, [i, i + 1, i + 1, i], [j, j, j + 1, j + 1]]
            quads.append(corners)
            colours.append(val[:, i : i + 2, j : j + 2].mean(axis=(1, 2)))
    return np.concatenate(quads), np.concatenate(colours)


def _mirrored(quads, colours):
    """The quarter model's quads reflected into the four quadrants."""
    out_q, out_c = [], []
    for sx in (1.0, -1.0):
        for sy in (1.0, -1.0):
            q = quads.copy()
            q[..., 0] *= sx
            q[..., 1] *= sy
            out_q.append(q)
            out_c.append(colours)
    return np.concatenate(out_q), np.concatenate(out_c)


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from confiner import Config
    from confiner.model import build_model, solve
    from confiner.model._build3d import model_mesh_3d

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--preset", default="coarse")
    parser.add_argument("--refinement", type=float, default=1.0)
    parser.add_argument("--out", default="docs/img/hex3d_contact.png")
    args = parser.parse_args()
    config = Config().with_updates(
        {
            "model.kinematics": "3d",
            "mesh.preset": args.preset,
            "mesh.gel_layout": "tensor",  # the layout of its records
            "mesh.refinement": args.refinement,
            "cell.modulus_ratio": 1.0,
            "geometry.gel_height": 3.0,
            "geometry.gel_radius": 10.0,
        }
    )
    model = build_model(config)
    result = solve(model)  # the solved model keeps the contact multipliers
    mesh = model_mesh_3d(model)
    u = result.steps[-1].u
    x = mesh.points + u.reshape(mesh.points.shape)
    pressure = model.node_fields(u)["contact_pressure"]
    cell_q, cell_c = _mirrored(*_face_quads(x, mesh.faces["cell_surface"], pressure))
    gel_faces = mesh.faces["gel_bottom"]
    centre = mesh.points[gel_faces].mean(axis=1)
    near = gel_faces[np.hypot(centre[:, 0], centre[:, 1]) < 1.0]
    gel_q, _ = _mirrored(*_face_quads(x, near, np.zeros(len(x)), per=3))
    # Cut the quadrant facing the viewer out of the gel, so that the cell shows.
    mid = gel_q.mean(axis=1)
    gel_q = gel_q[~((mid[:, 0] > 0) & (mid[:, 1] < 0))]

    fig = plt.figure(figsize=(7.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    vmax = float(np.percentile(cell_c, 99.5)) or 1.0
    cmap = plt.get_cmap("viridis")
    cells = Poly3DCollection(
        cell_q, facecolors=cmap(np.clip(cell_c / vmax, 0, 1)), edgecolors="none"
    )
    ax.add_collection3d(cells)
    gel = Poly3DCollection(
        gel_q, facecolors=(0.75, 0.8, 0.9, 0.35), edgecolors=(0.3, 0.35, 0.5, 0.6), linewidths=0.3
    )
    ax.add_collection3d(gel)
    lim = 0.75
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(0, 0.6)
    ax.set_box_aspect((1, 1, 0.4))
    ax.view_init(elev=22, azim=-60)
    ax.set_xlabel("x / D0")
    ax.set_ylabel("y / D0")
    ax.set_zlabel("z / D0")
    mappable = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, vmax))
    fig.colorbar(mappable, ax=ax, shrink=0.6, label="gel-cell contact pressure / E_gel")
    ax.set_title(
        f"3D, E_cell/E_gel = 1, travel 0.5 D0 ({args.preset} mesh, {result.n_dofs} DOF): "
        f"lambda_d = {result.lambda_d:.4f}, status {result.status}",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(args.out, dpi=130)
    print(f"wrote {args.out}: lambda_d {result.lambda_d:.5f}, {result.status} ({result.reason})")


if __name__ == "__main__":
    main()
