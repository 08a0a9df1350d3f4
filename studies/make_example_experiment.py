"""Make the shipped synthetic example experiment (src/confiner/data/examples/).

Two conditions (control, blebbistatin), three dishes each, six cells per dish
measured on gels of 5 and 15 kPa (three each). Every cell's modulus is drawn
from a log-normal distribution around the condition's true median, with a
dish-to-dish factor; its confined diameter is what the shipped master curve
(``confiner.curves.default_curve()``) predicts; both diameters then get
Gaussian measurement noise (sigma 0.3 µm) and are rounded to 0.1 µm, as a
microscope measurement would be. One row has its Df missing, so that a
per-row status shows. Nothing here is a real measurement.

Run from the repository root (rewrites the files; the test
``tests/identification/test_example_experiment.py`` checks that the shipped
files are exactly what this script makes):

    python studies/make_example_experiment.py
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np

SEED = 20261216
TRUE_MEDIAN_PA = {"control": 800.0, "blebbistatin": 400.0}
"""True median E_cell of each condition (Pa): blebbistatin halves it."""
CELL_LOG_SD = 0.35
"""Cell-to-cell scatter of ln E_cell."""
DISH_LOG_SD = 0.10
"""Dish-to-dish scatter of ln E_cell (a random intercept per dish)."""
DISHES = 3
CELLS_PER_DISH = 6
GELS_KPA = (5.0, 15.0)
SIGMA_D_UM = 0.3
D0_MEDIAN_UM, D0_LOG_SD = 15.0, 0.12
BAD_CELL = "blebbistatin-d2-c04"
"""This row's Df is left empty (an unmeasured cell)."""

FILE_STEM = "example_experiment"
OUT = Path(__file__).resolve().parents[1] / "src" / "confiner" / "data" / "examples"


def make_example() -> tuple[str, dict[str, Any]]:
    """The measurement CSV text and its description (deterministic).

    Returns
    -------
    csv_text : str
        Columns ``cell_id, group, dish, e_gel_kpa, d0_um, df_um, sigma_d_um``.
    description : dict
        How it was made: true medians, scatters, seed, script, curve.
    """
    from confiner.curves import CurveInterpolant, default_curve

    curve = default_curve()
    interp = CurveInterpolant(curve)
    rng = np.random.default_rng(SEED)
    lines = ["cell_id,group,dish,e_gel_kpa,d0_um,df_um,sigma_d_um"]
    for group, median in TRUE_MEDIAN_PA.items():
        for dish in range(1, DISHES + 1):
            dish_factor = float(np.exp(DISH_LOG_SD * rng.standard_normal()))
            for cell in range(1, CELLS_PER_DISH + 1):
                e_gel = GELS_KPA[(cell - 1) * len(GELS_KPA) // CELLS_PER_DISH]
                e_cell = median * dish_factor * float(np.exp(CELL_LOG_SD * rng.standard_normal()))
                d0 = D0_MEDIAN_UM * float(np.exp(D0_LOG_SD * rng.standard_normal()))
                lam = float(interp.lambda_d(e_cell / (1e3 * e_gel)))
                d0_meas = round(d0 + SIGMA_D_UM * float(rng.standard_normal()), 1)
                df_meas = round(lam * d0 + SIGMA_D_UM * float(rng.standard_normal()), 1)
                cell_id = f"{group}-d{dish}-c{cell:02d}"
                df_text = "" if cell_id == BAD_CELL else f"{df_meas:.1f}"
                lines.append(
                    f"{cell_id},{group},{dish},{e_gel:g},{d0_meas:.1f},{df_text},{SIGMA_D_UM:g}"
                )
    buf = io.StringIO()
    buf.write("\n".join(lines) + "\n")
    description = {
        "synthetic": True,
        "what": (
            "A SYNTHETIC example experiment, not a measurement: cell moduli drawn from "
            "log-normal distributions with known medians, turned into diameters by the "
            "shipped master curve, with measurement noise added."
        ),
        "file": f"{FILE_STEM}.csv",
        "script": "studies/make_example_experiment.py",
        "seed": SEED,
        "true_median_e_cell_pa": TRUE_MEDIAN_PA,
        "true_ratio_blebbistatin_to_control": (
            TRUE_MEDIAN_PA["blebbistatin"] / TRUE_MEDIAN_PA["control"]
        ),
        "cell_log_sd": CELL_LOG_SD,
        "dish_log_sd": DISH_LOG_SD,
        "dishes_per_condition": DISHES,
        "cells_per_dish": CELLS_PER_DISH,
        "gels_kpa": list(GELS_KPA),
        "d0_um": {"median": D0_MEDIAN_UM, "log_sd": D0_LOG_SD},
        "diameter_noise_sigma_um": SIGMA_D_UM,
        "rounding_um": 0.1,
        "bad_row": {"cell_id": BAD_CELL, "why": "df_um left empty (a cell not measured)"},
        "master_curve": {
            "table_id": curve.table_id,
            "content_hash": curve.content_hash(),
            "used_as": "lambda_d = Df/D0 from E_cell/E_gel (PCHIP interpolant)",
        },
        "columns": {
            "cell_id": "cell identifier",
            "group": "condition",
            "dish": "dish within the condition (1-3 in each condition: six dishes)",
            "e_gel_kpa": "gel Young's modulus (kPa)",
            "d0_um": "initial diameter (µm)",
            "df_um": "confined diameter (µm)",
            "sigma_d_um": "standard uncertainty of each diameter (µm)",
        },
    }
    return buf.getvalue(), description


def description_text(description: dict[str, Any]) -> str:
    """The JSON file's text (stable formatting)."""
    return json.dumps(description, indent=2, ensure_ascii=False) + "\n"


def main() -> None:
    """Write the CSV and its JSON description."""
    from confiner._files import write_atomic

    text, description = make_example()
    write_atomic(OUT / f"{FILE_STEM}.csv", text.encode())
    write_atomic(OUT / f"{FILE_STEM}.json", description_text(description).encode())
    print(f"wrote {OUT / FILE_STEM}.csv and .json ({text.count(chr(10)) - 1} cells)")


if __name__ == "__main__":
    main()
