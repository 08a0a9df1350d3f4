"""What the material law changes: the identified E_cell under six laws (docs/materials.md).

For measured lambda_d = Df/D0 = 1.1, 1.25, 1.5 and 2.0, identifies E_cell/E_gel on
the default model with exact forward solves (:func:`confiner.identify.identify_one`,
|lambda_d - Df/D0| <= 1e-4, warm-started from the shipped neo-Hooke curve) for the
cell under neo-Hooke (eq. 5), Mooney-Rivlin (C01 fraction 0.25 and 0.5) and Ogden
(N = 1, alpha = -2, 5, 9); the gel stays neo-Hookean. Every law has the same
small-strain E and nu, so the differences are the law's finite-strain response.
The identifications go to ``docs/data/materials.json`` (a rerun reuses the rows
already there) and the page is rendered from that file.
Usage: ``python studies/material_laws.py [--workers N] [--render-only]``.
"""

from __future__ import annotations

import argparse
import json
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "docs" / "data" / "materials.json"
PAGE = ROOT / "docs" / "materials.md"
TARGETS = (1.1, 1.25, 1.5, 2.0)
LAWS: dict[str, dict[str, Any]] = {
    "neo-Hooke (eq. 5)": {"cell.material": "neo_hooke"},
    "Mooney-Rivlin, C01 fraction 0.25": {"cell.material": "mooney_rivlin",
                                         "cell.mooney_rivlin_c01_fraction": 0.25},
    "Mooney-Rivlin, C01 fraction 0.5": {"cell.material": "mooney_rivlin",
                                        "cell.mooney_rivlin_c01_fraction": 0.5},
    "Ogden, N = 1, alpha = -2": {"cell.material": "ogden", "cell.ogden_alpha": [-2.0]},
    "Ogden, N = 1, alpha = 5": {"cell.material": "ogden", "cell.ogden_alpha": [5.0]},
    "Ogden, N = 1, alpha = 9": {"cell.material": "ogden", "cell.ogden_alpha": [9.0]},
}  # fmt: skip
#: Any D0 and E_gel give the same ratio (the model is dimensionless).
D0_UM, E_GEL_KPA = 10.0, 1.0


def identify(law: str, target: float) -> dict[str, Any]:
    """One exact identification (runs in a worker)."""
    os.environ.setdefault("CONFINER_KERNEL_THREADS", "1")
    from confiner import Config
    from confiner.curves import default_curve
    from confiner.identify import identify_one

    config = Config().with_updates(LAWS[law])
    out = identify_one(D0_UM, target * D0_UM, E_GEL_KPA, config=config, curve=default_curve())
    return {
        "law": law,
        "lambda_d_target": target,
        "status": out.status,
        "reason": out.reason,
        "modulus_ratio": out.modulus_ratio,
        "lambda_d": out.lambda_d,
        "n_solves": out.n_solves,
        "wall_time_s": out.wall_time_s,
        "config": config.cell.__dict__ | {"ogden_alpha": list(config.cell.ogden_alpha),
                                          "ogden_mu_fractions":
                                          list(config.cell.ogden_mu_fractions)},
    }  # fmt: skip


def _load() -> list[dict[str, Any]]:
    return json.loads(DATA.read_text())["rows"] if DATA.exists() else []


def _save(rows: list[dict[str, Any]]) -> None:
    from confiner import __version__
    from confiner.curves import write_atomic

    body = {"confiner_version": __version__, "study": "studies/material_laws.py", "rows": rows}
    write_atomic(DATA, json.dumps(body, indent=1) + "\n")


def compute(workers: int) -> list[dict[str, Any]]:
    # an out-of-range answer is an answer (a cell softer than the search limit)
    rows = [r for r in _load() if r["status"] in ("ok", "out_of_range")]
    done = {(r["law"], r["lambda_d_target"]) for r in rows}
    # target by target, so that an interrupted run leaves whole columns
    todo = [(law, t) for t in TARGETS for law in LAWS if (law, t) not in done]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(identify, law, t) for law, t in todo]
        for future in as_completed(futures):
            row = future.result()
            keys = ("law", "lambda_d_target", "status", "modulus_ratio", "n_solves")
            print(json.dumps({k: row[k] for k in keys}), flush=True)
            rows.append(row)
            _save(rows)
    return rows


def render(rows: list[dict[str, Any]]) -> str:
    from confiner.identify._exact import LOG10_RATIO_LIMITS

    table = {(r["law"], r["lambda_d_target"]): r for r in rows}
    base = "neo-Hooke (eq. 5)"
    head = "| law | " + " | ".join(f"lambda_d = {t:g}" for t in TARGETS) + " |"
    lines = [head, "|---|" + "---|" * len(TARGETS)]
    for law in LAWS:
        cells = []
        for t in TARGETS:
            row, ref = table.get((law, t)), table.get((base, t))
            if row is not None and row["status"] == "out_of_range":
                cells.append(
                    f"< {10.0 ** LOG10_RATIO_LIMITS[0]:.3g} (softer than the search limit)"
                )
                continue
            if row is None or row["status"] != "ok":
                cells.append("not computed" if row is None else row["status"])
                continue
            text = f"{row['modulus_ratio']:.4g}"
            if law != base and ref is not None and ref["status"] == "ok":
                text += f" ({100.0 * (row['modulus_ratio'] / ref['modulus_ratio'] - 1.0):+.1f} %)"
            cells.append(text)
        lines.append(f"| {law} | " + " | ".join(cells) + " |")
    n_solves = sum(int(r["n_solves"]) for r in rows)
    spread = []
    for t in TARGETS:
        ref = table.get((base, t))
        others = [table.get((law, t)) for law in LAWS if law != base]
        done = [r for r in others if r is not None and r["status"] == "ok"]
        if ref is None or ref["status"] != "ok" or not done:
            continue
        change = [100.0 * (r["modulus_ratio"] / ref["modulus_ratio"] - 1.0) for r in done]
        beyond = sum(1 for r in others if r is not None and r["status"] == "out_of_range")
        extra = f" ({beyond} more beyond the search limit)" if beyond else ""
        spread.append(f"{min(change):+.1f} % to {max(change):+.1f} %{extra} at lambda_d = {t:g}")
    summary = (
        "Relative to neo-Hooke, the other laws identify E_cell from " + "; ".join(spread) + "."
        if spread
        else ""
    )
    return TEMPLATE.format(
        table="\n".join(lines),
        n_solves=n_solves,
        summary=summary,
        tol_e=_e_tolerance(),
        limit=10.0 ** LOG10_RATIO_LIMITS[0],
        missing=(
            ' "not computed": the study was stopped before that identification (rerunning '
            "the script completes the table)."
            if any((law, t) not in table for law in LAWS for t in TARGETS)
            else ""
        ),
    )


def _e_tolerance() -> str:
    """The lambda_d tolerance as a relative error in E, from the shipped curve's slope."""
    import numpy as np

    from confiner.curves import default_curve

    curve = default_curve()
    slope = np.gradient(curve.lambda_d, np.log(curve.ratio))
    at = np.interp(TARGETS, curve.lambda_d, slope)  # lambda_d rises as the ratio falls
    return f"{100.0 * 1e-4 / np.abs(at).min():.2g} %"


TEMPLATE = """# What the material law changes

<!-- Generated by studies/material_laws.py from docs/data/materials.json; do not edit. -->

The seed thesis names the material law as the first source of error of the
identified stiffness. This page puts a number on it: the same measured
lambda_d = Df/D0 identified on the default model (attached hemisphere, axisymmetric,
nu = 0.49 for cell and gel, neo-Hookean gel) with the cell under six hyperelastic
laws that all have the **same small-strain Young's modulus and Poisson's ratio**.
Each entry is E_cell/E_gel from exact forward solves (`confiner.identify.identify_one`,
|lambda_d - Df/D0| <= 1e-4, at most {tol_e} in E by the neo-Hooke curve's slope
d lambda_d / d ln E at these lambda_d); in brackets the difference from neo-Hooke.
The exact search stops at E_cell/E_gel = {limit:.3g}, the softest modulus it tries; a
law that needs a softer cell for that lambda_d is marked so.
{n_solves} forward solves in all.{missing}

{table}

{summary}

Even at the smallest widening the laws differ by far more than the identification
tolerance, so the confined cell is strained beyond the range where the small-strain
moduli alone decide the answer: with E and nu fixed, the choice of law is a
first-order modelling decision, as the seed thesis says.

## The laws and their parameters

All are compressible in the style of seed eq. (5), stress-free at F = I, with the
small-strain shear modulus mu = E / (2 (1 + nu)) and Lamé lambda = E nu / ((1 + nu)(1 - 2nu))
of the configured `cell.modulus_ratio` (gel: 1) and `cell.nu`:

- **neo-Hooke** (`cell.material = "neo_hooke"`, eq. 5):
  Psi = mu/2 (I1 - 3) - mu ln J + lambda/2 (ln J)^2.
- **Mooney-Rivlin** (`"mooney_rivlin"`):
  Psi = C10 (I1 - 3) + C01 (I2 - 3) - 2 (C10 + 2 C01) ln J + lambda_MR/2 (ln J)^2, with
  f = `cell.mooney_rivlin_c01_fraction` = C01 / (C10 + C01) in [0, 0.9]:
  C10 = (1 - f) mu / 2, C01 = f mu / 2 (so mu = 2 (C10 + C01)), and
  **lambda_MR = lambda - 4 C01 = lambda - 2 f mu**: about F = I the I2 term adds 4 C01 to the first
  Lamé parameter (Psi ~ 2 (C10 + C01) E:E + (lambda_MR/2 + 2 C01)(tr E)^2, E the
  Green-Lagrange strain), so this choice keeps the small-strain E and nu exact.
  lambda_MR >= 0 needs nu >= f / (1 + 2 f) (0.32 at f = 0.9; the configuration checks it).
  f = 0 is eq. (5).
- **Ogden** (`"ogden"`, seed eq. 34 with N terms):
  Psi = sum_p mu_p/alpha_p (l1^alpha_p + l2^alpha_p + l3^alpha_p - 3)
  - (sum_p mu_p) ln J + lambda/2 (ln J)^2 (l_i the principal stretches),
  `cell.ogden_alpha` = [alpha_1, ...] (non-zero), `cell.ogden_mu_fractions` = [f_1, ...]
  (each in (0, 1], summing to 1): term p carries the share f_p of the initial
  shear modulus mu0 = sum_p mu_p alpha_p / 2 = mu, so **mu_p = 2 f_p mu / alpha_p** (negative for a
  negative alpha_p; mu_p alpha_p > 0 always). The small-strain Lamé parameters are exactly mu
  and lambda, so lambda is used unchanged. N = 1, alpha = 2 is eq. (5).
  The tangent uses the eigen-decomposition of C with divided differences of
  s(c) = sum_p mu_p c^(alpha_p/2 - 1) evaluated without cancellation and replaced by their
  limit at equal stretches (F = I, equibiaxial states), so no perturbation is needed.

On the command line: `--set cell.material=ogden --set "cell.ogden_alpha=[5.0]"`
(TOML lists); `confiner curve build --set cell.material=...` builds a master curve
for any law and `confiner identify --curve FILE` uses it. The same keys exist for
the gel (`gel.material`, ...).

## Cost

A body with Mooney-Rivlin or Ogden runs compiled element kernels too
(`fem/_compiled_laws.py`: the law per Gauss point, closed-form eigenpairs of the
block-diagonal C, an allocation-free PSD projection). `python benchmarks/materials.py`
times the default solve with the law in the cell against neo-Hooke in the same run;
on the shared 2-core development machine (fastest of 2, heavily loaded) it measured
1.14x (Mooney-Rivlin 0.5), 1.20x (Ogden alpha = 5) and 1.21x (Ogden, 3 terms) the
neo-Hooke time, 1.12-1.18x per Newton iteration.

## How it is checked

Tangents against central finite differences (1e-6 relative, including F = I and
equal stretches); uniaxial stress, equibiaxial and simple shear against the
principal-stretch closed forms (1e-10); the neo-Hooke limits to round-off and, in a
full solve, to 1e-8 in lambda_d; patch tests on distorted meshes (1e-8); compiled
kernels against the numpy routines (1e-13); convergence of Mooney-Rivlin f = 0.5
and Ogden alpha = 5 at E_cell/E_gel = 100, 1, 0.1 and 0.01
(`tests/unit/test_material_laws.py`, `tests/unit/test_compiled_laws.py`,
`tests/verification/test_patch_laws.py`, `tests/verification/test_material_models.py`).

Regenerate with `python studies/material_laws.py` (raw rows in
`docs/data/materials.json`).
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--render-only", action="store_true")
    args = parser.parse_args()
    rows = _load() if args.render_only else compute(args.workers)
    from confiner.curves import write_atomic

    write_atomic(PAGE, render(rows))
    print(f"wrote {PAGE.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
