"""Two neighbouring cells in 3D: how much a neighbour shields a cell.

Usage: ``python studies/hex3d_neighbours.py [--distances 1.5 2 3 5] [--travel 0.25]
[--out docs/data/hex3d_neighbours.jsonl]``. The attached bonded hemisphere, E_cell/E_gel
= 1, under a gel 3 D0 thick (box half-width 10 D0), with an identical cell at centre
distance ``distance`` D0 along +x (``geometry.neighbour_distance``: the half model, the
mid-plane a symmetry plane), pressed by ``travel`` (0.25 D0, as the unit-cell study: at
0.5 D0 the gel between close cells has no room left); and the same cell alone (the
quarter model of the same mesh, distance recorded as null). The coarse tensor mesh of
the unit-cell study, so that the two studies compare. One JSON line per solve,
appended as it finishes (a rerun skips the distances on file).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from _hex3d_record import append_record, solve_record

GEL_HEIGHT, HALF_WIDTH = 3.0, 10.0


def case(distance: float | None, travel: float) -> dict[str, object]:
    from confiner import Config

    updates: dict[str, object] = {
        "model.kinematics": "3d",
        "mesh.preset": "coarse",
        "mesh.gel_layout": "tensor",
        "cell.modulus_ratio": 1.0,
        "geometry.gel_height": GEL_HEIGHT,
        "geometry.gel_radius": HALF_WIDTH,
        "load.displacement": travel,
    }
    if distance is not None:
        updates |= {"geometry.symmetry": "half", "geometry.neighbour_distance": distance}
    return solve_record(Config().with_updates(updates), distance=distance, travel=travel)


def table(records: list[dict[str, object]]) -> str:
    """Each distance against the cell alone: widening towards and away from the
    neighbour, across, and of the area-equivalent diameter (the piston forces are of
    gel boxes of different areas, so they are not compared)."""
    alone = [r for r in records if r["distance"] is None]
    if not alone:
        return "(no isolated cell on file)"
    ref = alone[0]
    rows = [
        "| distance / D0 | lambda towards | lambda away | lambda across (y) | lambda_area | "
        "(lambda_area - 1) / alone | penetration | Newton | wall |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    la = float(ref["lambda_area"])  # type: ignore[arg-type]
    for r in sorted(
        (r for r in records if r["distance"] is not None),
        key=lambda rec: float(rec["distance"]),  # type: ignore[arg-type]
    ):
        rows.append(
            f"| {float(r['distance']):g} | {float(r['lambda_plus_x']):.4f} | "  # type: ignore[arg-type]
            f"{float(r['lambda_minus_x']):.4f} | {float(r['lambda_y']):.4f} | "  # type: ignore[arg-type]
            f"{float(r['lambda_area']):.4f} | "  # type: ignore[arg-type]
            f"{(float(r['lambda_area']) - 1) / (la - 1):.3f} | "  # type: ignore[arg-type]
            f"{float(r['max_penetration']):.1e} | {r['newton_iterations']} | "  # type: ignore[arg-type]
            f"{float(r['wall_s']):.0f} s |"  # type: ignore[arg-type]
        )
    rows.append(
        f"| alone | {float(ref['lambda_x']):.4f} | {float(ref['lambda_x']):.4f} | "  # type: ignore[arg-type]
        f"{float(ref['lambda_y']):.4f} | {la:.4f} | 1 | "
        f"{float(ref['max_penetration']):.1e} | {ref['newton_iterations']} | "  # type: ignore[arg-type]
        f"{float(ref['wall_s']):.0f} s |"  # type: ignore[arg-type]
    )
    return "\n".join(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--distances", type=float, nargs="+", default=[1.5, 2.0, 3.0, 5.0])
    parser.add_argument("--travel", type=float, default=0.25)
    parser.add_argument("--out", default="docs/data/hex3d_neighbours.jsonl")
    parser.add_argument("--table", action="store_true", help="print the markdown table only")
    args = parser.parse_args()
    out = Path(args.out)
    records = [json.loads(line) for line in out.read_text().splitlines()] if out.exists() else []
    if args.table:
        print(table(records))
        return
    done = {(r["distance"], r["travel"]) for r in records}
    for distance in [None, *args.distances]:
        if (distance, args.travel) not in done:
            append_record(case(distance, args.travel), out)


if __name__ == "__main__":
    main()
