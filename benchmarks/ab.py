"""Same-run A/B benchmark of this tree against another source tree (a redesign's baseline).

Usage: ``python benchmarks/ab.py --baseline /path/to/other/checkout`` (e.g. a
``git worktree add --detach /tmp/base <commit before>``). Each round runs, for
this tree and the baseline alternately, each in a fresh process with that tree's
``src`` first on the path: the default solve, the seed-sized solve (both after a
warm-up solve, so numba's compilation is not timed) and a 40-point master curve
on 2 worker processes. Reports the fastest of the rounds for each, the ratio
this/baseline and whether lambda_d agrees. Results go to stdout and
``benchmarks/results/ab.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

from _results import save

HERE = Path(__file__).resolve().parents[1]

_SOLVES = """
import json, time
from confiner import Config, simulate
simulate(Config().with_updates({"load.displacement": 0.05}))
out = {}
for name, updates in (("default solve", {}), ("seed-sized solve", {"mesh.preset": "seed"})):
    t = time.perf_counter()
    r = simulate(Config().with_updates(updates))
    out[name] = {"wall_s": time.perf_counter() - t, "lambda_d": r.lambda_d,
                 "iterations": r.newton_iterations, "status": r.status}
print(json.dumps(out))
"""

_CURVE = """
import json, tempfile, time
from pathlib import Path
import numpy as np
from confiner import Config
from confiner.curves._build import compute_points
ratios = [float(f"{r:.6g}") for r in np.geomspace(100.0, 0.01, 40)]
with tempfile.TemporaryDirectory() as tmp:
    t = time.perf_counter()
    points = compute_points(Config(), ratios, checkpoint=Path(tmp) / "p.jsonl", workers=2)
    wall = time.perf_counter() - t
lam = [p.get("lambda_d") for p in points]
print(json.dumps({"40-point curve": {"wall_s": wall, "lambda_d": lam,
      "iterations": sum(p.get("newton_iterations", 0) for p in points),
      "status": f"{sum(p['status'] == 'converged' for p in points)}/40 converged"}}))
"""


def _run(tree: Path, code: str) -> dict[str, dict[str, object]]:
    env = {**os.environ, "PYTHONPATH": str(tree / "src")}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tree
    )
    if out.returncode != 0:
        raise RuntimeError(f"{tree}: {out.stderr[-2000:]}")
    result: dict[str, dict[str, object]] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--baseline", type=Path, required=True, help="the other source tree")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--no-curve", action="store_true", help="skip the 40-point curve")
    args = ap.parse_args(argv)
    trees = {"this": HERE, "baseline": args.baseline.resolve()}
    runs: dict[str, dict[str, list[dict[str, object]]]] = {"this": {}, "baseline": {}}
    for round_ in range(args.rounds):
        # Alternate which tree goes first, so that drift in the machine's load is shared.
        order = ["this", "baseline"] if round_ % 2 == 0 else ["baseline", "this"]
        for label in order:
            codes = [_SOLVES] if args.no_curve else [_SOLVES, _CURVE]
            for code in codes:
                for case, row in _run(trees[label], code).items():
                    runs[label].setdefault(case, []).append(row)
                    print(label, case, round(float(row["wall_s"]), 2), flush=True)  # type: ignore[arg-type]
    table = []
    for case in runs["this"]:
        best = {k: min(runs[k][case], key=lambda r: float(r["wall_s"])) for k in trees}  # type: ignore[arg-type]
        a, b = float(best["this"]["wall_s"]), float(best["baseline"]["wall_s"])  # type: ignore[arg-type]
        same = best["this"]["lambda_d"] == best["baseline"]["lambda_d"]
        table.append({"case": case, "this_s": round(a, 2), "baseline_s": round(b, 2),
                      "ratio": round(a / b, 3), "lambda_d_identical": same,
                      "iterations": [best["this"]["iterations"], best["baseline"]["iterations"]],
                      "status": [best["this"]["status"], best["baseline"]["status"]]})  # fmt: skip
    print(f"{'case':<20} {'this s':>8} {'base s':>8} {'ratio':>6}  lambda_d identical")
    for row in table:
        print(f"{row['case']:<20} {row['this_s']:>8} {row['baseline_s']:>8} "
              f"{row['ratio']:>6}  {row['lambda_d_identical']}")  # fmt: skip
    save("ab.json", {"baseline": str(trees["baseline"]), "rounds": args.rounds, "table": table})


if __name__ == "__main__":
    main()
