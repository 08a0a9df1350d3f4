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
        viscoelastic=VISCOELASTIC,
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


#: The viscoelastic section of the page (its figures from tests/verification/test_sls.py,
#: tests/verification/test_viscoelastic_model.py and tests/unit/test_viscoelastic*.py).
_VISCOELASTIC_ROWS = [
    (
        "step potential's stress and tangent against central differences (neo-Hooke, "
        "Mooney-Rivlin, Ogden; near F = I and at stretches 0.7-1.4, with a history)",
        "1e-10 to 3e-10",
        "1e-6",
    ),
    (
        "SLS relaxation, uniaxial stress, strain 1e-4, fast ramp then hold, dt = tau/2 "
        "... tau/16, against the closed form (E_0, E_inf, tau_E = tau (3K + G_0)/(3K + "
        "G_inf))",
        "5.8e-4, 1.8e-4, 1.7e-4, 1.7e-4",
        "1e-3",
    ),
    (
        "its order in dt (successive differences)",
        "2.00",
        "1.8-2.2",
    ),
    (
        "two-term Prony relaxation, uniaxial strain (a prescribed piecewise-linear "
        "strain): error, change between dt levels",
        "1.2e-4 (the small-strain error) on every level; changes 1.8e-7 to 1.1e-8",
        "1e-3; 1e-6",
    ),
    (
        "SLS creep, uniaxial strain, stress ramp then hold (tau_c = tau M_0/M_inf)",
        "1.9e-4, 9.4e-5, 1.1e-4, 1.1e-4; order 2.00",
        "1e-3; 1.8-2.2",
    ),
    (
        "a cut-back against the same steps without one (homogeneous block)",
        "0 (bitwise)",
        "1e-11",
    ),
    (
        "confiner model (coarse, 10 x 10 D0 gel, E_cell/E_gel = 1, travel 0.5): g = 0 "
        "against the elastic model",
        "0 (bitwise)",
        "1e-12",
    ),
    (
        "ramp over 1e-6 tau against the elastic lambda_d of the base law",
        "2.3e-8",
        "1e-3",
    ),
    (
        "ramp over 1 tau, hold to 1000 tau, against the elastic lambda_d of the relaxed law",
        "1.9e-6",
        "1e-3",
    ),
]
VISCOELASTIC = (
    """## Viscoelastic laws

Any of the laws above can relax: `cell.prony_fractions = [g_1, ...]` and
`cell.prony_times = [tau_1, ...]` (the same for `gel.`) wrap it in
`confiner.materials.Viscoelastic`, a finite-strain Prony series on its isochoric part
(Simo 1987; Holzapfel, *Nonlinear Solid Mechanics*, sec. 6.10). Empty lists (the
default) leave the law elastic.

- **The configured law is the instantaneous response** (E_0: the glassy modulus of a
  sudden deformation, as in Abaqus' `*VISCOELASTIC` and the standard linear solid's
  E_0). Its isochoric part W_iso(F) = W(J^(-1/3) F) relaxes with
  g(t) = g_inf + sum_i g_i exp(-t / tau_i), g(0) = 1, g_inf = 1 - sum g_i > 0; the
  volumetric rest stays elastic (the cell is nearly incompressible). At small strain:
  shear modulus G(t) = mu g(t), bulk modulus K constant; one term is the standard
  linear solid (SLS), with relaxed shear modulus g_inf mu and relaxed Young's modulus
  E_inf = 9 K g_inf mu / (3 K + g_inf mu) (not g_inf E_0, since K does not relax).
- **Parameters**: fractions g_i each in (0, 1), summing to < 1; times tau_i > 0 in units
  of the load program's time scale t_s (tau_i = tau_i [s] / t_s [s]; the default ramp
  of `load.displacement` lasts 1 t_s), one per fraction. A law with a Prony series
  needs `formulation = "displacement"` and a travel program (`load.mode = "displacement"`,
  or `solve(model, program=PistonProgram(...))`: ramps and holds); the pressure mode, a
  search over static solves, refuses it.
- **Time integration**: the exact exponential recurrence of the convolution for a
  fictitious stress linear over each step, h_i <- exp(-dt/tau_i) h_i +
  g_i gamma_i (S_bar_{n+1} - S_bar_n), gamma_i = tau_i/dt (1 - exp(-dt/tau_i)). With
  the history frozen, a step is the hyperelastic potential
  W(F) + a W(J^(-1/3) F) + 1/2 H : (C_bar - I), a = sum g_i (gamma_i - 1), H a constant
  history stress, so Newton keeps a symmetric tangent; the state (N + 1 stresses per
  Gauss point) is committed per step and restored on a cut-back. dt -> 0 is the
  instantaneous law, dt = inf the relaxed one (`Viscoelastic.relaxed`). The derivation
  is in the docstring of `confiner/materials/_viscoelastic.py`.
- **Literature values**: whole-cell SLS fits, e.g. Nguyen et al. 2010 (J R Soc
  Interface 7:1723), give the instantaneous and relaxed moduli and one relaxation
  time: g_1 = 1 - G_inf / G_0 and tau_1 in seconds over t_s.

```bash
confiner simulate --set "cell.prony_fractions=[0.6]" --set "cell.prony_times=[1.0]" --json
```

How it is checked (`tests/unit/test_viscoelastic.py`, `tests/unit/test_viscoelastic_cutback.py`,
`tests/verification/test_sls.py`, `tests/verification/test_viscoelastic_model.py`):

"""
    + "| check | measured | tolerance |\n|---|---|---|\n"
    + "".join(f"| {a} | {b} | {c} |\n" for a, b, c in _VISCOELASTIC_ROWS)
    + """
The exponential recurrence is exact where the strain is prescribed piecewise-linear
(uniaxial strain: no step-size error, only the O(1e-4) of small strain); where the
strain itself relaxes (uniaxial stress, creep) it converges at second order in dt,
against the first order of backward Euler. On the confiner model (g = 0.6) the
relaxed law's lambda_d = 1.2172 differs by 0.17 % from that of a neo-Hooke cell with
the relaxed small-strain moduli (E_inf, nu_inf): the two laws differ at finite strain,
so "the relaxed modulus" of this model is its relaxed law, `Viscoelastic.relaxed`.

Cost: a viscoelastic body runs the numpy element routines (its step potential carries
the state; no compiled kernel). On the default mesh (126 cell
elements) a default solve with a one-term cell took 1.0x and 1.4x the elastic solve's
time in two same-run rounds on the shared 2-core machine under a load of 6-7 (45.4 s
against 45.7 s, 75.3 s against 54.2 s; 53 against 52 Newton iterations): the linear
solves dominate both, the cell's assembly grows from 7.5 s to 9.4-15.7 s (its
tangent: ~19 ms per call for the 1134 Gauss points, on the active components only).
"""
)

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

{viscoelastic}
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
