"""``confiner measure``: cell diameters from micrographs (a pair, a folder of pairs, a stack)."""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
from pathlib import Path
from typing import Any


def add_parser(subparsers: Any) -> None:
    """Register the sub-command."""
    p = subparsers.add_parser(
        "measure",
        help="D0 and Df from micrographs: a before/after pair, a folder of pairs or a stack",
        description=(
            "Segment the cells, measure their diameters on a sub-pixel edge, pair them\n"
            "between frames (drift corrected) and write the identify input table:\n"
            "cell_id, d0_um, df_um, sigma_d_um, [e_gel_kpa], measure_flag, measure_note,\n"
            "Feret and ellipse diameters, centroids, edge blur.\n\n"
            "  confiner measure BEFORE AFTER --pixel-size-um 0.1 --out cells.csv\n"
            "  confiner measure FOLDER --out cells.csv   # <name>_before.* with <name>_after.*\n"
            "  confiner measure STACK.tif --out series.csv   # one diameter series per cell\n\n"
            "Needs pip install 'confiner[images]'; see docs/measuring_images.md."
        ),
    )
    p.add_argument("inputs", nargs="+", metavar="IMAGE", help="BEFORE AFTER | FOLDER | STACK")
    p.add_argument("--out", metavar="FILE", help="table (.csv or .tsv) + FILE.provenance.json")
    p.add_argument("--pixel-size-um", type=float, help="µm per pixel (overrides the metadata)")
    p.add_argument("--e-gel-kpa", type=float, help="gel Young's modulus (kPa): an e_gel_kpa column")
    p.add_argument(
        "--labels",
        nargs=2,
        metavar=("BEFORE_LABELS", "AFTER_LABELS"),
        help="label images (same value = same cell) instead of the segmentation and pairing",
    )
    p.add_argument("--channel", type=int, help="channel of a multi-channel file")
    p.add_argument(
        "--polarity",
        choices=("auto", "bright", "dark"),
        default="auto",
        help="cells brighter (fluorescence, phase) or darker (bright field) than the background",
    )
    p.add_argument(
        "--threshold",
        choices=("otsu", "local"),
        default="otsu",
        help="global Otsu threshold or local blocks (after the background correction)",
    )
    p.add_argument("--min-diameter-px", type=float, default=8.0, help="smaller objects dropped")
    p.add_argument("--no-split", action="store_true", help="no watershed split of touching cells")
    p.add_argument(
        "--diameter",
        choices=("area", "feret_mean", "ellipse_mean", "axes"),
        default="area",
        help="diameter written to d0_um/df_um: area-equivalent, mean Feret or mean ellipse "
        "axis; or axes: the ellipse's axes as d0_major_um, d0_minor_um, df_major_um, "
        "df_minor_um, which identify reads as an elongated cell's (oval cells, before/after "
        "pairs)",
    )
    p.add_argument("--max-blur-px", type=float, default=3.5, help="out-of-focus limit (px)")
    p.add_argument("--max-offset", type=float, default=0.5, help="pairing gate (before-diameters)")
    p.add_argument("--qc", metavar="DIR", help="QC folder (default: <out>_qc next to --out)")
    p.add_argument("--no-qc", action="store_true", help="no overlay images or chart")
    p.add_argument("--force", action="store_true", help="replace existing output files")
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    p.set_defaults(run=run)


def _options(args: argparse.Namespace) -> Any:
    from confiner.measure import FlagOptions, MeasureOptions, SegmentOptions

    seg = SegmentOptions(
        polarity=args.polarity,
        threshold=args.threshold,
        min_diameter_px=args.min_diameter_px,
        split_touching=not args.no_split,
    )
    flags = FlagOptions(max_blur_px=args.max_blur_px)
    return MeasureOptions(
        segment=seg, flags=flags, diameter=args.diameter, max_offset=args.max_offset
    )


def _read_labels(path: str) -> Any:
    import numpy as np

    from confiner.measure import ImageError, read_image

    mg = read_image(path, pixel_size_um=1.0)
    labels = mg.frames[0]
    if labels.min() < 0 or not np.array_equal(labels, np.round(labels)):
        raise ImageError(f"{path}: a label image holds integers >= 0 (0 = background)")
    return labels.astype(np.int64)


def _measure(args: argparse.Namespace, options: Any) -> tuple[Any, list[Path], list[Any]]:
    """Run the measurement; returns it, the input files and the micrographs read."""
    from confiner._progress import progress
    from confiner.measure import Measurement, find_pairs, measure_pair, measure_stack, read_image

    def read(path: Path) -> Any:
        return read_image(path, args.pixel_size_um, channel=args.channel)

    paths = [Path(p) for p in args.inputs]
    if len(paths) == 2:
        before, after = read(paths[0]), read(paths[1])
        labels = None
        if args.labels:
            labels = (_read_labels(args.labels[0]), _read_labels(args.labels[1]))
            paths += [Path(p) for p in args.labels]
        return measure_pair(before, after, options, labels=labels), paths, [before, after]
    if paths[0].is_dir():
        result, files, images = Measurement(), [], []
        pairs = find_pairs(paths[0])
        for name, b, a in progress(pairs, total=len(pairs), desc="pairs", unit="pair"):
            before, after = read(b), read(a)
            one = measure_pair(before, after, options, prefix=f"{name}-")
            for row in one.rows:
                row["image"] = name
            result.extend(one)
            files += [b, a]
            images += [before, after]
        return result, files, images
    stack = read(paths[0])
    return measure_stack(stack, options), paths, [stack]


def _qc_paths(args: argparse.Namespace, result: Any) -> tuple[Path | None, list[Path]]:
    if args.no_qc or (args.qc is None and args.out is None):
        return None, []
    out = Path(args.out) if args.out else None
    folder = Path(args.qc) if args.qc else out.with_name(out.stem + "_qc")  # type: ignore[union-attr]
    names = [re.sub(r"[^A-Za-z0-9._-]+", "_", f.title).strip("_") for f in result.frames]
    return folder, [folder / f"{n}_overlay.png" for n in names] + [folder / "df_vs_d0.png"]


def run(args: argparse.Namespace) -> int:
    """Execute ``confiner measure``; returns the exit code (0 done, 1 no cell, 2 bad input).

    Option, configuration and output-file errors propagate to :func:`confiner.cli.main`
    (exit code 2, one line); image errors and a missing optional package are
    reported here the same way.
    """
    from confiner.measure import ImageError

    try:
        return _run(args)
    except ImageError as exc:
        print(f"confiner measure: {exc}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as exc:
        if exc.name not in ("skimage", "tifffile", "imageio"):
            raise
        print(
            f"confiner measure: needs the optional package {exc.name!r}: "
            "pip install 'confiner[images]'",
            file=sys.stderr,
        )
        return 2


def _check_values(args: argparse.Namespace) -> None:
    from confiner._errors import UsageError

    for name, unit in (("e_gel_kpa", "kPa"), ("pixel_size_um", "µm")):
        value = getattr(args, name)
        if value is not None and not (math.isfinite(value) and value > 0):
            flag = "--" + name.replace("_", "-")
            raise UsageError(f"{flag} {value}: must be a number > 0 ({unit})")
    if len(args.inputs) > 2:
        raise UsageError(f"{len(args.inputs)} inputs; give BEFORE AFTER, one FOLDER or one STACK")
    if args.labels and len(args.inputs) != 2:
        raise UsageError("--labels goes with a BEFORE AFTER pair")


def _run(args: argparse.Namespace) -> int:
    from dataclasses import asdict

    from confiner._files import write_atomic
    from confiner.cli._common import clean_json
    from confiner.measure import chart_figure, check_outputs, overlay_figure, write_table
    from confiner.measure._qc import png_bytes
    from confiner.measure._table import diameters_of, provenance

    _check_values(args)
    options = _options(args)
    # Refuse an existing output before the (slow) measurement when we can tell already.
    inputs = [Path(p) for p in (*args.inputs, *(args.labels or [])) if Path(p).is_file()]
    check_outputs(args.out, [], inputs, force=args.force)
    result, files, images = _measure(args, options)
    if args.e_gel_kpa is not None:
        for row in result.rows:
            row["e_gel_kpa"] = args.e_gel_kpa
    qc_dir, qc_files = _qc_paths(args, result)
    check_outputs(args.out, qc_files, files, force=args.force)
    both = [r for r in result.rows if all(math.isfinite(d) for d in diameters_of(r))]
    counts: dict[str, int] = {}
    for row in result.rows:
        counts[row["measure_flag"]] = counts.get(row["measure_flag"], 0) + 1
    summary: dict[str, Any] = {"rows": len(result.rows), "measured": len(both), "flags": counts}
    if args.out:
        extra = {
            "pixel_size_um": [m.pixel_size_um for m in images],
            "pixel_size_source": [m.pixel_size_source for m in images],
            "drift_px": [list(d) for d in result.drifts_px],
            "parameters": asdict(options),
            "e_gel_kpa": args.e_gel_kpa,
            "sigma_d_um": "sqrt(2) * pixel_size_um * sqrt(1/12 + (0.5013 * blur_px)^2), "
            "the larger of the two frames (docs/measuring_images.md)",
            "counts": counts,
            "qc": [str(p) for p in qc_files],
        }
        table, side = write_table(result.rows, args.out, provenance(files, clean_json(extra)))
        summary |= {"output": str(table), "provenance": str(side)}
    if qc_dir is not None:
        for frame, path in zip(result.frames, qc_files, strict=False):
            write_atomic(path, png_bytes(overlay_figure(frame)))
        write_atomic(qc_files[-1], png_bytes(chart_figure(result.rows)))
        summary["qc"] = str(qc_dir)
    if args.json:
        print(json.dumps(clean_json(summary)))
    else:
        flags = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()))
        print(f"{len(result.rows)} cells, {len(both)} measured in both frames ({flags})")
        if args.out:
            print(f"wrote {summary['output']} and {summary['provenance']}")
        else:
            _print_rows(result.rows)
        if qc_dir is not None:
            print(f"QC overlays and chart in {qc_dir}")
    if not both:
        print("confiner measure: no cell was measured in both frames", file=sys.stderr)
        return 1
    return 0


def _print_rows(rows: list[dict[str, Any]]) -> None:
    from confiner.identify._elongated import ELONGATED_COLUMNS

    sizes = ["d0_um", "df_um"] if rows and "d0_um" in rows[0] else list(ELONGATED_COLUMNS)
    cols = ["cell_id", *sizes, "sigma_d_um", "measure_flag"]
    print("\t".join(cols))
    for row in rows:
        cells = [f"{row[c]:.4g}" if isinstance(row[c], float) else str(row[c]) for c in cols]
        print("\t".join(cells))
