"""Range scan: one forward solve per case, JSON lines to stdout.

Usage:

- ``python studies/range_scan.py "cell.modulus_ratio=0.1,model.kinematics=plane_strain" ...``
  (each argument is a comma-separated list of ``key=value`` overrides);
- without case arguments it runs the cases of docs/data/range.md on the small model
  (issue 2's range: E_cell/E_gel 100 to 0.01, nu 0.3 to 0.499, both kinematics, both
  cell shapes, both bases);
- ``--model default`` runs those cases on the default model instead;
- ``--select TEXT`` runs only the cases whose overrides contain TEXT (e.g.
  ``--select cell_height``: the spherical caps; ``--select cell_spacing``: the unit
  cell of a culture, on the default mesh whatever ``--model`` says);
- ``--workers N`` solves N cases at a time (processes);
- ``--table FILE.jsonl`` prints the markdown table of docs/data/range.md from the rows
  of an earlier scan instead of solving;
- ``--surfaces`` prints the section on the shipped master surfaces (the pressure mode
  on the laterally infinite gel): every grid point is a solve of the range, its status,
  penetration and Jacobian recorded in the table.
"""

from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor

from confiner import Config, simulate
from confiner.config import parse_assignments

SMALL = "mesh.preset=coarse,geometry.gel_radius=10,geometry.gel_height=10"
#: The cases' model prefix: the small model, or the default one (``--model default``).
MODELS = {"small": SMALL, "default": "mesh.preset=default"}
SPHERE = "geometry.cell_shape=suspended_sphere"
PLANE = "model.kinematics=plane_strain"
MIXED = "cell.formulation=mixed,gel.formulation=mixed,cell.nu=0.499,gel.nu=0.499"
UNIT_CELL = "mesh.preset=default,load.mode=pressure"
DEFAULT_CASES = [
    *(f"{SMALL},cell.modulus_ratio={r}" for r in (100, 10, 1, 0.3, 0.1, 0.03, 0.01)),
    *(f"{SMALL},{PLANE},cell.modulus_ratio={r}" for r in (100, 1, 0.1, 0.01)),
    *(f"{SMALL},{SPHERE},cell.modulus_ratio={r}" for r in (100, 1, 0.1, 0.01)),
    *(f"{SMALL},{PLANE},{SPHERE},cell.modulus_ratio={r}" for r in (1, 0.1, 0.01)),
    *(f"{SMALL},geometry.cell_base=sliding,cell.modulus_ratio={r}" for r in (0.1, 0.01)),
    *(
        f"{SMALL},cell.nu={nu},gel.nu={nu},cell.modulus_ratio={r}"
        for nu in (0.3, 0.499)
        for r in (100, 0.1, 0.01)
    ),
    f"{SMALL},{SPHERE},cell.nu=0.499,gel.nu=0.499,cell.modulus_ratio=0.01",
    f"{SMALL},{PLANE},cell.nu=0.3,gel.nu=0.3,cell.modulus_ratio=0.01",
    # The (stabilised) mixed element for both bodies at nu = 0.499.
    *(f"{SMALL},{MIXED},cell.modulus_ratio={r}" for r in (100, 1, 0.1, 0.01)),
    f"{SMALL},{MIXED},{PLANE},cell.modulus_ratio=0.01",
    f"{SMALL},{MIXED},{SPHERE},cell.modulus_ratio=0.01",
    f"{SMALL},{MIXED},geometry.cell_base=sliding,cell.modulus_ratio=0.01",
    # The unit cell of a culture (issue 20, geometry.cell_spacing): the default mesh in
    # the pressure mode, spacing x P/E_gel x ratio (the culture's range in
    # docs/culture.md and the pressure surfaces' P/E_gel range).
    *(
        f"{UNIT_CELL},geometry.cell_spacing={s},load.pressure_ratio={p},cell.modulus_ratio={r}"
        for s in (1.5, 3, 5)
        for p in (0.005, 0.1)
        for r in (100, 1, 0.1)
    ),
    # Spherical caps (issue 20): h0/D0 x ratio x kinematics x base, at the default travel.
    *(
        f"{SMALL},geometry.cell_height={h},{kin}geometry.cell_base={base},cell.modulus_ratio={r}"
        for h in (0.2, 0.3, 0.4, 0.5)
        for kin in ("", f"{PLANE},")
        for base in ("bonded", "sliding")
        for r in (100, 10, 1, 0.1, 0.01)
    ),
]


def solve(case: str) -> dict[str, object]:
    """One forward solve of ``case``; the row of the table."""
    r = simulate(Config().with_updates(parse_assignments(case.split(","))))
    return {
        "case": case,
        "status": r.status,
        "reason": r.reason,
        "lambda_d": r.lambda_d,
        "height": r.height,
        "cr": r.contact_radius,
        "F": r.piston_force,
        "P": r.piston_pressure,
        "delta": r.displacement,
        "V": r.volume_ratio,
        "E": r.energy,
        "minJ": r.min_jacobian,
        "pen": r.max_penetration,
        "it": r.newton_iterations,
        "convexified": r.convexified_steps,
        "t": round(r.wall_time_s, 1),
        "nodes": r.n_nodes,
    }


def table(rows: list[dict[str, object]]) -> str:
    """Markdown table of scan rows (the small-model prefix left out of the case)."""
    head = (
        "| case | status | lambda_d | height | V/V0 | min J | penetration (D0) "
        "| Newton it. (convexified) | time (s) |\n|---|---|---|---|---|---|---|---|---|"
    )
    lines = [head]
    for row in rows:
        case = str(row["case"])
        for prefix in MODELS.values():
            case = case.replace(f"{prefix},", "")
        lines.append(
            f"| {case} | {row['status']} | {row['lambda_d']:.4f} | {row['height']:.4f} "
            f"| {row['V']:.4f} | {row['minJ']:.3f} | {row['pen']:.1e} "
            f"| {row['it']} ({row.get('convexified', '-')}) | {row['t']} |"
        )
    return "\n".join(lines)


def surfaces_section() -> str:
    """Markdown: each shipped master surface's grid as a range scan (status per point)."""
    import numpy as np

    from confiner.curves import shipped_surfaces

    out = []
    for surface in sorted(shipped_surfaces().values(), key=lambda s: str(s.metadata.get("label"))):
        pts = surface.points
        ok = pts["status"] == "converged"
        values = np.unique(pts[surface.axis])
        out += [
            f"### {surface.metadata.get('label')}",
            "",
            f"{int(ok.sum())} of {len(ok)} grid points converged and valid; among them the "
            f"deepest penetration {float(np.max(pts['max_penetration'][ok])):.1e} D0, the "
            f"smallest Jacobian {float(np.min(pts['min_jacobian'][ok])):.3f}, at most "
            f"{int(np.max(pts['newton_iterations'][ok]))} Newton iterations. lambda_d per "
            f"E_cell/E_gel (rows) and {surface.axis} (columns); a point that did not converge "
            "shows its status:",
            "",
            "| E_cell/E_gel | " + " | ".join(f"{v:g}" for v in values) + " |",
            "|---|" + "---|" * len(values),
        ]
        for ratio in np.unique(pts["ratio"])[::-1]:
            cells = []
            for v in values:
                i = np.flatnonzero((pts["ratio"] == ratio) & (pts[surface.axis] == v))
                if len(i) == 0:
                    cells.append("missing")
                elif pts["status"][i[0]] == "converged":
                    cells.append(f"{pts['lambda_d'][i[0]]:.4f}")
                else:
                    cells.append(f"**{pts['status'][i[0]]}**")
            out.append(f"| {ratio:g} | " + " | ".join(cells) + " |")
        failed = np.flatnonzero(~ok)
        out.append("")
        for i in failed:
            out.append(
                f"- {pts['ratio'][i]:g}, {surface.axis} = {pts[surface.axis][i]:g}: "
                f"{pts['status'][i]} ({pts['reason'][i]})"
            )
        out.append("")
    return "\n".join(out)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("cases", nargs="*")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--model", choices=sorted(MODELS), default="small")
    ap.add_argument("--table", help="print the markdown table of these rows (JSON lines)")
    ap.add_argument("--select", help="run only the cases whose overrides contain this text")
    ap.add_argument("--surfaces", action="store_true", help="print the shipped surfaces' section")
    args = ap.parse_args(argv)
    if args.surfaces:
        print(surfaces_section())
        return
    if args.table:
        with open(args.table) as f:
            print(table([json.loads(line) for line in f if line.strip()]))
        return
    cases = args.cases or [c.replace(SMALL, MODELS[args.model]) for c in DEFAULT_CASES]
    if args.select:
        cases = [c for c in cases if args.select in c]
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        for row in pool.map(solve, cases):
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
