"""The two master curves' mesh error at the soft end (issue 20: which one the tables keep).

The soft, high-pressure corner of the axisymmetric pressure surface (E_cell/E_gel =
0.14678, P/E_gel = 0.1, the roller gel), the travel-driven soft end (E_cell/E_gel 0.01)
and the softest pressure row (0.1 at P/E_gel 0.1), each on the default mesh refined by
``mesh.refinement``, with ``contact.master_curve`` = quartic and consistent. One JSON
line per solve (~25 min on one core in all).

    python studies/master_curve_soft_corner.py --out docs/data/master_curve_soft_corner.jsonl
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from confiner import Config, simulate

PRESSURE = {"load.mode": "pressure", "geometry.lateral": "roller"}
#: (case, updates, refinements)
CASES = [
    ("pressure 0.147@0.1", {**PRESSURE, "cell.modulus_ratio": 0.14678, "load.pressure_ratio": 0.1},
     (1.0, 1.5, 2.0, 3.0)),
    ("travel 0.01", {"cell.modulus_ratio": 0.01}, (1.0, 2.0)),
    ("pressure 0.1@0.1", {**PRESSURE, "cell.modulus_ratio": 0.1, "load.pressure_ratio": 0.1},
     (1.0, 2.0)),
]  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    done = set()
    if args.out is not None and args.out.exists():
        for line in args.out.read_text().splitlines():
            r = json.loads(line)
            done.add((r["case"], r["mesh.refinement"], r["contact.master_curve"]))
    for label, updates, refinements in CASES:
        for refinement in refinements:
            for master in ("consistent", "quartic"):
                if (label, refinement, master) in done:
                    continue
                upd = {**updates, "mesh.refinement": refinement, "contact.master_curve": master}
                start = time.perf_counter()
                r = simulate(Config().with_updates(upd))
                record = {
                    "case": label, **upd, "status": r.status, "lambda_d": r.lambda_d,
                    "height": r.height, "max_penetration": r.max_penetration,
                    "newton_iterations": r.newton_iterations, "n_dofs": r.n_dofs,
                    "wall_s": time.perf_counter() - start,
                }  # fmt: skip
                line = json.dumps(record)
                print(line, flush=True)
                if args.out is not None:
                    with args.out.open("a") as f:
                        f.write(line + "\n")


if __name__ == "__main__":
    main()
