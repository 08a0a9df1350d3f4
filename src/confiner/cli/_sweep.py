"""``confiner sweep SPEC.toml --out STORE``: solve a grid of configurations."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any


def add_parser(subparsers: Any) -> None:
    """Register ``sweep``."""
    p = subparsers.add_parser(
        "sweep",
        help="solve a grid of configurations (local processes or Dask), resumable",
        description=(
            "Solve every point of the grid in SPEC.toml (axes over any configuration keys "
            "and fixed settings; see docs/sweeps.md), one load-ramp solve each. Every "
            "finished point is written to STORE at once; rerunning the same command skips "
            "the points this code commit has already computed."
        ),
    )
    p.add_argument("spec", metavar="SPEC.toml", help="grid spec")
    p.add_argument("--out", required=True, metavar="STORE", help="sweep store (JSON lines)")
    p.add_argument(
        "--workers",
        type=int,
        default=os.cpu_count() or 1,
        help="local worker processes (default: the machine's cores)",
    )
    p.add_argument(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="run on this Dask scheduler instead (needs the dask extra)",
    )
    p.add_argument(
        "--dask",
        action="store_true",
        help="run on a local Dask cluster of --workers processes (with its dashboard)",
    )
    p.add_argument(
        "--any-commit",
        action="store_true",
        help="reuse points computed by other code commits too",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``confiner sweep``."""
    from pathlib import Path

    from confiner.sweep import Grid, Store, run_sweep

    def usage(message: str) -> int:
        print(f"confiner sweep: {message}", file=sys.stderr)
        return 2

    if args.workers < 1:
        return usage(f"--workers must be >= 1, got {args.workers}; give a process count")
    out = Path(args.out)
    if out.resolve() == Path(args.spec).resolve():
        return usage(f"--out {args.out} is the grid spec itself; give another store file")
    if out.is_dir():
        return usage(f"--out {args.out} is a folder; give a store file, e.g. sweep.jsonl")
    scan = Store(out).scan()
    if scan.corrupt and not scan.rows:
        return usage(
            f"{args.out} is not a sweep store ({len(scan.corrupt)} unreadable lines); "
            "give a new file or an existing store"
        )
    grid = Grid.from_toml(args.spec)
    executor = None
    if args.dask and args.scheduler is None:
        from confiner.sweep import DaskExecutor

        executor = DaskExecutor.local(args.workers)
    try:
        result = run_sweep(
            grid,
            out,
            executor=executor,
            workers=args.workers,
            scheduler=args.scheduler,
            any_commit=args.any_commit,
            progress=not args.quiet,
        )
    except KeyboardInterrupt:
        done = len(Store(out).rows())
        print(
            f"confiner sweep: interrupted; {args.out} keeps {done} finished points; "
            "rerun the same command to resume",
            file=sys.stderr,
        )
        return 130
    except OSError as exc:
        where = args.scheduler or "the local workers"
        return usage(f"cannot run on {where}: {exc}")
    finally:
        if executor is not None:
            executor.close()
    counts = result.status_counts()
    print(
        f"wrote {args.out}: {len(result.entries)} points ({result.computed} computed, "
        f"{result.reused} from the store, {result.corrupt} damaged lines) {counts}"
    )
    return 0 if counts.get("converged", 0) else 1
