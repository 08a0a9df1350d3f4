"""confiner against CalculiX on the same small model, ratio by ratio.

Usage: ``python studies/calculix_crosscheck.py [ratio ...]`` (default 10 1 0.5 0.3 0.1).
Needs ``ccx`` (Debian package calculix-ccx). Writes JSON lines to
docs/data/calculix_runs.jsonl: lambda_d, height and piston force of both codes and
their wall times. Each CalculiX run is capped at 20 minutes; a run that does not
finish is recorded with CalculiX's last message.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import tempfile
from pathlib import Path

from confiner import simulate
from confiner.verify import ccx_available, run_calculix
from tests.conftest import small_config

OUT = Path(__file__).resolve().parents[1] / "docs" / "data" / "calculix_runs.jsonl"


def main(ratios: list[float]) -> None:
    if not ccx_available():
        sys.exit("ccx not found: apt-get install calculix-ccx")
    with OUT.open("w") as fh:
        for ratio in ratios:
            config = small_config(**{"cell.modulus_ratio": ratio})
            ours = simulate(config)
            with tempfile.TemporaryDirectory() as tmp:
                try:
                    theirs = run_calculix(config, Path(tmp), timeout=1200)
                    ccx = dataclasses.asdict(theirs)
                except Exception as exc:  # timeout or crash: recorded, not hidden
                    ccx = {"converged": False, "message": f"{type(exc).__name__}: {exc}"}
            row = {
                "ratio": ratio,
                "confiner": {
                    "status": ours.status,
                    "lambda_d": ours.lambda_d,
                    "height": ours.height,
                    "piston_force": ours.piston_force,
                    "wall_time_s": ours.wall_time_s,
                },
                "calculix": ccx,
            }
            print(json.dumps(row), flush=True)
            fh.write(json.dumps(row) + "\n")
            fh.flush()


if __name__ == "__main__":
    main([float(v) for v in sys.argv[1:]] or [10.0, 1.0, 0.5, 0.3, 0.1])
