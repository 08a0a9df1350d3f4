"""The 3D cell's section on the symmetry plane y = 0, its bonded rim one element or split.

Usage: ``python studies/hex3d_rim_figure.py [--out docs/img/hex3d_rim_split.png]``.
The default 3D cell (8 core / 4 shell elements) without and with ``rim_split``: the
quad9 faces of its elements on the plane y = 0 drawn through their mid-nodes. Split,
the corner of the x shell at the rim (r = 0.5 D0, z = 0) is six blocks, and the rim is
shared by two elements (docs/3d.md, the comparison's soft cells).
"""

from __future__ import annotations

import argparse
import dataclasses

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from confiner.fem._hex27 import FACE_NODES
from confiner.mesh import MESH_PRESETS_3D, build_confiner_mesh_3d

#: A quad9 face's outline through its mid-nodes (corners 0-3, mid-nodes 4-7).
OUTLINE = [0, 4, 1, 5, 2, 6, 3, 7, 0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="docs/img/hex3d_rim_split.png")
    args = parser.parse_args()
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.6), constrained_layout=True)
    for ax, split in zip(axes, (False, True), strict=True):
        spec = dataclasses.replace(MESH_PRESETS_3D["default"], rim_split=split)
        mesh = build_confiner_mesh_3d(spec, gel_height=1.0, gel_half_width=2.0)
        p, cells = mesh.points, mesh.regions["cell"]
        faces = cells[:, FACE_NODES].reshape(-1, 9)
        for face in faces[np.all(np.abs(p[faces][:, :, 1]) < 1e-12, axis=1)]:
            ax.plot(*p[face[OUTLINE]][:, [0, 2]].T, color="0.15", lw=0.6)
        ax.plot([0.5], [0.0], "o", color="tab:red", ms=6)
        ax.set_aspect("equal")
        ax.set_xlabel("x / D0")
        ax.set_ylabel("z / D0")
        ax.set_title("rim split: two elements at the rim" if split else "one element at the rim")
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
