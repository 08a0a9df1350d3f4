"""Benchmark of the sweep engine (``python benchmarks/sweep.py``; ~2-3 min on 2 cores).

1. Speed-up of 2 worker processes over 1 on a grid of real forward solves (every
   point its own load ramp; both runs in worker processes with the worker
   settings, so they differ only in the number of workers), and the same grid on
   a 2-worker Dask ``LocalCluster`` (cluster start-up timed separately). The runs
   alternate (``--repeat``) and each reports the load average and how busy its
   workers were (the sum of the task times over workers x wall time): on a machine
   shared with other work the speed-up is bounded by the cores left, the busy
   fraction shows whether the engine kept its workers fed.
2. Per-task overhead of each path: many tasks whose solve returns at once, so the
   wall time per task is the engine's own cost (submission, transfer, the store's
   fsync-ed write, the progress book-keeping).

Results go to stdout and ``benchmarks/results/sweep.json``; the figures quoted in
``docs/sweeps.md`` come from this script.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from _results import save

from confiner.sweep import Grid, LocalExecutor, run_sweep


def instant(config_data: dict[str, Any]) -> dict[str, Any]:
    """A point that costs nothing: the engine's overhead alone."""
    return {"status": "converged", "reason": "benchmark", "lambda_d": 1.0}


def _timed(grid: Grid, store: Path, **options: Any) -> tuple[float, Any]:
    start = time.perf_counter()
    result = run_sweep(grid, store, progress=False, **options)
    return time.perf_counter() - start, result


def _run(grid: Grid, store: Path, workers: int, **options: Any) -> dict[str, Any]:
    """One timed sweep from an empty store, with its load and busy fraction."""
    load = os.getloadavg()[0]
    wall, result = _timed(grid, store, **options)
    task_s = sum(e["timings"]["task_s"] for e in result.entries)
    return {
        "wall_s": round(wall, 2),
        "sum_task_s": round(task_s, 2),
        "busy": round(task_s / (workers * wall), 3),
        "load_before": round(load, 2),
        "lambda_d": [e["lambda_d"] for e in result.entries],
    }


def _without_lambda(run: dict[str, Any]) -> dict[str, Any]:
    return {name: value for name, value in run.items() if name != "lambda_d"}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--points", type=int, default=6, help="real solves in the speed-up grid")
    ap.add_argument("--repeat", type=int, default=2, help="alternating runs of each variant")
    ap.add_argument("--tasks", type=int, default=200, help="instant tasks for the overhead")
    ap.add_argument("--no-dask", action="store_true", help="only the local path")
    args = ap.parse_args(argv)
    ratios = [round(10 ** (1 - 2 * i / max(args.points - 1, 1)), 6) for i in range(args.points)]
    solves = Grid(axes={"cell.modulus_ratio": ratios}, fixed={"mesh.preset": "coarse"})
    instants = Grid(axes={"cell.modulus_ratio": [1.0 + i for i in range(args.tasks)]})
    summary: dict[str, Any] = {"points": args.points, "tasks": args.tasks}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        # Warm the numba cache of the machine (compiled once, loaded by every worker).
        run_sweep(Grid(points=[{"cell.modulus_ratio": 1.0, "mesh.preset": "coarse"}]),
                  folder / "warm.jsonl", progress=False)  # fmt: skip
        runs: dict[str, list[dict[str, Any]]] = {"1": [], "2": []}
        for i in range(args.repeat):
            runs["1"].append(_run(solves, folder / f"w1-{i}.jsonl", 1,
                                  executor=LocalExecutor(1, processes=True)))  # fmt: skip
            runs["2"].append(_run(solves, folder / f"w2-{i}.jsonl", 2, executor=LocalExecutor(2)))
        one = statistics.median(r["wall_s"] for r in runs["1"])
        two = statistics.median(r["wall_s"] for r in runs["2"])
        reference = runs["1"][0]["lambda_d"]
        summary["local"] = {
            "1_worker_s": one,
            "2_workers_s": two,
            "speedup": round(one / two, 2),
            "same_lambda_d": all(r["lambda_d"] == reference for v in runs.values() for r in v),
            "runs": {k: [_without_lambda(r) for r in v] for k, v in runs.items()},
        }
        overhead_local, _ = _timed(
            instants, folder / "i-local.jsonl", executor=LocalExecutor(2), solve=instant
        )
        summary["overhead_ms_per_task"] = {"local": round(1e3 * overhead_local / args.tasks, 2)}
        if not args.no_dask:
            from distributed import Client

            from confiner.sweep._dask import local_cluster

            start = time.perf_counter()
            with local_cluster(2, dashboard_address=None) as cluster, Client(cluster) as client:
                startup = time.perf_counter() - start
                # Each Dask worker is a fresh process: load its kernels outside the timing.
                run_sweep(
                    Grid(axes={"cell.modulus_ratio": [2.0, 0.5], "mesh.preset": ["coarse"]}),
                    folder / "warm-dask.jsonl",
                    executor=client,
                    progress=False,
                )
                dask = _run(solves, folder / "dask.jsonl", 2, executor=client)
                overhead_dask, _ = _timed(
                    instants, folder / "i-dask.jsonl", executor=client, solve=instant
                )
            summary["dask"] = {
                "cluster_start_s": round(startup, 2),
                "2_workers_s": dask["wall_s"],
                "speedup_over_1_local_worker": round(one / dask["wall_s"], 2),
                "same_lambda_d": dask.pop("lambda_d") == reference,
                "run": dask,
            }
            summary["overhead_ms_per_task"]["dask"] = round(1e3 * overhead_dask / args.tasks, 2)
    print(json.dumps(summary, indent=1))
    save("sweep.json", summary)


if __name__ == "__main__":
    main()
