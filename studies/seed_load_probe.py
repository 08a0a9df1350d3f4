"""Forward solves at the seed thesis's reference ratio (1.133) under larger piston travels.

Writes JSON lines to docs/data/seed_load_probe.jsonl (read by ``make study``). Usage:
``python studies/seed_load_probe.py [travel ...]`` (default 0.5 0.6 0.75 1.0).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from confiner import Config, simulate

OUT = Path(__file__).resolve().parents[1] / "docs" / "data" / "seed_load_probe.jsonl"
THESIS_RATIO = 1.1333


def main(travels: list[float]) -> None:
    rows = []
    for kinematics in ("axisymmetric", "plane_strain"):
        for travel in travels:
            r = simulate(Config().with_updates({
                "cell.modulus_ratio": THESIS_RATIO,
                "model.kinematics": kinematics,
                "load.displacement": travel,
            }))  # fmt: skip
            row = {"kinematics": kinematics, "displacement": travel, "lambda_d": r.lambda_d,
                   "piston_pressure": r.piston_pressure, "status": r.status,
                   "reason": r.reason, "wall_time_s": round(r.wall_time_s, 1)}  # fmt: skip
            print(json.dumps(row), flush=True)
            rows.append(row)
    OUT.write_text("".join(json.dumps(r) + "\n" for r in rows))


if __name__ == "__main__":
    main([float(v) for v in sys.argv[1:]] or [0.5, 0.6, 0.75, 1.0])
