"""``confiner surface build|show``: master surfaces, lambda_d over E_cell/E_gel and a
second axis (e.g. P/E_gel for a pressure-driven experiment)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from confiner._errors import UsageError
from confiner.cli._common import (
    add_config_options,
    clean_json,
    config_from_args,
    load_surface,
    positive_float,
    positive_float_list,
    positive_int,
)

CHART_SUFFIXES = (".png", ".svg", ".pdf")


def _axis(text: str) -> tuple[str, list[float]]:
    """``KEY=v1,v2,...`` (argparse type)."""
    key, sep, values = text.partition("=")
    if not sep or not key.strip():
        raise argparse.ArgumentTypeError(
            f"expected KEY=v1,v2,... like load.pressure_ratio=0.01,0.02,0.05, got {text!r}"
        )
    try:
        numbers = [float(v) for v in values.split(",") if v.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers after {key.strip()}=, got {values!r}"
        ) from None
    return key.strip(), numbers


def add_parser(subparsers: Any) -> None:
    """Register ``surface`` and its sub-commands."""
    p = subparsers.add_parser(
        "surface", help="build or show a master surface (2D look-up table, e.g. over P/E_gel)"
    )
    sub = p.add_subparsers(dest="surface_command", metavar="ACTION")
    b = sub.add_parser(
        "build",
        help="compute lambda_d over E_cell/E_gel and a second axis: one solve per point",
        description=(
            "Compute a master surface: lambda_d on the product of the modulus ratios and the "
            "values of a second configuration key (--axis, e.g. "
            "load.pressure_ratio=0.01,0.02,0.05 with --set load.mode=pressure), or of the "
            "grid in SPEC.toml ([axes] with cell.modulus_ratio and one other key, [fixed] "
            "settings, [tied] keys that take the second axis' value, optional base). "
            "Points run in parallel (--workers) and are checkpointed: rerunning with the "
            "same --checkpoint resumes."
        ),
    )
    b.add_argument("spec", nargs="?", metavar="SPEC.toml", help="grid spec (see above)")
    b.add_argument("--out", required=True, metavar="FILE.tsv", help="table to write")
    b.add_argument("--axis", type=_axis, metavar="KEY=V1,V2,...", help="the second axis")
    b.add_argument(
        "--ratios", type=positive_float_list, help="comma-separated E_cell/E_gel values (> 0)"
    )
    b.add_argument("--high", type=positive_float, default=100.0, help="stiffest ratio")
    b.add_argument("--low", type=positive_float, default=0.01, help="softest ratio")
    b.add_argument("--per-decade", type=positive_int, default=6, help="grid points per decade")
    b.add_argument("--workers", type=positive_int, default=1, help="parallel worker processes")
    b.add_argument("--checkpoint", metavar="FILE.jsonl", help="resume file (default: OUT.jsonl)")
    b.add_argument("--force", action="store_true", help="replace an existing --out file")
    add_config_options(b)
    b.set_defaults(run=run_build)

    s = sub.add_parser("show", help="print a master surface's metadata and points; charts")
    s.add_argument("file", metavar="FILE.tsv", help="the surface")
    s.add_argument("--json", action="store_true", help="metadata as JSON")
    s.add_argument(
        "--abacus",
        metavar="PATH",
        help="chart: lambda_d against E_cell/E_gel, one line per second-axis value",
    )
    s.add_argument(
        "--against-axis",
        metavar="PATH",
        help="chart: lambda_d against the second axis (e.g. P/E_gel), one line per ratio",
    )
    s.add_argument("--values", type=positive_float_list, help="--abacus: second-axis values")
    s.add_argument("--ratios", type=positive_float_list, help="--against-axis: the ratios")
    s.add_argument("--force", action="store_true", help="replace existing chart files")
    s.set_defaults(run=run_show)
    p.set_defaults(run=lambda args: (p.print_help(), 2)[1])


def _grid_from_spec(path: str) -> tuple[Any, str, list[float], list[float], list[str]]:
    """(config, axis, values, ratios, tied keys) of a TOML grid spec with two axes and an
    optional ``[tied]`` table (``"load.displacement" = "geometry.cell_height"``: that key
    takes the axis' value at every point)."""
    from pathlib import Path

    from confiner.sweep import Grid
    from confiner.sweep._grid import read_grid_toml

    data = read_grid_toml(path)
    tied_table = data.pop("tied", {})
    grid = Grid.from_dict(data, root=Path(path).parent)
    axes = dict(grid.axes)
    if "cell.modulus_ratio" not in axes or len(axes) != 2:
        raise UsageError(
            f"{path}: a surface spec has exactly two [axes], cell.modulus_ratio and one other "
            f"key; it has {', '.join(axes) or 'none'}"
        )
    ratios = [float(r) for r in axes.pop("cell.modulus_ratio")]
    axis, values = next(iter(axes.items()))
    if not isinstance(tied_table, dict) or any(v != axis for v in tied_table.values()):
        raise UsageError(
            f'{path}: [tied] maps keys to the second axis, e.g. "load.displacement" = '
            f'"{axis}"; got {tied_table!r}'
        )
    config = grid.base.with_updates(dict(grid.fixed))
    return config, axis, [float(v) for v in values], ratios, list(tied_table)


def run_build(args: argparse.Namespace) -> int:
    """Execute ``confiner surface build``."""
    from confiner._files import check_output
    from confiner.curves import build_surface, log_ratio_grid

    check_output(args.out, force=args.force, suffixes=(".tsv",), what="master surface")
    if args.spec:
        if args.axis or args.ratios:
            raise UsageError("give a SPEC.toml or --axis/--ratios, not both")
        config, axis, values, ratios, tied = _grid_from_spec(args.spec)
        config = config.with_updates(_assignments(args))
    else:
        if args.axis is None:
            raise UsageError(
                "give the second axis, e.g. --axis load.pressure_ratio=0.01,0.02,0.05, or a "
                "SPEC.toml"
            )
        config = config_from_args(args)
        axis, values = args.axis
        ratios = list(args.ratios or log_ratio_grid(args.high, args.low, args.per_decade))
        tied = []
    if axis == "load.pressure_ratio" and config.load.mode != "pressure":
        raise UsageError(
            "the second axis load.pressure_ratio needs the pressure load: add --set "
            'load.mode=pressure (or [fixed] "load.mode" = "pressure" in the spec)'
        )
    checkpoint = args.checkpoint or f"{args.out}.jsonl"
    surface = build_surface(
        config,
        axis,
        values,
        ratios,
        checkpoint=checkpoint,
        workers=args.workers,
        bar=not args.quiet,
        tied=tied,
    )
    surface.save(args.out)
    counts = surface.metadata["status_counts"]
    region = surface.metadata.get("valid_region") or {}
    print(f"wrote {args.out}: {len(surface)} points {counts}, table {surface.table_id}")
    if region:
        print(f"  {region['effect']}")
    return 0 if counts.get("converged", 0) == len(surface) else 1


def _assignments(args: argparse.Namespace) -> dict[str, Any]:
    from confiner.config import parse_assignments

    return parse_assignments(args.assignments) if args.assignments else {}


def run_show(args: argparse.Namespace) -> int:
    """Execute ``confiner surface show``."""
    from confiner._files import check_output

    surface = load_surface(args.file, option="surface show")
    charts = [c for c in (args.abacus, args.against_axis) if c]
    for chart in charts:
        check_output(chart, inputs=[args.file], force=args.force, suffixes=CHART_SUFFIXES)
    m = surface.metadata
    if args.json:
        print(json.dumps(clean_json(m)))
    else:
        _print_summary(surface)
    if args.abacus:
        from confiner.charts import plot_surface_abacus

        plot_surface_abacus(surface, args.abacus, values=args.values)
        print(f"wrote {args.abacus}")
    if args.against_axis:
        from confiner.charts import plot_surface_against_axis

        plot_surface_against_axis(surface, args.against_axis, ratios=args.ratios)
        print(f"wrote {args.against_axis}")
    return 0


def _print_summary(surface: Any) -> None:
    m = surface.metadata
    axis = surface.axis
    print(f"table        {surface.table_id}")
    print(f"label        {m.get('label')}")
    print(
        f"built        {m.get('created_utc')} by confiner {m.get('confiner_version')} "
        f"({m.get('git_commit')})"
    )
    print(f"second axis  {axis}: {m.get('second_axis', {}).get('description', '')}")
    print(f"mesh         {m.get('mesh_preset')} x{m.get('mesh_refinement')}")
    print(f"points       {len(surface)} {m.get('status_counts')}")
    region = m.get("valid_region")
    if region:
        print(
            f"valid        E_cell/E_gel {region['ratio_min']:g}..{region['ratio_max']:g}, "
            f"{axis} {region['axis_min']:g}..{region['axis_max']:g}, lambda_d "
            f"{region['lambda_d_min']:.5f}..{region['lambda_d_max']:.5f}"
        )
        print(f"             {region['effect']}")
    else:
        print(f"valid        none: {m.get('not_interpolable', 'no converged block')}")
    e = m.get("interpolation_error")
    if e:
        print(
            f"interp. err  at most {e['lambda_d_max']:.2g} in lambda_d, "
            f"{100 * e['ratio_rel_max']:.3g} % in E_cell (leave-one-out, upper estimate); "
            f"{100 * e['ratio_rel_max_lambda_ge_1_05']:.3g} % where lambda_d >= 1.05"
        )
        for along, what in (("ratio", "a ratio"), ("second", f"a value of {axis}")):
            part = e[f"{along}_axis"]
            if part["n_dropped_points"]:
                print(
                    f"             dropping {what}: {100 * part['ratio_rel_max']:.3g} % in "
                    f"E_cell, {part['lambda_d_max']:.2g} in lambda_d"
                )
    ratios, values, lam, status = surface.grid()
    print(f"\nlambda_d     {axis} ->")
    print(f"{'E_cell/E_gel':>12} " + " ".join(f"{v:>10g}" for v in values))
    for i, r in enumerate(ratios):
        cells = [
            f"{lam[i, j]:>10.5f}" if status[i, j] == "converged" else f"{status[i, j]!s:>10}"
            for j in range(len(values))
        ]
        print(f"{r:>12g} " + " ".join(cells))
