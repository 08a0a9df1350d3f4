"""The consistent master curve at the pole: does the axis node stand proud, and does it
converge under mesh refinement (issue 20, before it becomes the default)?

Each solve records lambda_d, the height, and the pole's excess over the trend of the
cell's top surface: a quadratic in r fitted through the deformed surface nodes at
0 < r < 0.1 D0 (the axis node left out), evaluated at r = 0. One JSON line per solve.

    python studies/master_curve_pole.py --out docs/data/master_curve_pole.jsonl
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from _hex3d_record import append_record

from confiner import Config, simulate


def pole_excess(result) -> float:  # type: ignore[no-untyped-def]
    """Pole height above the quadratic trend of the nearby top surface / D0."""
    mesh = result.mesh
    x = mesh.positions(result.steps[-1].u)[mesh.cell_surface]
    axis = np.argmin(np.abs(x[:, 0]))
    near = (x[:, 0] > 1e-9) & (x[:, 0] < 0.1) & (x[:, 1] > 0.5 * x[axis, 1])
    fit = np.polyfit(x[near, 0] ** 2, x[near, 1], 1)
    return float(x[axis, 1] - fit[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--ratio", type=float, nargs="+", default=[1.0, 0.1])
    parser.add_argument("--refinement", type=float, nargs="+", default=[1.0, 1.5, 2.0])
    parser.add_argument("--master", nargs="+", default=["quartic", "consistent"])
    args = parser.parse_args()
    done = set()
    if args.out is not None and args.out.exists():
        for line in args.out.read_text().splitlines():
            r = json.loads(line)
            done.add((r["modulus_ratio"], r["refinement"], r["master_curve"]))
    for ratio in args.ratio:
        for refinement in args.refinement:
            for master in args.master:
                if (ratio, refinement, master) in done:
                    continue
                config = Config().with_updates({
                    "cell.modulus_ratio": ratio, "mesh.refinement": refinement,
                    "contact.master_curve": master,
                })  # fmt: skip
                r = simulate(config)
                record = {
                    "modulus_ratio": ratio, "refinement": refinement, "master_curve": master,
                    "status": r.status, "lambda_d": r.lambda_d, "height": r.height,
                    "pole_excess": pole_excess(r) if r.steps else float("nan"),
                    "max_penetration": r.max_penetration,
                    "newton_iterations": r.newton_iterations, "n_dofs": r.n_dofs,
                    "wall_s": r.wall_time_s,
                }  # fmt: skip
                append_record(record, args.out)


if __name__ == "__main__":
    main()
