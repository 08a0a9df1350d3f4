"""The pressure mode over its range: P/E_gel from just touching to the largest meaningful.

E_cell/E_gel = 100, 1 and 0.01; P/E_gel = 1e-5 (the piston just touching) and 0.2
(the gel's far-field compression P H / M about the cell's height, see
docs/culture.md), on the unit cell at spacing 2 D0 and on today's free-sided 50 D0
gel disc; coarse mesh. One JSON line per solve in ``docs/data/pressure_range.jsonl``
(resumed by key); ``--page`` prints the markdown table.

Usage: ``PYTHONPATH=src:. python studies/pressure_range.py [--page]``.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "docs" / "data" / "pressure_range.jsonl"
RATIOS = (100.0, 1.0, 0.01)
PRESSURES = (1e-5, 0.2)
MODELS = {"unit cell, spacing 2": {"geometry.cell_spacing": 2.0}, "free 50 D0 disc": {}}


def cases() -> list[dict[str, Any]]:
    return [
        {
            "model": name,
            "mesh.preset": "coarse",
            "cell.modulus_ratio": ratio,
            "load.mode": "pressure",
            "load.pressure_ratio": p,
            **extra,
        }
        for p in PRESSURES
        for ratio in RATIOS
        for name, extra in MODELS.items()
    ]


def main() -> None:
    from confiner import Config, simulate

    done = {}
    if RUNS.exists():
        done = {json.loads(line)["key"]: json.loads(line) for line in RUNS.read_text().splitlines()}
    for case in cases():
        key = json.dumps(case, sort_keys=True)
        if key in done:
            continue
        start = time.perf_counter()
        r = simulate(Config().with_updates({k: v for k, v in case.items() if k != "model"}))
        rec = {
            "key": key,
            **case,
            "status": r.status,
            "reason": r.reason,
            "lambda_d": r.lambda_d,
            "travel": r.displacement,
            "newton_iterations": r.newton_iterations,
            "wall_s": time.perf_counter() - start,
        }
        with RUNS.open("a") as fh:
            fh.write(json.dumps(rec) + "\n")
        print(json.dumps(rec), flush=True)


def page() -> str:
    rows = [json.loads(line) for line in RUNS.read_text().splitlines()]
    out = [
        "| model | E_cell/E_gel | P/E_gel | status | lambda_d | travel / D0 | Newton iterations |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(
            f"| {r['model']} | {r['cell.modulus_ratio']:g} | {r['load.pressure_ratio']:g} | "
            f"{r['status']} | {r['lambda_d']:.4f} | {r['travel']:.4f} | "
            f"{r['newton_iterations']} |"
        )
    return "\n".join(out)


if __name__ == "__main__":
    if "--page" in sys.argv:
        print(page())
    else:
        main()
