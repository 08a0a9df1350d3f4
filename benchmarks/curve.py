"""Benchmark of a master-curve build (run with ``make bench-curve``; ~1.5 min on 2 cores).

Issue 2 asks for a 40-ratio master curve, each point on its own load ramp, in at
most 3 minutes on 2 cores. This builds that curve for the default configuration
(E_cell/E_gel = 100 down to 0.01, log-spaced) with 2 worker processes, from an
empty checkpoint, and reports the wall time, the worker time per point and the
Newton iterations. Results go to stdout and ``benchmarks/results/curve.json``.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import numpy as np
from _results import save

from confiner import Config
from confiner.curves._build import compute_points


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--points", type=int, default=40)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="curve.json", help="results file in benchmarks/results/")
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="configuration update, e.g. mesh.gel_layout=tensor (the baseline of confiner <= 0.2)",
    )
    args = ap.parse_args(argv)
    config = Config().with_updates(dict(item.split("=", 1) for item in args.set))
    ratios = [float(f"{r:.6g}") for r in np.geomspace(100.0, 0.01, args.points)]
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        points = compute_points(
            config, ratios, checkpoint=Path(tmp) / "points.jsonl", workers=args.workers
        )
        wall = time.perf_counter() - start
    statuses = [p["status"] for p in points]
    worker_s = [p.get("wall_time_s", float("nan")) for p in points]
    iterations = [p.get("newton_iterations", 0) for p in points]
    summary = {
        "points": len(points),
        "updates": args.set,
        "workers": args.workers,
        "wall_time_s": round(wall, 1),
        "converged": statuses.count("converged"),
        "worker_time_s": round(float(np.nansum(worker_s)), 1),
        "newton_iterations": int(sum(iterations)),
        "slowest": sorted(
            (
                {
                    "ratio": p["ratio"],
                    "wall_time_s": round(p.get("wall_time_s", 0.0), 1),
                    "newton_iterations": p.get("newton_iterations", 0),
                }
                for p in points
            ),
            key=lambda p: -p["wall_time_s"],
        )[:5],
    }
    print(json.dumps(summary, indent=1))
    # Every point, for branch comparisons between runs (lambda_d and energy).
    per_point = [
        {k: p.get(k) for k in ("ratio", "status", "lambda_d", "energy", "newton_iterations")}
        for p in points
    ]
    save(args.out, {"summary": summary, "points": per_point})


if __name__ == "__main__":
    main()
