"""lambda_d against cell spacing in a culture: the unit cell under a piston pressure.

Solves the unit cell (``geometry.cell_spacing``, roller outer side, pressure mode)
for spacings 1.2 to 10 D0, the laterally infinite gel around an isolated cell (a
roller at 50 D0, checked against 100 D0) and today's free-sided isolated cell
(the 50 D0 disc of the seed), at P/E_gel = 0.01 and 0.05 and E_cell/E_gel = 0.1, 1
and 10; writes ``docs/culture.md`` (a table and one chart, ``docs/img/culture.png``).
Every solve is one JSON line in ``docs/data/culture_runs.jsonl`` (resumed by key).

Usage: ``PYTHONPATH=src:. python studies/unit_cell_spacing.py [--workers 2] [--mesh coarse]``.
"""

from __future__ import annotations

import argparse
import json
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

SPACINGS = (1.2, 1.5, 2.0, 3.0, 5.0, 10.0)
MAIN_SPACINGS = (1.2, 2.0, 5.0, 10.0)
PRESSURES = (0.01, 0.05)
RATIOS = (0.1, 1.0, 10.0)
#: Laterally infinite gel: a roller at this radius, and at twice it for the check.
INFINITE_RADIUS = 50.0
ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "docs" / "data" / "culture_runs.jsonl"
PAGE = ROOT / "docs" / "culture.md"
CHART = ROOT / "docs" / "img" / "culture.png"


def cases(mesh: str) -> list[dict[str, Any]]:
    """Every solve of the study as a dict of dotted configuration keys (and a label).

    In the order they are run, so that a partial run is the most useful one: per
    pressure and modulus ratio the culture at 2 D0, the infinite and the free gel;
    then the spacings 1.2, 5 and 10; the check of the infinite gel's radius; then the
    spacings 1.5 and 3.
    """
    tiers: list[list[dict[str, Any]]] = [[] for _ in range(4)]
    for p in PRESSURES:
        for ratio in RATIOS:
            common = {
                "mesh.preset": mesh,
                "cell.modulus_ratio": ratio,
                "load.mode": "pressure",
                "load.pressure_ratio": p,
            }
            for s in SPACINGS:
                case = {"geometry": f"spacing {s:g}", **common, "geometry.cell_spacing": s}
                tiers[0 if s == 2.0 else 1 if s in MAIN_SPACINGS else 2].append(case)
            tiers[0].append(
                {
                    "geometry": f"roller {INFINITE_RADIUS:g}",
                    **common,
                    "geometry.lateral": "roller",
                    "geometry.gel_radius": INFINITE_RADIUS,
                }
            )
            tiers[0].append({"geometry": "free 50", **common})
            tiers[3].append(
                {
                    "geometry": f"roller {2 * INFINITE_RADIUS:g}",
                    **common,
                    "geometry.lateral": "roller",
                    "geometry.gel_radius": 2 * INFINITE_RADIUS,
                }
            )
    tiers[3].sort(key=lambda case: -case["cell.modulus_ratio"])  # the quick ones first
    return [case for i in (0, 1, 3, 2) for case in tiers[i]]


def key(case: dict[str, Any]) -> str:
    return json.dumps(case, sort_keys=True)


def solve(case: dict[str, Any]) -> dict[str, Any]:
    from confiner import Config, simulate

    config = Config().with_updates({k: v for k, v in case.items() if k != "geometry"})
    start = time.perf_counter()
    r = simulate(config)
    return {
        "key": key(case),
        **case,
        "status": r.status,
        "reason": r.reason,
        "lambda_d": r.lambda_d,
        "height": r.height,
        "travel": r.displacement,
        "piston_pressure": r.piston_pressure,
        "newton_iterations": r.newton_iterations,
        "wall_s": time.perf_counter() - start,
    }


def run(mesh: str, workers: int) -> list[dict[str, Any]]:
    done = {}
    if RUNS.exists():
        for line in RUNS.read_text().splitlines():
            rec = json.loads(line)
            done[rec["key"]] = rec
    todo = [c for c in cases(mesh) if key(c) not in done] if workers else []
    if not todo:
        return [done[key(c)] for c in cases(mesh) if key(c) in done]
    RUNS.parent.mkdir(parents=True, exist_ok=True)
    with ProcessPoolExecutor(workers) as pool, RUNS.open("a") as fh:
        futures = [pool.submit(solve, c) for c in todo]
        for f in as_completed(futures):
            rec = f.result()
            fh.write(json.dumps(rec) + "\n")
            fh.flush()
            done[rec["key"]] = rec
            print(
                rec["geometry"],
                rec["cell.modulus_ratio"],
                rec["load.pressure_ratio"],
                rec["status"],
                f"{rec['lambda_d']:.5f}",
                rec["newton_iterations"],
                f"{rec['wall_s']:.0f} s",
                flush=True,
            )
    return [done[key(c)] for c in cases(mesh)]


def _cell(rec: dict[str, Any] | None) -> str:
    if rec is None:
        return "not run"
    return f"{rec['lambda_d']:.4f}" if rec["status"] == "converged" else rec["status"]


def page(records: list[dict[str, Any]], mesh: str) -> str:
    from confiner.model._unit_cell import confined_modulus

    by = {(r["geometry"], r["cell.modulus_ratio"], r["load.pressure_ratio"]): r for r in records}
    columns = [f"spacing {s:g}" for s in SPACINGS] + [f"roller {INFINITE_RADIUS:g}", "free 50"]
    heads = [f"{s:g}" for s in SPACINGS] + ["isolated, infinite gel", "isolated, free 50 D0 disc"]
    lines = [
        "# A culture under the confiner: lambda_d against cell spacing",
        "",
        "Generated by `studies/unit_cell_spacing.py` (every solve in",
        "`docs/data/culture_runs.jsonl`); pressure load, attached bonded hemisphere,",
        f"axisymmetric, nu = 0.49, gel 39 D0 thick, mesh `{mesh}`.",
        "",
        "## The model",
        "",
        "The piston presses one gel on a whole culture, so every cell carries the",
        "pressure times its share of the dish, P s^2 for cells s apart on a square",
        "array (`geometry.cell_spacing = s` in D0; a hexagonal array of the same density",
        "has the same area per cell). The unit cell around one cell is replaced by the",
        "axisymmetric cylinder of the same area, radius s / sqrt(pi), whose side is a",
        "symmetry plane: a roller (`geometry.lateral = roller`, u_r = 0, u_z free). An",
        "isolated cell under a laterally infinite gel is the same roller at a large",
        f"radius ({INFINITE_RADIUS:g} D0). Today's model, the seed's 50 D0 gel disc with a",
        "free side, is the last column.",
        "",
        "Far from the cells the gel is in confined compression, strain P / M with",
        f"M = {confined_modulus(0.49):.1f} E_gel at nu = 0.49: P/E_gel = 0.01 compresses",
        f"the gel by {0.01 / confined_modulus(0.49):.2%}, 0.05 by "
        f"{0.05 / confined_modulus(0.49):.2%}; the largest meaningful",
        "pressure is about 0.2 E_gel (1 % far-field strain; beyond it the gel, not the",
        "cells, takes the load and the vacuum of a real confiner is exhausted).",
        "",
        "## lambda_d = D_final / D0",
        "",
        "Columns: the cell spacing s / D0 of the culture, then the isolated cell.",
        "",
        "| P/E_gel | E_cell/E_gel | " + " | ".join(heads) + " |",
        "|---" * (2 + len(heads)) + "|",
    ]
    for p in PRESSURES:
        for ratio in RATIOS:
            row = [_cell(by.get((c, ratio, p))) for c in columns]
            lines.append(f"| {p:g} | {ratio:g} | " + " | ".join(row) + " |")
    lines += ["", "![lambda_d against spacing](img/culture.png)", ""]
    lines += conclusions(by)
    lines += [
        "## Is the infinite gel wide enough?",
        "",
        f"The roller at {INFINITE_RADIUS:g} D0 against {2 * INFINITE_RADIUS:g} D0 (relative "
        "change of lambda_d):",
        "",
        "| P/E_gel | E_cell/E_gel | change |",
        "|---|---|---|",
    ]
    for p in PRESSURES:
        for ratio in RATIOS:
            a = by.get((f"roller {INFINITE_RADIUS:g}", ratio, p))
            b = by.get((f"roller {2 * INFINITE_RADIUS:g}", ratio, p))
            if a is None or b is None:
                continue
            ok = a["status"] == b["status"] == "converged"
            change = f"{b['lambda_d'] / a['lambda_d'] - 1:.1e}" if ok else "n/a"
            lines.append(f"| {p:g} | {ratio:g} | {change} |")
    lines += range_section()
    lines += [
        "",
        "## Cost",
        "",
        "Newton iterations and wall time per solve (2 workers on a shared 2-core machine):",
        "",
        "| case | iterations | wall s |",
        "|---|---|---|",
    ]
    for r in records:
        lines.append(
            f"| {r['geometry']}, ratio {r['cell.modulus_ratio']:g}, P {r['load.pressure_ratio']:g}"
            f" | {r['newton_iterations']} | {r['wall_s']:.0f} |"
        )
    return "\n".join(lines) + "\n"


def range_section() -> list[str]:
    """The pressure mode's range scan (``studies/pressure_range.py``), if it has run."""
    runs = ROOT / "docs" / "data" / "pressure_range.jsonl"
    if not runs.exists():
        return []
    from studies.pressure_range import page as range_table

    return [
        "",
        "## The pressure mode over its range",
        "",
        "`studies/pressure_range.py` (coarse mesh): from the just-touching state,",
        "P/E_gel = 1e-5, to the largest meaningful pressure, 0.2 (above); E_cell/E_gel 100",
        "to 0.01; the unit cell at 2 D0 and the free 50 D0 disc. `invalid` is a converged",
        "state that fails a validity check (on the coarse mesh: a penetration above 1e-3 D0,",
        "a mesh limit, not the solver's).",
        "",
        range_table(),
    ]


def _widening(rec: dict[str, Any] | None) -> float | None:
    ok = rec is not None and rec["status"] == "converged"
    return rec["lambda_d"] - 1.0 if ok else None  # type: ignore[index]


def conclusions(by: dict[tuple[str, float, float], dict[str, Any]]) -> list[str]:
    """The page's answer, in words, from the numbers of the table."""
    out = ["## What this means for an experiment", ""]
    rows = []
    for p in PRESSURES:
        for ratio in RATIOS:
            iso = _widening(by.get((f"roller {INFINITE_RADIUS:g}", ratio, p)))
            free = _widening(by.get(("free 50", ratio, p)))
            dense = _widening(by.get(("spacing 2", ratio, p)))
            if iso is None or not iso > 0:
                continue
            near = [
                s
                for s in SPACINGS
                if (w := _widening(by.get((f"spacing {s:g}", ratio, p)))) is not None
                and abs(w / iso - 1) < 0.05
            ]
            rows.append(
                f"| {p:g} | {ratio:g} | "
                + (f"{dense / iso:.0%}" if dense is not None else "not run")
                + " | "
                + (f"{free / iso - 1:+.1%}" if free is not None else "not run")
                + " | "
                + (f"{min(near):g}" if near else "beyond the spacings run")
                + " |"
            )
    out += [
        "| P/E_gel | E_cell/E_gel | widening at 2 D0 spacing, of the isolated cell's | "
        "free 50 D0 disc against the infinite gel (widening) | smallest spacing within 5 % |",
        "|---|---|---|---|---|",
        *rows,
        "",
        "In words. The piston's pressure is shared by every cell under the gel: each carries",
        "the pressure times its share of the dish. In a dense culture that share is small,",
        "and a cell widens much less under the same pressure than an isolated one (the",
        "second column). Today's model, an isolated cell under a free-sided gel disc, is a",
        "fair approximation (within a few percent of the widening) for an isolated cell,",
        "since the free disc and the laterally infinite gel agree (the third column), and",
        "for sparse cultures: cells further apart than the spacing in the last column",
        "(3 to 10 cell diameters, the more the lower the pressure: for 15 µm cells fewer",
        "than 490 to 44 cells per mm^2; 2 diameters apart is 1100 per mm^2). For denser",
        "cultures at a given pressure it overestimates the widening, and so underestimates",
        "the stiffness that a measured widening means: use",
        "the unit cell (`geometry.cell_spacing`, or `confiner simulate --cells-per-mm2 N",
        "--d0-um D`), with the pressure load.",
        "",
    ]
    return out


def chart(records: list[dict[str, Any]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    by = {(r["geometry"], r["cell.modulus_ratio"], r["load.pressure_ratio"]): r for r in records}
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for p, style in zip(PRESSURES, ("-", "--"), strict=True):
        for ratio, colour in zip(RATIOS, ("C3", "C0", "C2"), strict=True):
            pts = [
                (s, by[(f"spacing {s:g}", ratio, p)])
                for s in SPACINGS
                if (f"spacing {s:g}", ratio, p) in by
            ]
            xs = [s for s, r in pts if r["status"] == "converged"]
            ys = [r["lambda_d"] for _, r in pts if r["status"] == "converged"]
            ax.plot(
                xs,
                ys,
                style,
                color=colour,
                marker="o",
                label=f"E_cell/E_gel {ratio:g}, P/E_gel {p:g}",
            )
            inf = by.get((f"roller {INFINITE_RADIUS:g}", ratio, p))
            if inf is not None and inf["status"] == "converged":
                ax.axhline(inf["lambda_d"], color=colour, ls=style, lw=0.6, alpha=0.6)
    ax.set_xscale("log")
    ax.set_xticks(SPACINGS, [f"{v:g}" for v in SPACINGS])
    ax.minorticks_off()
    ax.set_xlabel("cell spacing / D0 (thin lines: isolated cell, infinite gel)")
    ax.set_ylabel("lambda_d = D_final / D0")
    ax.legend(fontsize=7)
    fig.tight_layout()
    CHART.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(CHART, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--mesh", default="coarse")
    parser.add_argument("--page-only", action="store_true")
    args = parser.parse_args()
    records = run(args.mesh, args.workers) if not args.page_only else run(args.mesh, 0)
    chart(records)
    PAGE.write_text(page(records, args.mesh))
