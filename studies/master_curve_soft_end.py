"""The shipped surfaces' failed and invalid points, rerun with today's contact options.

Issue 20: the axisymmetric pressure surfaces of confiner 0.3 failed at 8 points (the
soft hemisphere at E_cell/E_gel = 0.1, P/E_gel = 0.05; the soft sphere at 0.1 from
P/E_gel = 0.02 and at 0.215 from 0.07), and the plane-strain sphere's P/E_gel = 0.03
column was invalid (the gel's long edges sagging below the glass between its glass
points). Each point is solved with the default master curve (the quartic, whose load
split scallops a soft cell) and with ``contact.master_curve = "consistent"``; the gel
is held at its Bernstein control points in both. One JSON line per solve.

    python studies/master_curve_soft_end.py --out docs/data/master_curve_soft_end.jsonl
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from _hex3d_record import append_record, solve_record

from confiner import Config

PRESSURE = {"load.mode": "pressure", "geometry.lateral": "roller"}
SPHERE = {"geometry.cell_shape": "suspended_sphere"}
PLANE = {"model.kinematics": "plane_strain"}
#: (label, updates): the points the shipped surfaces hold as failed or invalid.
CASES = [
    ("axisymmetric hemisphere", {}, 0.1, 0.05),
    *[("axisymmetric sphere", SPHERE, 0.1, p) for p in (0.02, 0.03, 0.05, 0.07, 0.1)],
    *[("axisymmetric sphere", SPHERE, 0.215443, p) for p in (0.07, 0.1)],
    *[
        ("plane-strain sphere", {**SPHERE, **PLANE}, r, 0.03)
        for r in (0.681292, 1.0, 1.4678, 2.15443, 4.64159)
    ],
]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--master", nargs="+", default=["quartic", "consistent"])
    parser.add_argument("--case", default="", help="only the cases whose label contains this")
    args = parser.parse_args()
    done = set()
    if args.out is not None and args.out.exists():
        for line in args.out.read_text().splitlines():
            r = json.loads(line)
            done.add((r["case"], r["modulus_ratio"], r["pressure_ratio"], r["master_curve"]))
    for label, updates, ratio, pressure in CASES:
        if args.case not in label:
            continue
        for master in args.master:
            if (label, ratio, pressure, master) in done:
                continue
            config = Config().with_updates({
                **PRESSURE, **updates, "cell.modulus_ratio": ratio,
                "load.pressure_ratio": pressure, "contact.master_curve": master,
            })  # fmt: skip
            record = solve_record(
                config, case=label, modulus_ratio=ratio, pressure_ratio=pressure,
                master_curve=master,
            )  # fmt: skip
            append_record(record, args.out)


if __name__ == "__main__":
    main()
