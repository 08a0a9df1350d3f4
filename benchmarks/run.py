"""Benchmarks of the forward model (run with ``make bench``).

Reports wall time, Newton iterations and the time split (assembly, linear solve,
line search) for the default and the seed-sized mesh at E_cell/E_gel = 1, and the
ratio of PARDISO to SciPy SuperLU measured in the same run. Results go to stdout and
``benchmarks/results/latest.json``.
"""

from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path

from confiner import Config, __version__, simulate

CASES = [
    ("default mesh, ratio 1", {"mesh.preset": "default"}),
    (
        "default mesh, ratio 1, superlu",
        {"mesh.preset": "default", "solver.linear_solver": "superlu"},
    ),
    ("seed-sized mesh, ratio 1", {"mesh.preset": "seed"}),
    ("default mesh, ratio 0.3", {"mesh.preset": "default", "cell.modulus_ratio": 0.3}),
]


def main() -> None:
    rows = []
    for name, updates in CASES:
        r = simulate(Config().with_updates(updates))
        row = {
            "case": name,
            "status": r.status,
            "n_nodes": r.n_nodes,
            "wall_time_s": round(r.wall_time_s, 2),
            "newton_iterations": r.newton_iterations,
            "s_per_iteration": round(r.wall_time_s / max(r.newton_iterations, 1), 4),
            **{k: round(v, 2) for k, v in r.timings.items()},
            "lambda_d": r.lambda_d,
        }
        rows.append(row)
        print(json.dumps(row), flush=True)
    base = {r["case"]: r for r in rows}
    fast, slow = base["default mesh, ratio 1"], base["default mesh, ratio 1, superlu"]
    speedup = slow["linear_solve_s"] / max(fast["linear_solve_s"], 1e-9)
    print(f"linear solve, SuperLU / PARDISO time ratio (same run): {speedup:.2f}")
    meta = {
        "version": __version__,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        "python": platform.python_version(),
        "cpus": os.cpu_count(),
    }
    out = Path(__file__).parent / "results"
    out.mkdir(exist_ok=True)
    (out / "latest.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=1))


if __name__ == "__main__":
    main()
