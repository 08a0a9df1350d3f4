"""``confiner chart abacus|gel-sweep|population`` and ``confiner adaptation``."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from confiner.cli._common import (
    add_config_options,
    add_curve_option,
    clean_json,
    curve_from_args,
    float_list,
)


def _read_results(path: str) -> Any:
    import pandas as pd

    sep = "\t" if path.lower().endswith((".tsv", ".txt")) else ","
    if path.lower().endswith((".xlsx", ".xlsm")):
        return pd.read_excel(path, sheet_name="results")
    return pd.read_csv(path, sep=sep, comment="#")


def add_parser(subparsers: Any) -> None:
    """Register ``chart`` and ``adaptation``."""
    p = subparsers.add_parser(
        "chart",
        help="abacus, gel-sweep or population chart (png/svg/pdf)",
        description="Charts from the master curve; units Pa and kPa.",
    )
    p.add_argument("kind", choices=("abacus", "gel-sweep", "population", "curve"))
    p.add_argument("--out", required=True, metavar="FILE", help="image (.png, .svg, .pdf)")
    p.add_argument("--results", metavar="FILE.csv", help="identified cells to overlay / plot")
    p.add_argument("--gels-kpa", type=float_list, help="gel moduli, e.g. 1,5,10,15,20,25,30")
    p.add_argument("--e-cell-pa", type=float, help="gel-sweep: the cell modulus (Pa)")
    p.add_argument("--by", default="group", help="population: grouping column")
    add_curve_option(p)
    add_config_options(p)
    p.set_defaults(run=run_chart)

    a = subparsers.add_parser(
        "adaptation",
        help="test whether one E_cell explains cells on several gels (seed 4.1)",
    )
    a.add_argument("results", metavar="RESULTS.csv", help="output of `confiner identify`")
    a.add_argument("--by", default="group", help="grouping column (default: group)")
    a.add_argument("--alpha", type=float, default=0.05, help="significance level")
    a.add_argument("--json", action="store_true")
    a.set_defaults(run=run_adaptation)


def run_chart(args: argparse.Namespace) -> int:
    """Execute ``confiner chart``."""
    from confiner import charts

    cells = _read_results(args.results) if args.results else None
    if args.kind == "population":
        if cells is None:
            print("confiner chart population: --results is required", file=sys.stderr)
            return 2
        out = charts.plot_population(cells, args.out, by=args.by)
    else:
        curve = curve_from_args(args)
        if args.kind == "abacus":
            gels = args.gels_kpa or charts.DEFAULT_GELS_KPA
            out = charts.plot_abacus(curve, args.out, gels_kpa=gels, cells=cells)
        elif args.kind == "gel-sweep":
            if args.e_cell_pa is None:
                print("confiner chart gel-sweep: --e-cell-pa is required", file=sys.stderr)
                return 2
            gels = args.gels_kpa or charts.DEFAULT_GELS_KPA
            out = charts.plot_gel_sweep(curve, args.out, e_cell_pa=args.e_cell_pa, gels_kpa=gels)
        else:
            out = charts.plot_curve(curve, args.out)
    print(f"wrote {out}")
    return 0


def run_adaptation(args: argparse.Namespace) -> int:
    """Execute ``confiner adaptation``."""
    from confiner.identify import adaptation_check

    reports = adaptation_check(_read_results(args.results), by=args.by, alpha=args.alpha)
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
