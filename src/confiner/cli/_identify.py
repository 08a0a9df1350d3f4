"""``confiner identify``: cell moduli from measured diameters (one cell or a table)."""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path
from typing import Any

from confiner._errors import UsageError
from confiner.cli._common import (
    add_config_options,
    add_curve_option,
    clean_json,
    config_from_args,
    curve_from_args,
    fraction,
    load_curve,
    non_negative_float,
    positive_float,
    positive_int,
)

FIJI_DIAMETERS = ("Feret", "MinFeret", "ellipse", "area")
MAX_LISTED = 10
"""Rows with problems listed on stderr before "... and N more"."""


def _frames(text: str) -> tuple[int, int]:
    parts = [p.strip() for p in text.split(",")]
    try:
        values = tuple(int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected two slice numbers like 1,2, got {text!r}"
        ) from None
    if len(values) != 2 or values[0] == values[1]:
        raise argparse.ArgumentTypeError(
            f"expected two different slice numbers like 1,2, got {text!r}"
        )
    return values[0], values[1]


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "identify",
        help="cell modulus from diameters: one cell or a CSV/TSV/Excel/Fiji table",
        description=(
            "Identify E_cell (Pa) from the initial and confined diameters (µm) and the gel "
            "modulus (kPa). Give a measurement table (columns cell_id, d0_um, df_um, "
            "e_gel_kpa; for an elongated cell d0_major_um, d0_minor_um, df_major_um, "
            "df_minor_um instead of d0_um, df_um; optional sigma_d_um, sigma_e_gel_rel, "
            "group, dish, pressure_kpa, h0_um; any other columns are kept) or a Fiji "
            "Results export (one row per object per slice; --fiji-diameter ellipse reads "
            "Major and Minor as an elongated cell's axes), "
            "or one cell with --d0-um, --df-um and --e-gel-kpa. Uses the master curve "
            "(instant); --exact runs forward FE solves for one cell instead."
        ),
    )
    p.add_argument("table", nargs="?", metavar="MEASUREMENTS", help="CSV, TSV, Excel or Fiji file")
    p.add_argument("--out", metavar="FILE", help="results table: .csv, .tsv/.txt or .xlsx")
    p.add_argument("--force", action="store_true", help="replace an existing --out file")
    one = p.add_argument_group("one cell (or whole-table values)")
    one.add_argument("--d0-um", type=positive_float, help="initial diameter (µm), one cell")
    one.add_argument("--df-um", type=positive_float, help="confined diameter (µm), one cell")
    one.add_argument(
        "--e-gel-kpa",
        type=positive_float,
        help="gel Young's modulus (kPa): one cell, or every row of a table without that column",
    )
    one.add_argument(
        "--sigma-d-um",
        type=non_negative_float,
        help="diameter uncertainty (µm): one cell, or a table without that column (default 0)",
    )
    one.add_argument(
        "--pressure-kpa",
        type=positive_float,
        help="pressure applied on the piston (kPa), for a master surface over P/E_gel: one "
        "cell, or every row of a table without a pressure_kpa column",
    )
    one.add_argument(
        "--h0-um",
        type=positive_float,
        help="initial cell height (µm), for a flatter cell than a hemisphere (h0 < d0/2): "
        "one cell, or every row of a table without an h0_um column; uses the shipped "
        "master surface over h0/D0",
    )
    one.add_argument(
        "--sigma-h0-um",
        type=non_negative_float,
        help="height uncertainty (µm) with --h0-um or an h0_um column without sigma_h0_um "
        "(default 0)",
    )
    one.add_argument(
        "--sigma-e-gel-rel",
        type=non_negative_float,
        help="relative gel-modulus uncertainty, e.g. 0.1 (default 0)",
    )
    m = p.add_argument_group("method")
    m.add_argument("--exact", action="store_true", help="one cell: forward FE solves (slow)")
    m.add_argument(
        "--lambda-tol", type=positive_float, help="--exact: tolerance on lambda_d (default 1e-4)"
    )
    m.add_argument(
        "--method",
        choices=("delta", "monte_carlo"),
        default="delta",
        help="interval: linearised through the curve's slope, or sampled",
    )
    m.add_argument(
        "--samples", type=positive_int, help="--method monte_carlo: samples per cell (default 2000)"
    )
    m.add_argument("--confidence", type=fraction, default=0.95, help="interval level")
    m.add_argument(
        "--extrapolate",
        action="store_true",
        help="extrapolate up to one decade beyond the table (status 'extrapolated')",
    )
    t = p.add_argument_group("reading the table")
    t.add_argument(
        "--map",
        metavar="SOURCE=COLUMN",
        action="append",
        default=[],
        help="rename an input column, e.g. --map 'D before=d0_um' (repeatable)",
    )
    t.add_argument(
        "--imagej",
        action="store_true",
        help="a one-row-per-cell table with Label, Feret_0 and Feret_f columns",
    )
    t.add_argument(
        "--fiji-diameter",
        choices=FIJI_DIAMETERS,
        help="Fiji Results: which measure is the diameter (default Feret)",
    )
    t.add_argument("--frames", type=_frames, help="Fiji Results: before,after slice numbers")
    t.add_argument(
        "--pair-by",
        choices=("auto", "label", "centroid"),
        help="Fiji Results: pair objects by ROI name or nearest centroid (default auto)",
    )
    t.add_argument(
        "--max-drift",
        type=positive_float,
        help="Fiji Results, centroid pairing: largest distance after drift correction, in the "
        "table's unit (default: half the median diameter)",
    )
    t.add_argument("--sheet", help="Excel sheet name or 0-based index (default: the first)")
    t.add_argument(
        "--pixel-size-um",
        "--diameter-scale",
        dest="pixel_size_um",
        type=positive_float,
        help="the diameters are in pixels of this size (µm); sigma_d_um stays in µm",
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "--parameter",
        choices=("modulus_ratio", "cortex_tension"),
        help="what to identify: modulus_ratio (E_cell, default) or cortex_tension (the "
        "cortical tension T of a cortex-shell cell, mN/m, from a master curve over "
        "T/(E_gel D0); default: the shipped one); a --curve over the tension is recognised",
    )
    add_curve_option(p)
    p.add_argument(
        "--surface",
        metavar="FILE.tsv",
        help="master surface (from `confiner surface build`), e.g. over P/E_gel for a "
        "pressure-driven experiment: uses each row's pressure_kpa (or --pressure-kpa)",
    )
    add_config_options(p)
    p.set_defaults(run=run)


def _column_map(args: argparse.Namespace) -> dict[str, str]:
    from confiner.identify import IMAGEJ_MAPPING

    mapping = dict(IMAGEJ_MAPPING) if args.imagej else {}
    for item in args.map:
        source, sep, target = item.partition("=")
        if not sep or not source.strip() or not target.strip():
            raise UsageError(f"--map expects SOURCE=COLUMN, got {item!r}")
        mapping[source.strip()] = target.strip()
    return mapping


def _fiji(args: argparse.Namespace) -> dict[str, Any] | None:
    given = {
        "diameter": args.fiji_diameter,
        "frames": args.frames,
        "pair_by": args.pair_by,
        "max_drift": args.max_drift,
    }
    options = {k: v for k, v in given.items() if v is not None}
    return options or None


def _options(args: argparse.Namespace) -> dict[str, Any]:
    options: dict[str, Any] = {
        "method": args.method,
        "confidence": args.confidence,
        "extrapolate": args.extrapolate,
    }
    if args.samples is not None:
        options["n_samples"] = args.samples
    return options


def _refuse(args: argparse.Namespace, names: list[str], why: str) -> None:
    given = [
        n
        for n in names
        if getattr(args, n.lstrip("-").replace("-", "_"), None) not in (None, False, [])
    ]
    if given:
        raise UsageError(f"{', '.join(given)} {why}")


def check_combinations(args: argparse.Namespace) -> None:
    """Refuse options that do not fit together (:class:`UsageError`, one line)."""
    if args.samples is not None and args.method != "monte_carlo":
        raise UsageError("--samples applies to --method monte_carlo only")
    if args.lambda_tol is not None and not args.exact:
        raise UsageError("--lambda-tol applies to --exact only")
    if args.table is not None:
        _refuse(
            args, ["--d0-um", "--df-um"], "describe one cell: give a table or one cell, not both"
        )
        _refuse(
            args,
            ["--exact"],
            "works on one cell (forward solves); a table uses the master curve. "
            "Identify one cell with --d0-um, --df-um, --e-gel-kpa --exact",
        )
    else:
        _refuse(
            args,
            [
                "--map",
                "--imagej",
                "--sheet",
                "--fiji-diameter",
                "--frames",
                "--pair-by",
                "--max-drift",
                "--pixel-size-um",
            ],
            "apply to a table; none was given",
        )
        missing = [n for n in ("d0_um", "df_um", "e_gel_kpa") if getattr(args, n) is None]
        if missing:
            raise UsageError(
                "give a measurement table, or --d0-um, --df-um and --e-gel-kpa for one cell "
                f"(missing: {', '.join('--' + m.replace('_', '-') for m in missing)})"
            )
    if args.exact:
        _refuse(
            args,
            ["--sigma-d-um", "--sigma-e-gel-rel", "--samples", "--extrapolate", "--surface"],
            "apply to the look-up path, not to --exact",
        )
        if getattr(args, "parameter", None) == "cortex_tension":
            raise UsageError(
                "--exact identifies E_cell; the cortical tension is read from its master "
                "curve (drop --exact)"
            )
        if args.method != "delta":
            raise UsageError("--method applies to the look-up path, not to --exact")


def run(args: argparse.Namespace) -> int:
    """Execute ``confiner identify``; returns the exit code."""
    check_combinations(args)
    if args.out:
        from confiner.identify._results_file import check_results_path

        inputs = [args.table] if args.table else []
        check_results_path(args.out, inputs=inputs, force=args.force)
    if args.table is None:
        return _run_exact(args) if args.exact else _run_single(args)
    return _run_table(args)


def table_options(args: argparse.Namespace) -> dict[str, Any]:
    """The keyword arguments of :func:`confiner.identify.identify_file` for a table.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed ``confiner identify`` options with a table (checked by
        :func:`check_combinations`). The web page's API builds the same namespace.

    Returns
    -------
    dict
        ``curve`` (the master curve), ``column_map``, ``sheet``, ``fiji`` and the
        identification options; ``path``, ``out`` and ``force`` are the caller's.
    """
    sheet: str | int | None = args.sheet
    if isinstance(sheet, str) and sheet.isdigit():
        sheet = int(sheet)
    height = _column_given(args, sheet, "h0_um")
    try:
        curve = curve_from_args(
            args, pressure_driven=_column_given(args, sheet, "pressure_kpa"), height_given=height
        )
    except LookupError:
        if getattr(args, "pressure_kpa", None) is not None or height:
            raise
        # A pressure_kpa column and no shipped surface for this model: the master
        # curve, with the column carried through (the run says so).
        curve = curve_from_args(args)
    _check_pressure(args, curve)
    return {
        "curve": curve,
        "pressure_kpa": getattr(args, "pressure_kpa", None),
        "h0_um": getattr(args, "h0_um", None),
        "sigma_h0_um": getattr(args, "sigma_h0_um", None),
        "column_map": _column_map(args),
        "sheet": sheet,
        "fiji": _fiji(args),
        "pixel_size_um": args.pixel_size_um,
        "e_gel_kpa": args.e_gel_kpa,
        "sigma_d_um": args.sigma_d_um,
        "sigma_e_gel_rel": args.sigma_e_gel_rel,
        **_options(args),
    }


def _column_given(args: argparse.Namespace, sheet: str | int | None, column: str) -> bool:
    """Whether a second input comes with the cells: its option (``--pressure-kpa``,
    ``--h0-um``) or its column (then, without --curve/--surface, the shipped surface over
    P/E_gel or over h0/D0 is used)."""
    if getattr(args, column, None) is not None:
        return True
    if args.curve or getattr(args, "surface", None):
        return False
    from confiner.identify import read_measurements

    try:
        frame = read_measurements(
            args.table, column_map=_column_map(args), sheet=sheet, fiji=_fiji(args)
        )
    except (OSError, ValueError, KeyError):
        return False  # identify_file reports why the table cannot be read
    return column in frame.columns


def _check_pressure(args: argparse.Namespace, curve: Any) -> None:
    """Refuse --pressure-kpa or --h0-um with a table that does not use it: only a
    surface over P/E_gel (over h0/D0) does."""
    axis = getattr(curve, "axis", None)
    what = f"master surface over {axis}" if axis else "master curve"
    for option, needs, symbol, word in (
        ("pressure_kpa", "load.pressure_ratio", "P/E_gel", "a pressure"),
        ("h0_um", "geometry.cell_height", "h0/D0", "the cell height"),
    ):
        if getattr(args, option, None) is not None and axis != needs:
            flag = "--" + option.replace("_", "-")
            raise UsageError(
                f"{flag} needs a master surface over {symbol} (--surface FILE); the "
                f"{what} {curve.table_id!r} does not use {word}"
            )


def _run_table(args: argparse.Namespace) -> int:
    from confiner.identify import identify_file

    options = table_options(args)
    curve = options["curve"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # per-row statuses and the summary below say it all
        frame, report = identify_file(args.table, args.out, force=args.force, **options)
    summary: dict[str, Any] = {
        "rows": report.n_rows,
        "counts": report.counts,
        "table_id": curve.table_id,
        "renamed_input_columns": report.renamed,
    }
    if report.output is not None:
        summary["output"] = str(report.output)
    from confiner.identify._batch import read_as_round_ovals

    problems = frame[(frame["status"].astype(str) != "ok") | read_as_round_ovals(frame)]
    if args.json:
        if report.output is None:  # no file: the rows are the answer
            summary["results"] = json.loads(frame.to_json(orient="records"))
        print(json.dumps(clean_json(summary)))
    else:
        counts = ", ".join(f"{v} {k}" for k, v in sorted(report.counts.items()))
        kind = "master surface" if getattr(curve, "axis", None) else "master curve"
        print(f"{report.n_rows} rows: {counts} ({kind} {curve.table_id})")
        if kind == "master curve" and "pressure_kpa" in report.provenance and not args.quiet:
            print(
                "  note: the pressure_kpa column is carried through, not used: this master "
                "curve is for a fixed piston travel; give --surface FILE (a master surface "
                "over P/E_gel) to identify by the pressure",
                file=sys.stderr,
            )
        if report.output is None and not args.out:
            cols = ["cell_id", "lambda_d", "e_cell_pa", "e_cell_low_pa", "e_cell_high_pa", "status"]
            if "cortex_tension_mn_per_m" in frame.columns:
                cols = ["cell_id", "lambda_d", "cortex_tension", *_TENSION_MN, "status"]
            print(frame[cols].to_string(index=False, float_format=lambda v: f"{v:.5g}"))
    if not args.quiet:
        for n, (idx, row) in enumerate(
            zip(problems.index.tolist(), problems.to_dict("records"), strict=True)
        ):
            if n == MAX_LISTED:
                print(
                    f"  ... and {len(problems) - MAX_LISTED} more (see the status column)",
                    file=sys.stderr,
                )
                break
            note = f" ({row['note']})" if str(row.get("note", "")) else ""
            print(f"  row {idx + 1}, cell {row['cell_id']}: {row['status']}{note}", file=sys.stderr)
        for old, new in report.renamed.items():
            print(
                f"  input column {old!r} kept as {new!r} (the output writes its own)",
                file=sys.stderr,
            )
    if report.n_computed == 0:
        kept = " (the existing file was left as it was)" if args.out and args.force else ""
        print(
            f"confiner identify: no row could be identified; nothing written{kept}",
            file=sys.stderr,
        )
        return 1
    if report.output is not None and not args.json:
        side = (
            "" if report.output.suffix == ".xlsx" else f" (+ {report.output.name}.provenance.json)"
        )
        print(f"wrote {report.output}{side}")
    return 0


_TENSION_MN = (
    "cortex_tension_mn_per_m",
    "cortex_tension_low_mn_per_m",
    "cortex_tension_high_mn_per_m",
)


def _single_columns(ident: Any, curve: Any) -> dict[str, Any]:
    data = {k: (v[0].item() if hasattr(v[0], "item") else v[0]) for k, v in ident.columns().items()}
    if hasattr(ident, "modulus_ratio"):
        data["modulus_ratio"] = float(ident.modulus_ratio[0])
    data["table_id"] = curve.table_id
    return data


def _run_single(args: argparse.Namespace) -> int:
    from confiner.identify import identify_cells
    from confiner.identify._tension import identify_tension, is_tension_curve

    curve = curve_from_args(
        args, pressure_driven=args.pressure_kpa is not None, height_given=args.h0_um is not None
    )
    _check_pressure(args, curve)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if not getattr(curve, "axis", None) and is_tension_curve(curve):
            ident: Any = identify_tension(
                args.d0_um,
                args.df_um,
                args.e_gel_kpa,
                sigma_d_um=args.sigma_d_um or 0.0,
                sigma_e_gel_rel=args.sigma_e_gel_rel or 0.0,
                curve=curve,
                **_options(args),
            )
        else:
            ident = identify_cells(
                args.d0_um,
                args.df_um,
                args.e_gel_kpa,
                sigma_d_um=args.sigma_d_um or 0.0,
                sigma_e_gel_rel=args.sigma_e_gel_rel or 0.0,
                curve=curve,
                pressure_kpa=args.pressure_kpa,
                h0_um=args.h0_um,
                sigma_h0_um=args.sigma_h0_um or 0.0,
                **_options(args),
            )
    data = _single_columns(ident, curve)
    if args.out:
        _write_single(args, data, curve)
    _print(args, data, units=_UNITS)
    status = str(data["status"])
    if status != "ok" and not args.json:
        print(f"confiner identify: status {status}: {data['note']}", file=sys.stderr)
    return 0 if status in ("ok", "implausible", "extrapolated") else 1


def _write_single(args: argparse.Namespace, data: dict[str, Any], curve: Any) -> None:
    import pandas as pd

    from confiner._version import __version__
    from confiner.identify import write_results

    row = {
        "cell_id": "1",
        "d0_um": args.d0_um,
        "df_um": args.df_um,
        "e_gel_kpa": args.e_gel_kpa,
        "sigma_d_um": args.sigma_d_um or 0.0,
        "sigma_e_gel_rel": args.sigma_e_gel_rel or 0.0,
        **({"pressure_kpa": args.pressure_kpa} if args.pressure_kpa is not None else {}),
        **({"h0_um": args.h0_um} if args.h0_um is not None else {}),
        **({"sigma_h0_um": args.sigma_h0_um} if args.sigma_h0_um is not None else {}),
        **{k: data[k] for k in data if k not in ("modulus_ratio", "table_id")},
    }
    provenance = {
        "generator": f"confiner {__version__} identify (one cell)",
        "table_id": curve.table_id,
        "table_content_hash": curve.content_hash(),
        "method": args.method,
        "confidence": args.confidence,
    }
    if getattr(curve, "axis", None):
        from confiner.identify._batch import _surface_provenance

        provenance.update(_surface_provenance(curve))
    elif "cortex_tension" in data:
        from confiner.identify._tension import TENSION_UNITS

        provenance.update(parameter="cell.cortex_tension", units=TENSION_UNITS)
    out = write_results(pd.DataFrame([row]), Path(args.out), provenance)
    print(f"wrote {out}", file=sys.stderr)


_UNITS = {
    "cortex_tension": "T/(E_gel D0)",
    "cortex_tension_mn_per_m": "mN/m",
    "cortex_tension_low_mn_per_m": "mN/m",
    "cortex_tension_high_mn_per_m": "mN/m",
    "lambda_d": "Df/D0",
    "lambda_d_target": "Df/D0",
    "e_cell_pa": "Pa",
    "e_cell_low_pa": "Pa",
    "e_cell_high_pa": "Pa",
    "modulus_ratio": "E_cell/E_gel",
    "wall_time_s": "s",
}


def _print(args: argparse.Namespace, data: dict[str, Any], *, units: dict[str, str]) -> None:
    if args.json:
        print(json.dumps(clean_json(data)))
        return
    width = max(map(len, data))
    for key, value in data.items():
        text = f"{value:.6g}" if isinstance(value, float) else str(value)
        unit = f"  ({units[key]})" if key in units and isinstance(value, float) else ""
        print(f"{key:<{width}}  {text}{unit}")


def _run_exact(args: argparse.Namespace) -> int:
    from confiner.identify import identify_one

    config = config_from_args(args)
    curve = load_curve(args.curve) if args.curve else None

    def progress(entry: dict[str, Any]) -> None:
        if not args.json and not args.quiet:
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
        lambda_tol=args.lambda_tol if args.lambda_tol is not None else 1e-4,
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
    _print(args, data, units=_UNITS)
    return 0 if res.status == "ok" else 1
