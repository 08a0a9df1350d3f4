"""``python -m confiner.verify``: run the verification tests and studies, write the report.

Used by ``make verify``. Steps: (1) the test suite's verification checks (unit and
verification tests, slow ones included) with their figures logged; (2) every study
case (mesh, load steps, tolerances, contact parameters, kinematics/shape, and the
CalculiX cross-check when ``ccx`` is installed) in parallel worker processes,
checkpointed per commit; (3) ``docs/verification.md`` rendered from (1) and (2).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from confiner._version import __version__
from confiner.verify._calculix import ccx_available
from confiner.verify._report import render_report
from confiner.verify._studies import Case, all_cases, calculix_cases, load_runs, run_cases


def _commit() -> str:
    from confiner._provenance import git_commit

    commit = git_commit()
    sha, dirty = commit.removesuffix("+dirty"), commit.endswith("+dirty")
    return sha[:7] + ("-dirty" if dirty else "")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m confiner.verify", description=__doc__)
    ap.add_argument("--out", default="docs/verification.md")
    ap.add_argument("--data", default="docs/data/verification")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--skip-tests", action="store_true", help="reuse the last checks log")
    ap.add_argument(
        "--render-only",
        action="store_true",
        help="only re-render the page from the last run's data (meta.json, checks, runs)",
    )
    ap.add_argument(
        "--studies-commit",
        nargs="+",
        default=[],
        help="also reuse converged study rows computed at these commits (the page names "
        "them and lists the source files changed since)",
    )
    args = ap.parse_args(argv)
    start = time.perf_counter()
    data = Path(args.data)
    data.mkdir(parents=True, exist_ok=True)
    checks = data / "checks.jsonl"
    if args.render_only:
        last = json.loads((data / "meta.json").read_text())
        runs = load_runs(data / "runs.jsonl", last["commit"], last.get("studies_commit"))
        _write(args.out, last, checks, runs)
        return 0
    commit = _commit()
    if not args.skip_tests:
        checks.unlink(missing_ok=True)
        cmd = [sys.executable, "-m", "pytest", "tests/unit", "tests/verification", "-q",
               "-m", "slow or not slow", "-k", "not calculix"]  # fmt: skip
        print("verify: running", " ".join(cmd), flush=True)
        subprocess.run(cmd, env={**os.environ, "CONFINER_VERIFY_LOG": str(checks)}, check=False)
    cases = all_cases() + (calculix_cases() if ccx_available() else [])

    def progress(case: Case, row: dict[str, Any]) -> None:
        print(f"verify: {case.study} {case.label} ratio {case.ratio:g}: {row.get('status')}"
              f" lambda_d {row.get('lambda_d')} ({row.get('wall_time_s', 0):.0f} s)",
              flush=True)  # fmt: skip

    print(f"verify: {len(cases)} study cases on {args.workers} workers (commit {commit})")
    runs = run_cases(cases, data / "runs.jsonl", workers=args.workers, commit=commit,
                     reuse_commit=args.studies_commit, progress=progress)  # fmt: skip
    meta: dict[str, Any] = {
        "commit": commit,
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "machine": f"{os.cpu_count()} cores, {platform.machine()}, "
        f"Python {platform.python_version()}",
        "version": __version__,
        "wall_time_min": (time.perf_counter() - start) / 60.0,
    }
    if args.studies_commit:
        meta["studies_commit"] = args.studies_commit
        oldest = args.studies_commit[0].removesuffix("-dirty")
        meta["changed_since"] = subprocess.run(
            ["git", "diff", "--name-only", oldest, "HEAD", "--", "src/confiner"],
            capture_output=True, text=True,
        ).stdout.split()  # fmt: skip
    (data / "meta.json").write_text(json.dumps(meta, indent=1))
    failed = _write(args.out, meta, checks, runs)
    print(f"verify: wrote {args.out} in {meta['wall_time_min']:.1f} min")
    return 1 if failed else 0


def _write(out: str, meta: dict[str, Any], checks: Path, runs: dict[str, dict[str, Any]]) -> int:
    """Render the page; returns the number of failed tests in the checks log."""
    log = (
        [json.loads(x) for x in checks.read_text().splitlines() if x.strip()]
        if checks.exists()
        else []
    )
    calculix = {c.key: runs[c.key] for c in calculix_cases() if c.key in runs}
    Path(out).write_text(render_report(meta, log, runs, calculix))
    return sum(1 for e in log if e.get("kind") == "outcome" and e.get("outcome") == "failed")


if __name__ == "__main__":
    raise SystemExit(main())
