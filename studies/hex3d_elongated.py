"""The elongated cell in 3D: the footprint a microscope sees (issue 17).

Usage: ``python studies/hex3d_elongated.py [--preset coarse] [--layout tensor]
[--aspects 1.5 2] [--ratios 1] [--out docs/data/hex3d_elongated.jsonl]``
(``--layout``: the gel's ``mesh.gel_layout``, recorded as ``gel_layout`` with the cell
and gel sizes the preset stands for; records without it are the tensor layout's).
The attached bonded half-ellipsoid (``geometry.cell_aspect``; 1 is the round cell) under the gel of
``studies/hex3d_vs_axisym.py`` (3 D0 thick, a quarter box of half-width 10 D0), at each
E_cell/E_gel of ``--ratios``, pressed by 0.5 D0; one JSON line per solve with the
footprint (``Result.footprint``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from _hex3d_record import append_record, solve_record
from hex3d_vs_axisym import mesh_of


def main() -> None:
    from confiner import Config

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--preset", default="coarse")
    parser.add_argument("--layout", default="tensor", choices=["tensor", "transition"])
    parser.add_argument("--aspects", type=float, nargs="+", default=[1.5, 2.0])
    parser.add_argument("--ratios", type=float, nargs="+", default=[1.0])
    parser.add_argument("--out", default="docs/data/hex3d_elongated.jsonl")
    parser.add_argument(
        "--table",
        metavar="RUNS.jsonl",
        help="instead of solving: write the elongation factor table of these runs to --out "
        "(confiner/data/elongation.json: k = (lambda_area - 1) / (lambda_area of the round "
        "cell - 1) per aspect and ratio)",
    )
    args = parser.parse_args()
    if args.table:
        write_table(args.table, args.out)
        return
    for ratio, aspect in ((r, a) for r in args.ratios for a in args.aspects):
        config = Config().with_updates(
            {
                "model.kinematics": "3d",
                "mesh.preset": args.preset,
                "mesh.gel_layout": args.layout,
                "cell.modulus_ratio": ratio,
                "geometry.gel_height": 3.0,
                "geometry.gel_radius": 10.0,
                "geometry.cell_aspect": aspect,
            }
        )
        fields: dict[str, object] = {"aspect": aspect, "ratio": ratio, "preset": args.preset}
        if args.layout != "tensor":
            fields["gel_layout"] = args.layout
            fields["cell"], fields["gel_size"] = mesh_of(args.preset, args.layout)
        record = solve_record(config, **fields)
        append_record(record, args.out)


def write_table(runs: str, out: str) -> None:
    """The elongation factors k(aspect, ratio) of the runs, as JSON (see ``--table``)."""
    import subprocess

    rows = [json.loads(line) for line in Path(runs).read_text().splitlines() if line.strip()]
    rows = [r for r in rows if r.get("lambda_area") and r.get("ratio")]
    aspects = sorted({float(r["aspect"]) for r in rows})
    ratios = sorted({float(r["ratio"]) for r in rows})
    area = {(float(r["aspect"]), float(r["ratio"])): float(r["lambda_area"]) for r in rows}
    if aspects[0] != 1.0 or any((a, q) not in area for a in aspects for q in ratios):
        raise SystemExit("the runs need every aspect (1 among them) at every ratio")
    k = [[(area[(a, q)] - 1.0) / (area[(1.0, q)] - 1.0) for q in ratios] for a in aspects]
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=False
    ).stdout.strip()
    table = {
        "aspects": aspects,
        "ratios": ratios,
        "k": k,
        "lambda_area": [[area[(a, q)] for q in ratios] for a in aspects],
        "source": {
            "study": "studies/hex3d_elongated.py",
            "runs": Path(runs).name,
            "mesh": sorted({str(r.get("preset")) for r in rows}),
            "statuses": sorted({str(r.get("status")) for r in rows}),
            "model": "3D quarter model, attached bonded half-ellipsoid, gel 3 D0 thick, box "
            "half-width 10 D0, travel 0.5 D0",
            "commit": commit or "not recorded",
        },
    }
    Path(out).write_text(json.dumps(table, indent=1) + "\n", encoding="utf-8")
    print(f"wrote {out}: k at aspects {aspects} x ratios {ratios}")


if __name__ == "__main__":
    main()
