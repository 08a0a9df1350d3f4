"""The unit cell of a square array of cells in 3D against the axisymmetric unit cell.

Usage: ``python studies/hex3d_unit_cell.py [--spacings 1.5 2 3 5]
[--out docs/data/hex3d_unit_cell.jsonl]``. The attached bonded hemisphere, E_cell/E_gel
= 1, under a gel 3 D0 thick pressed by 0.25 D0 (at 0.5 D0 the gel of a dense culture
has no room left between the cells: the piston would sweep more volume than the gaps
hold), cells at centre distance ``spacing`` D0
(``geometry.cell_spacing``): in 3D the quarter model with symmetry planes at spacing / 2
(coarse mesh), in 2D the cylinder of the same area (default mesh). One JSON line each.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

TRAVEL = 0.25


def main() -> None:
    from confiner import Config, simulate

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--spacings", type=float, nargs="+", default=[1.5, 2.0, 3.0, 5.0])
    parser.add_argument("--out", default="docs/data/hex3d_unit_cell.jsonl")
    args = parser.parse_args()
    for spacing in args.spacings:
        for kinematics, preset in (("axisymmetric", "default"), ("3d", "coarse")):
            config = Config().with_updates(
                {
                    "model.kinematics": kinematics,
                    "mesh.preset": preset,
                    "cell.modulus_ratio": 1.0,
                    "geometry.gel_height": 3.0,
                    "geometry.cell_spacing": spacing,
                    "load.displacement": TRAVEL,
                }
            )
            start = time.perf_counter()
            r = simulate(config)
            rec = {
                "spacing": spacing,
                "travel": TRAVEL,
                "kinematics": kinematics,
                "preset": preset,
                "status": r.status,
                "reason": r.reason,
                "lambda_d": r.lambda_d,
                **r.footprint,
                "height": r.height,
                "piston_pressure": r.piston_pressure,
                "max_penetration": r.max_penetration,
                "newton_iterations": r.newton_iterations,
                "n_dofs": r.n_dofs,
                "wall_s": time.perf_counter() - start,
            }
            print(json.dumps(rec), flush=True)
            with Path(args.out).open("a") as f:
                f.write(json.dumps(rec) + "\n")


if __name__ == "__main__":
    main()
