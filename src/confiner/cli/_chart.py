"""``confiner chart abacus|gel-sweep|population`` and ``confiner adaptation``."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from confiner._errors import UsageError
from confiner.cli._common import (
    add_config_options,
    add_curve_option,
    clean_json,
    curve_from_args,
    positive_float,
    positive_float_list,
    significance,
)

CHART_SUFFIXES = (".png", ".svg", ".pdf")


def _read_results(path: str, by: str | None = None) -> tuple[Any, dict[str, Any]]:
    """A results file and its provenance; ``by`` must be one of its columns."""
    from confiner.identify import read_results

    frame, provenance = read_results(path)
    if by is not None and by not in frame.columns:
        raise UsageError(
            f"--by {by}: {path} has no such column; it has {', '.join(map(repr, frame.columns))}"
        )
    return frame, provenance


def add_parser(subparsers: Any) -> None:
    """Register ``chart`` and ``adaptation``."""
    p = subparsers.add_parser(
        "chart",
        help="abacus, gel-sweep or population chart (png/svg/pdf)",
        description="Charts from the master curve; units Pa and kPa.",
    )
    p.add_argument("kind", choices=("abacus", "gel-sweep", "population", "curve"))
    p.add_argument("--out", required=True, metavar="FILE", help="image (.png, .svg, .pdf)")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    p.add_argument("--results", metavar="FILE.csv", help="identified cells to overlay / plot")
    p.add_argument(
        "--gels-kpa",
        type=positive_float_list,
        help="gel moduli, e.g. 1,5,10 (abacus default: the gels of --results, else the seed's)",
    )
    p.add_argument("--e-cell-pa", type=positive_float, help="gel-sweep: the cell modulus (Pa)")
    p.add_argument(
        "--by", help="population: grouping column (default: group, if the results have one)"
    )
    add_curve_option(p)
    add_config_options(p)
    p.set_defaults(run=run_chart)

    a = subparsers.add_parser(
        "adaptation",
        help="test whether one E_cell explains cells on several gels (seed 4.1)",
    )
    a.add_argument("results", metavar="RESULTS.csv", help="output of `confiner identify`")
    a.add_argument("--by", help="grouping column (default: group, if the results have one)")
    a.add_argument("--alpha", type=significance, default=0.05, help="significance level")
    a.add_argument("--json", action="store_true")
    a.set_defaults(run=run_adaptation)


def run_chart(args: argparse.Namespace) -> int:
    """Execute ``confiner chart``."""
    from confiner._files import check_output

    inputs = [args.results] if args.results else []
    out_path = check_output(
        args.out, inputs=inputs, force=args.force, suffixes=CHART_SUFFIXES, what="chart"
    )
    if args.kind == "population" and args.results is None:
        raise UsageError("chart population needs --results (the output of `confiner identify`)")
    if args.kind == "gel-sweep" and args.e_cell_pa is None:
        raise UsageError("chart gel-sweep needs --e-cell-pa (the cell modulus, Pa)")
    if args.kind != "population" and args.by is not None:
        raise UsageError("--by applies to chart population only")
    if args.kind != "gel-sweep" and args.e_cell_pa is not None:
        raise UsageError("--e-cell-pa applies to chart gel-sweep only")
    if args.kind in ("population", "curve") and args.gels_kpa is not None:
        raise UsageError(f"--gels-kpa does not apply to chart {args.kind}")
    cells, provenance = _read_results(args.results, args.by) if args.results else (None, {})
    from confiner import charts

    if args.kind == "population":
        assert cells is not None  # checked above: population needs --results
        by = args.by or "group"
        out = charts.plot_population(
            cells, out_path, by=by, confidence=provenance.get("confidence")
        )
    else:
        curve = curve_from_args(args)
        if args.kind == "abacus":
            out = charts.plot_abacus(curve, out_path, gels_kpa=args.gels_kpa, cells=cells)
        elif args.kind == "gel-sweep":
            gels = args.gels_kpa or charts.DEFAULT_GELS_KPA
            out = charts.plot_gel_sweep(curve, out_path, e_cell_pa=args.e_cell_pa, gels_kpa=gels)
        else:
            if cells is not None:
                raise UsageError("--results does not apply to chart curve")
            out = charts.plot_curve(curve, out_path)
    print(f"wrote {out}")
    return 0


def run_adaptation(args: argparse.Namespace) -> int:
    """Execute ``confiner adaptation``."""
    from confiner.identify import adaptation_check

    cells, _ = _read_results(args.results, args.by)
    reports = adaptation_check(cells, by=args.by or "group", alpha=args.alpha)
    if args.json:
        print(json.dumps(clean_json([r.to_dict() for r in reports])))
        return 0
    for r in reports:
        print(f"group {r.group}: {r.n_cells} cells on {r.n_gels} gels -> {r.verdict}")
        print(
            f"  single E_cell {r.e_cell_pa:.4g} Pa "
            f"(95 % {r.e_cell_low_pa:.4g}..{r.e_cell_high_pa:.4g})"
        )
        if math.isfinite(r.exponent):
            print(
                f"  E_cell ~ E_gel^b, b = {r.exponent:.3f} (95 % {r.exponent_low:.3f}.."
                f"{r.exponent_high:.3f}), p = {r.p_trend:.3g}; ANOVA p = {r.p_anova:.3g}"
            )
    return 0
