"""``confiner identify``: cell moduli from measured diameters (one cell or a table)."""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from typing import Any

from confiner.cli._common import (
    add_config_options,
    add_curve_option,
    clean_json,
    config_from_args,
    curve_from_args,
)


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "identify",
        help="cell modulus from diameters: one cell or a CSV/TSV/Excel table",
        description=(
            "Identify E_cell from the initial and confined diameters and the gel modulus. "
            "Give a measurement table (columns cell_id, d0_um, df_um, e_gel_kpa; optional "
            "sigma_d_um, sigma_e_gel_rel, group, pressure_kpa) or one cell with --d0-um, "
            "--df-um and --e-gel-kpa. Uses the master curve (instant); --exact runs forward "
            "FE solves for one cell instead."
        ),
    )
    p.add_argument("table", nargs="?", metavar="MEASUREMENTS", help="CSV, TSV or Excel file")
    p.add_argument("--out", metavar="FILE", help="results table (.csv, .tsv or .xlsx)")
    p.add_argument("--d0-um", type=float, help="initial diameter (µm), one cell")
    p.add_argument("--df-um", type=float, help="confined diameter (µm), one cell")
    p.add_argument("--e-gel-kpa", type=float, help="gel Young's modulus (kPa), one cell")
    p.add_argument("--sigma-d-um", type=float, default=0.0, help="diameter uncertainty (µm)")
    p.add_argument(
        "--sigma-e-gel-rel", type=float, default=0.0, help="relative gel-modulus uncertainty"
    )
    p.add_argument("--exact", action="store_true", help="one cell: forward FE solves (slow)")
    p.add_argument("--lambda-tol", type=float, default=1e-4, help="--exact: tolerance on lambda_d")
    p.add_argument("--method", choices=("delta", "monte_carlo"), default="delta")
    p.add_argument("--samples", type=int, default=2000, help="Monte Carlo samples per cell")
    p.add_argument("--confidence", type=float, default=0.95, help="interval level")
    p.add_argument("--extrapolate", action="store_true", help="extrapolate beyond the table")
    p.add_argument(
        "--map",
        metavar="SOURCE=COLUMN",
        action="append",
        default=[],
        help="rename an input column, e.g. --map Feret_0=d0_um (repeatable)",
    )
    p.add_argument(
        "--imagej",
        action="store_true",
        help="ImageJ/Fiji mapping: Label->cell_id, Feret_0->d0_um, Feret_f->df_um",
    )
    p.add_argument("--sheet", default=0, help="Excel sheet name or index")
    p.add_argument(
        "--diameter-scale",
        type=float,
        default=1.0,
        help="multiply diameters by this to get µm (e.g. µm per pixel)",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    add_curve_option(p)
    add_config_options(p)
    p.set_defaults(run=run)


def _column_map(args: argparse.Namespace) -> dict[str, str]:
    from confiner.identify import IMAGEJ_MAPPING

    mapping = dict(IMAGEJ_MAPPING) if args.imagej else {}
    for item in args.map:
        source, sep, target = item.partition("=")
        if not sep or not source or not target:
            raise SystemExit(f"confiner identify: --map expects SOURCE=COLUMN, got {item!r}")
        mapping[source.strip()] = target.strip()
    return mapping


def _options(args: argparse.Namespace) -> dict[str, Any]:
    return {
        "method": args.method,
        "n_samples": args.samples,
        "confidence": args.confidence,
        "extrapolate": args.extrapolate,
    }


def run(args: argparse.Namespace) -> int:
    """Execute ``confiner identify``; returns the exit code."""
    from confiner.identify import identify_file

    single = (args.d0_um, args.df_um, args.e_gel_kpa)
    if args.table is None:
        if any(v is None for v in single):
            print(
                "confiner identify: give a measurement table, or --d0-um, --df-um and "
                "--e-gel-kpa for one cell",
                file=sys.stderr,
            )
            return 2
        return _run_single(args)
    curve = curve_from_args(args)
    sheet: str | int = int(args.sheet) if str(args.sheet).isdigit() else args.sheet
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # out-of-range rows are reported per row
        frame, report = identify_file(
            args.table,
            args.out,
            curve=curve,
            column_map=_column_map(args),
            sheet=sheet,
            diameter_scale=args.diameter_scale,
            **_options(args),
        )
    summary = {"rows": report.n_rows, "counts": report.counts, "table_id": curve.table_id}
    if report.output is not None:
        summary["output"] = str(report.output)
    if args.json:
        print(json.dumps(clean_json(summary)))
    else:
        counts = ", ".join(f"{v} {k}" for k, v in sorted(report.counts.items()))
        print(f"{report.n_rows} rows: {counts} (table {curve.table_id})")
        if report.output is not None:
            print(f"wrote {report.output}")
        else:
            cols = ["cell_id", "lambda_d", "e_cell_pa", "e_cell_low_pa", "e_cell_high_pa", "status"]
            print(frame[cols].to_string(index=False, float_format=lambda v: f"{v:.5g}"))
    return 0


def _run_single(args: argparse.Namespace) -> int:
    from confiner.identify import identify_cells, identify_one

    if args.exact:
        config = config_from_args(args)
        curve = None
        if args.curve:
            from confiner.curves import MasterCurve

            curve = MasterCurve.load(args.curve)

        def progress(entry: dict[str, Any]) -> None:
            if not args.json:
                print(
                    f"  E_cell/E_gel {entry['ratio']:.6g}: lambda_d {entry['lambda_d']:.6f} "
                    f"({entry['status']}, {entry['wall_time_s']:.1f} s)",
                    file=sys.stderr,
                )

        res = identify_one(
            args.d0_um,
            args.df_um,
            args.e_gel_kpa,
            config=config,
            curve=curve,
            lambda_tol=args.lambda_tol,
            progress=progress,
        )
        data: dict[str, Any] = {
            "status": res.status,
            "reason": res.reason,
            "lambda_d_target": res.lambda_d_target,
            "lambda_d": res.lambda_d,
            "e_cell_pa": res.e_cell_pa,
            "modulus_ratio": res.modulus_ratio,
            "forward_solves": res.n_solves,
            "bisection_solves_estimate": res.bisection_solves_estimate,
            "wall_time_s": res.wall_time_s,
        }
        ok = res.status == "ok"
    else:
        curve = curve_from_args(args)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ident = identify_cells(
                args.d0_um,
                args.df_um,
                args.e_gel_kpa,
                sigma_d_um=args.sigma_d_um,
                sigma_e_gel_rel=args.sigma_e_gel_rel,
                curve=curve,
                **_options(args),
            )
        data = {
            k: (v[0].item() if hasattr(v[0], "item") else v[0]) for k, v in ident.columns().items()
        }
        data["modulus_ratio"] = float(ident.modulus_ratio[0])
        data["table_id"] = curve.table_id
        ok = data["status"] == "ok"
    if args.json:
        print(json.dumps(clean_json(data)))
    else:
        width = max(map(len, data))
        for key, value in data.items():
            text = f"{value:.6g}" if isinstance(value, float) else str(value)
            print(f"{key:<{width}}  {text}")
    return 0 if ok else 1
