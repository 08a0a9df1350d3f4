"""``confiner simulate``: one forward solve from a config file and/or --set overrides."""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

from confiner.cli._common import add_config_options, clean_json, config_from_args


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "simulate",
        help="run the forward model once",
        description=(
            "Run the confiner forward model. Keys are section.key as in the TOML config "
            "(e.g. cell.modulus_ratio=0.3, model.kinematics=plane_strain, load.mode=pressure)."
        ),
    )
    add_config_options(p)
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    p.add_argument(
        "--vtu", metavar="PATH", help="write ParaView files (PATH.pvd + one VTU per step)"
    )
    p.add_argument("--plot", metavar="PATH", help="plot the deformed configuration (png/svg/pdf)")
    p.add_argument(
        "--history",
        metavar="FILE.csv",
        help="write the outputs over time, one row per step (time, time_s, travel, lambda_d, "
        "height, piston force, ...; .csv or .tsv) + FILE.csv.provenance.json",
    )
    p.add_argument(
        "--chart",
        metavar="PATH",
        help="chart lambda_d, height and piston force against time in s (png/svg/pdf)",
    )
    p.add_argument(
        "--force", action="store_true", help="replace existing --plot/--vtu/--history/--chart files"
    )
    p.add_argument(
        "--cells-per-mm2",
        type=float,
        metavar="N",
        help="a culture of N cells per mm^2: the unit cell (sets geometry.cell_spacing "
        "from N and --d0-um; square array, roller side, force per cell P x area per cell)",
    )
    p.add_argument(
        "--d0-um",
        type=float,
        metavar="UM",
        help="initial cell diameter in µm (with --cells-per-mm2)",
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Execute ``confiner simulate``; returns the exit code."""
    from confiner import __version__
    from confiner._files import check_output
    from confiner.model import build_model, piston_program, solve
    from confiner.model._cortex import cell_summary
    from confiner.plots import plot_deformed
    from confiner.results import check_history_output, write_history, write_vtu

    config = config_from_args(args)
    if args.cells_per_mm2 is not None or args.d0_um is not None:
        config = _culture(config, args.cells_per_mm2, args.d0_um)
    if args.plot and config.model.kinematics == "3d":
        from confiner._errors import UsageError

        raise UsageError(
            "--plot draws the 2D models; for model.kinematics = 3d write ParaView files "
            "with --vtu PATH"
        )
    if args.plot:
        check_output(args.plot, force=args.force, suffixes=(".png", ".svg", ".pdf"), what="plot")
    if args.vtu:
        pvd = args.vtu if args.vtu.lower().endswith(".pvd") else f"{args.vtu}.pvd"
        check_output(pvd, force=args.force, what="ParaView file")
    if args.history:
        check_history_output(args.history, force=args.force)
    if args.chart:
        check_output(args.chart, force=args.force, suffixes=(".png", ".svg", ".pdf"), what="chart")

    from confiner import _progress

    # A bar over the program's time on a terminal; one line per converged step
    # otherwise (logs of batch jobs).
    bar = _progress.bar(100, desc="load", unit="%") if _progress.enabled() else None
    shown = [0]

    end_time = piston_program(config).end_time

    def progress(step: Any) -> None:
        if bar is not None:
            done = step.time / end_time  # the program's time (pressure mode too)
            percent = int(min(max(done, 0.0), 1.0) * 100)
            bar.update(percent - shown[0])
            shown[0] = percent
        elif not (args.quiet or args.json):
            print(
                f"  time {step.time:.4g}, travel {step.load:.4f} D0: {step.iterations} "
                f"Newton iterations, piston force {step.piston_force:.5g}",
                file=sys.stderr,
            )

    try:
        model = build_model(config)
        result = solve(model, callback=progress)
    finally:
        if bar is not None:
            # tqdm redraws at most every 0.1 s, so a last step that follows quickly was
            # counted but not drawn: draw the state reached before the bar goes.
            bar.refresh()
            bar.close()
    if args.vtu and result.steps:
        write_vtu(result, args.vtu, fields=model)
    if args.plot and result.steps:
        plot_deformed(result, args.plot)
    if args.history and result.history:
        write_history(result, args.history)
    if args.chart and result.history:
        from confiner.plots import plot_history

        plot_history(result.history, args.chart, title=_chart_title(config, result))
    if (args.history or args.chart) and not result.history:
        print("no converged step: --history and --chart not written", file=sys.stderr)
    if args.json:
        data = result.to_dict()
        data["confiner_version"] = __version__
        data["units"] = "dimensionless: lengths in D0, stresses in E_gel, energy in E_gel D0^3"
        if not result.converged:
            # A failed solve has no answer: its last converged state is labelled as such.
            data["last_converged_lambda_d"] = data.pop("lambda_d", None)
            data["lambda_d"] = None
        print(json.dumps(clean_json(data)))
    else:
        print("(dimensionless: lengths in initial cell diameters D0, stresses in E_gel)")
        print(f"status          {result.status} ({result.reason})")
        print(f"cell            {cell_summary(config)}")
        from confiner.results import STATUS_INVALID

        elongated = config.geometry.cell_aspect != 1.0
        if result.converged:
            what = "twice the largest distance from the axis / D0: see the footprint"
            print(f"lambda_d        {result.lambda_d:.6f}  ({what if elongated else 'Df/D0'})")
        elif result.status == STATUS_INVALID:
            print(
                f"lambda_d        none: the solve converged to a result outside the model's "
                f"validity (it gave {result.lambda_d:.6f}; not an answer)"
            )
        else:
            print(
                f"lambda_d        none: not converged (the last converged step had "
                f"{result.lambda_d:.6f}; not an answer)"
            )
        if result.footprint:
            fp = result.footprint
            outline = (
                f"lambda_x {fp['lambda_x']:.6f} (long axis), lambda_y {fp['lambda_y']:.6f} "
                f"(short), area ratio {fp['area_ratio']:.6f}, lambda_area "
                f"{fp['lambda_area']:.6f}"
            )
            if result.converged:
                print(f"footprint       {outline} (seen from above)")
            else:
                print(f"footprint       none: not an answer (it gave {outline})")
        print(f"height / D0     {result.height:.6f} (highest point above the glass)")
        print(f"lowest point    {result.lowest_point:.3g} D0 (the glass: z = 0)")
        print(f"contact radius  {result.contact_radius:.6f} D0")
        print(f"piston travel   {result.displacement:.6f} D0")
        if end_time != 1.0 or len(piston_program(config).times) > 2:
            seconds = end_time * config.load.time_scale_s
            print(
                f"program         {result.load_steps} steps to time {end_time:g} t_s = "
                f"{seconds:g} s (outputs over time: --history, --chart)"
            )
        print(f"piston pressure {result.piston_pressure:.6g} E_gel")
        print(f"cell V/V0       {result.volume_ratio:.6f}")
        if math.isfinite(result.interior_pressure):
            print(f"interior p      {result.interior_pressure:.6g} E_gel")
        print(f"energy          {result.energy:.9g} E_gel D0^3")
        print(f"min J           {result.min_jacobian:.4f}")
        print(f"penetration     {result.max_penetration:.3g} D0")
        print(
            f"solve           {result.newton_iterations} Newton iterations "
            f"(+{result.chord_steps} chord steps), {result.wall_time_s:.2f} s, "
            f"{result.n_nodes} nodes"
        )
    return 0 if result.converged else 1


def _culture(config: Any, cells_per_mm2: float | None, d0_um: float | None) -> Any:
    """The configuration with the cell spacing of a culture density (µm and mm^2 here)."""
    from confiner._errors import UsageError
    from confiner.model._unit_cell import spacing_from_density

    if cells_per_mm2 is None or d0_um is None:
        raise UsageError(
            "--cells-per-mm2 and --d0-um go together: the density and the cells' initial "
            "diameter give the spacing in D0 (e.g. --cells-per-mm2 1000 --d0-um 15)"
        )
    spacing = spacing_from_density(cells_per_mm2, d0_um)
    return config.with_updates({"geometry.cell_spacing": spacing})


def _chart_title(config: Any, result: Any) -> str:
    """The history chart's title: the cell, the time scale and the outcome."""
    from confiner.model._cortex import cell_summary

    return (
        f"{cell_summary(config)}, t_s = {config.load.time_scale_s:g} s: "
        f"{result.status}, final lambda_d = {result.lambda_d:.4f}"
    )
