"""``confiner report``: one self-contained HTML page from a results file."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from confiner.cli._common import fraction


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "report",
        help="HTML report of identified cells: inputs, assumptions, results, charts, provenance",
        description=(
            "Write one self-contained HTML page (charts embedded, no external files) from "
            "the results of `confiner identify`: inputs with SHA-256, the master curve's "
            "assumptions, statuses, the results table, the abacus and population charts, "
            "the comparison of conditions (group column; mixed model with dish/experiment), "
            "the adaptation check (two gels or more) and the provenance of each number."
        ),
    )
    p.add_argument(
        "results", metavar="RESULTS", help="output of `confiner identify` (csv/tsv/xlsx)"
    )
    p.add_argument(
        "--out", metavar="FILE.html", help="the page (default: RESULTS name + .report.html)"
    )
    p.add_argument("--curve", metavar="FILE.tsv", help="master curve, if not a shipped one")
    p.add_argument("--by", default="group", help="grouping column")
    p.add_argument("--replicate", metavar="COL", help="replicate column (default: dish/experiment)")
    p.add_argument("--reference", metavar="NAME", help="reference group (default: first)")
    p.add_argument("--confidence", type=fraction, default=0.95, help="interval level")
    p.add_argument("--title", help="page title")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``confiner report``; returns the exit code."""
    results = Path(args.results)
    out = Path(args.out) if args.out else results.with_name(results.name + ".report.html")
    from confiner._files import check_output

    check_output(
        out,
        inputs=[results, *([args.curve] if args.curve else [])],
        force=args.force,
        suffixes=(".html", ".htm"),
        what="report",
    )
    from confiner.identify import read_results
    from confiner.report import build_report

    frame, provenance = read_results(results)
    from confiner.cli._common import load_curve

    curve = load_curve(args.curve) if args.curve else None
    page = build_report(
        frame,
        provenance,
        out,
        curve,
        results_path=results,
        by=args.by,
        replicate=args.replicate,
        reference=args.reference,
        confidence=args.confidence,
        title=args.title,
    )
    print(f"wrote {page}")
    return 0
