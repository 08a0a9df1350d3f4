"""``confiner compare``: E_cell of conditions against a reference (ln E statistics)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from confiner.cli._common import clean_json, fraction

CHART_SUFFIXES = (".png", ".svg", ".pdf")


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "compare",
        help="compare E_cell between conditions (Welch on ln E, Hedges' g, mixed model)",
        description=(
            "Compare the identified cells of each group with a reference group: geometric "
            "means with intervals, their ratio, the Welch t-test on ln E, Hedges' g and the "
            "Mann-Whitney test (Holm-adjusted for more than two groups); with a dish or "
            "experiment column, a mixed model with a random intercept per replicate "
            "(needs statsmodels: pip install 'confiner[stats]'). Cells whose status is not "
            "ok are left out and counted."
        ),
    )
    p.add_argument(
        "results", metavar="RESULTS", help="output of `confiner identify` (csv/tsv/xlsx)"
    )
    p.add_argument("--by", default="group", help="grouping column")
    p.add_argument(
        "--replicate",
        metavar="COL",
        help="replicate column (default: dish or experiment when present)",
    )
    p.add_argument(
        "--reference", metavar="NAME", help="reference group (default: first in natural order)"
    )
    p.add_argument("--confidence", type=fraction, default=0.95, help="interval level")
    p.add_argument("--chart", metavar="FILE.png", help="comparison chart (.png, .svg, .pdf)")
    p.add_argument("--force", action="store_true", help="replace an existing --chart file")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``confiner compare``; returns the exit code."""
    from confiner._files import check_output

    if args.chart:
        check_output(
            args.chart,
            inputs=[args.results],
            force=args.force,
            suffixes=CHART_SUFFIXES,
            what="chart",
        )
    from confiner.identify import compare_groups, read_results

    frame, _ = read_results(args.results)
    if not (frame["status"].astype(str).str.split(":").str[0].str.strip() == "ok").any():
        print(
            f"confiner compare: {args.results}: no cell has status ok; nothing to compare",
            file=sys.stderr,
        )
        return 1
    cmp = compare_groups(
        frame,
        by=args.by,
        replicate=args.replicate,
        reference=args.reference,
        confidence=args.confidence,
    )
    chart = None
    if args.chart:
        from confiner.charts import plot_comparison

        chart = plot_comparison(frame, args.chart, by=args.by, comparison=cmp)
    if args.json:
        data = cmp.to_dict()
        if chart is not None:
            data["chart"] = str(chart)
        print(json.dumps(clean_json(data)))
        return 0
    _print(cmp)
    if chart is not None:
        print(f"wrote {chart}")
    return 0


def _print(cmp: Any) -> None:
    level = f"{cmp.confidence:.0%}"
    print(f"{cmp.n_used} cells by {cmp.by!r}; {cmp.excluded_text()}; intervals {level}")
    for g in cmp.groups:
        print(
            f"  {g.group}: n = {g.n}, geometric mean {g.geometric_mean_pa:.4g} Pa "
            f"[{g.geometric_mean_low_pa:.4g}, {g.geometric_mean_high_pa:.4g}], median "
            f"{g.median_pa:.4g} Pa, log-SD {g.log_sd:.3f}"
        )
    holm = " (Holm)" if cmp.holm else ""
    for c in cmp.contrasts:
        print(
            f"  {c.group} / {c.reference}: ratio {c.ratio:.3g} [{c.ratio_low:.3g}, "
            f"{c.ratio_high:.3g}], Welch p{holm} = {c.p_welch_holm:.3g}, Hedges' g "
            f"{c.hedges_g:.3g} [{c.hedges_g_low:.3g}, {c.hedges_g_high:.3g}], "
            f"Mann-Whitney p{holm} = {c.p_mann_whitney_holm:.3g}"
        )
    m = cmp.mixed
    if m is not None:
        if m.contrasts:
            print(f"  {m.method} ({m.replicate}, {m.df:g} df):")
            for c in m.contrasts:
                print(
                    f"    {c.group} / {c.reference}: ratio {c.ratio:.3g} [{c.ratio_low:.3g}, "
                    f"{c.ratio_high:.3g}], p{holm} = {c.p_value_holm:.3g}"
                )
        if m.note:
            print(f"  {m.note}")
