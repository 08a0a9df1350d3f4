"""``confiner example``: a copy of the shipped synthetic experiment to try the workflow on."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "example",
        help="write the shipped synthetic example experiment (a measurement table) to a file",
        description=(
            "Write the shipped example measurement table: 36 synthetic cells (control and "
            "blebbistatin, 3 dishes each, gels of 5 and 15 kPa, one row with Df missing), "
            "made from known moduli through the shipped master curve. It is not real data."
        ),
    )
    p.add_argument(
        "--out", default="example_experiment.csv", metavar="FILE.csv", help="where to write it"
    )
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``confiner example``."""
    from confiner._files import check_output, write_atomic
    from confiner.data import example_experiment, example_experiment_description

    out = check_output(args.out, force=args.force, suffixes=(".csv",), what="measurement table")
    write_atomic(out, example_experiment().read_bytes())
    about = json.loads(example_experiment_description().read_text(encoding="utf-8"))
    print(f"wrote {out}. {about['what']}")
    print(f"next: confiner identify {out} --out results.csv", file=sys.stderr)
    return 0
