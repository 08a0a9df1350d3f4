"""The 3D Hertz check: the sliding-base hemisphere under a (nearly rigid) gel.

Usage: ``python studies/hex3d_hertz.py [--depths 0.0025 0.005] [--core 8] [--shell 4]
[--grading 1.5] [--shell-ratio 0.8] [--out docs/data/hex3d_hertz.jsonl]``. The 2D
check's setup (tests/verification/test_hertz.py) in 3D: the hemisphere on a
frictionless base is half of a sphere between two plates, so each contact is Hertzian
for a small indentation d,
F = 4/3 E* sqrt(R) d^(3/2), E* = E_cell / (1 - nu^2); the gel is 1000 times stiffer
than the cell (a plate to 1e-3). The quarter model's cell is graded towards the pole
(``cell_grading``: element sizes growing by that factor from the axis), so the contact
radius sqrt(R d) spans several surface elements; the gel is the coarse transition
layout (the plate's surface stays flat). One JSON line per solve, appended as it
finishes (a rerun skips the depths on file).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np

R, NU, RATIO = 0.5, 0.49, 1e-3


def case(
    depth: float,
    core: int,
    shell: int,
    grading: float,
    formulation: str = "displacement",
    nu: float = NU,
    shell_ratio: float = 0.8,
) -> dict[str, object]:
    import confiner.model._mesh3d as mesh3d
    from confiner import Config, simulate
    from confiner.mesh import MESH_PRESETS_3D

    spec = dataclasses.replace(
        MESH_PRESETS_3D["coarse"],
        cell_core=core,
        cell_shell=shell,
        cell_grading=grading,
        shell_ratio=shell_ratio,
    )
    config = Config().with_updates(
        {
            "model.kinematics": "3d",
            "mesh.preset": "coarse",
            "geometry.gel_radius": 4.0,
            "geometry.gel_height": 4.0,
            "geometry.cell_base": "sliding",
            "cell.modulus_ratio": RATIO,
            "load.displacement": depth,
            "solver.initial_step": 0.25,
            "cell.formulation": formulation,
            "cell.nu": nu,
        }
    )
    presets = dict(mesh3d.MESH_PRESETS_3D)
    mesh3d.MESH_PRESETS_3D["coarse"] = spec  # a study mesh, not a user preset
    try:
        start = time.perf_counter()
        r = simulate(config)
        wall = time.perf_counter() - start
    finally:
        mesh3d.MESH_PRESETS_3D.clear()
        mesh3d.MESH_PRESETS_3D.update(presets)
    hertz = 4.0 / 3.0 * RATIO / (1 - nu**2) * np.sqrt(R) * depth**1.5
    return {
        "depth": depth,
        "core": core,
        "shell": shell,
        "grading": grading,
        "shell_ratio": shell_ratio,
        "formulation": formulation,
        "nu": nu,
        "status": r.status,
        "reason": r.reason,
        "piston_force": r.piston_force,
        "hertz_force": hertz,
        "force_ratio": r.piston_force / hertz,
        "contact_radius": r.contact_radius,
        "hertz_radius": float(np.sqrt(R * depth)),
        "max_penetration": r.max_penetration,
        "newton_iterations": r.newton_iterations,
        "n_dofs": r.n_dofs,
        "wall_s": wall,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--depths", type=float, nargs="+", default=[0.0025, 0.005])
    parser.add_argument("--core", type=int, default=8)
    parser.add_argument("--shell", type=int, default=4)
    parser.add_argument("--grading", type=float, default=1.5)
    parser.add_argument(
        "--shell-ratio", type=float, default=0.8, help="growth of the shell's layers outwards"
    )
    parser.add_argument("--formulation", default="displacement", choices=["displacement", "mixed"])
    parser.add_argument("--nu", type=float, default=NU, help="the cell's Poisson ratio")
    parser.add_argument("--out", default="docs/data/hex3d_hertz.jsonl")
    args = parser.parse_args()
    out = Path(args.out)
    done = set()
    if out.exists():
        for line in out.read_text().splitlines():
            rec = json.loads(line)
            done.add(
                (rec["depth"], rec["core"], rec["shell"], rec["grading"],
                 rec.get("formulation", "displacement"), rec.get("nu", NU),
                 rec.get("shell_ratio", 0.8))
            )  # fmt: skip
    for depth in args.depths:
        key = (depth, args.core, args.shell, args.grading, args.formulation, args.nu,
               args.shell_ratio)  # fmt: skip
        if key in done:
            continue
        record = case(
            depth, args.core, args.shell, args.grading, args.formulation, args.nu,
            args.shell_ratio,
        )  # fmt: skip
        line = json.dumps(record)
        print(line, flush=True)
        with out.open("a") as f:
            f.write(line + "\n")


if __name__ == "__main__":
    main()
