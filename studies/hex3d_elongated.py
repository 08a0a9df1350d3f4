"""The elongated cell in 3D: the footprint a microscope sees (issue 17).

Usage: ``python studies/hex3d_elongated.py [--preset coarse] [--aspects 1.5 2]
[--out docs/data/hex3d_elongated.jsonl]``. The attached bonded half-ellipsoid
(``geometry.cell_aspect``) under the gel of ``studies/hex3d_vs_axisym.py`` (3 D0 thick,
a quarter box of half-width 10 D0), E_cell/E_gel = 1, pressed by 0.5 D0; one JSON line
per solve with the footprint (``Result.footprint``).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path


def main() -> None:
    from confiner import Config, simulate

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--preset", default="coarse")
    parser.add_argument("--aspects", type=float, nargs="+", default=[1.5, 2.0])
    parser.add_argument("--out", default="docs/data/hex3d_elongated.jsonl")
    args = parser.parse_args()
    for aspect in args.aspects:
        config = Config().with_updates(
            {
                "model.kinematics": "3d",
                "mesh.preset": args.preset,
                "cell.modulus_ratio": 1.0,
                "geometry.gel_height": 3.0,
                "geometry.gel_radius": 10.0,
                "geometry.cell_aspect": aspect,
            }
        )
        start = time.perf_counter()
        r = simulate(config)
        rec = {
            "aspect": aspect,
            "preset": args.preset,
            "status": r.status,
            "lambda_d": r.lambda_d,
            **r.footprint,
            "height": r.height,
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
