"""The seed thesis's identification study (section 2.9), redone with master curves.

The thesis identifies a reference stiffness on a 1 kPa gel at lambda_d = 1.25,
predicts lambda_d for that cell on 5-30 kPa gels (its figure 12) and finds the
stiffness for lambda_d = 1.5 ... 2.0 on every gel (its figure 11). Here each of
those numbers is a master-curve look-up; the same questions are answered in
every kinematics that has a shipped curve.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from confiner.config import Config
from confiner.curves import CurveInterpolant, MasterCurve, default_curve

SEED_GELS_KPA = (1.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0)
SEED_REFERENCE = {"e_gel_kpa": 1.0, "lambda_d": 1.25}
SEED_LAMBDAS = (1.5, 1.625, 1.75, 1.875, 2.0)
SEED_THESIS_REFERENCE_PA = 1133.3
"""The thesis's reference stiffness (its figure 12 caption)."""


def seed_study(curves: dict[str, MasterCurve] | None = None) -> dict[str, Any]:
    """Compute the seed study's numbers for each kinematics.

    Parameters
    ----------
    curves : dict, optional
        ``{kinematics: MasterCurve}``; default: the shipped curves of the default
        configuration in axisymmetric and plane strain (those that exist).

    Returns
    -------
    dict
        Per kinematics: ``reference_e_cell_pa``, ``reference_ratio``,
        ``predicted_lambda_d`` (per gel, for the reference cell; NaN outside the
        table), ``stiffness_pa`` (per target lambda_d, per gel), ``table_id``.
    """
    if curves is None:
        curves = {}
        for kin in ("axisymmetric", "plane_strain"):
            try:
                curves[kin] = default_curve(Config().with_updates({"model.kinematics": kin}))
            except LookupError:
                continue
    out: dict[str, Any] = {}
    for kin, curve in curves.items():
        interp = CurveInterpolant(curve)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # out-of-range entries are NaN and labelled
            x_ref, _ = interp.log10_ratio(SEED_REFERENCE["lambda_d"])
            ratio_ref = float(10.0 ** x_ref[()])
            e_ref = ratio_ref * SEED_REFERENCE["e_gel_kpa"] * 1e3
            gels = np.array(SEED_GELS_KPA)
            predicted = interp.lambda_d(e_ref / (gels * 1e3))
            stiffness = {}
            for lam in SEED_LAMBDAS:
                x, _ = interp.log10_ratio(lam)
                stiffness[lam] = (10.0 ** float(x[()]) * gels * 1e3).tolist()
        out[kin] = {
            "table_id": curve.table_id,
            "reference_ratio": ratio_ref,
            "reference_e_cell_pa": e_ref,
            "predicted_lambda_d": dict(zip(SEED_GELS_KPA, predicted.tolist(), strict=True)),
            "stiffness_pa": stiffness,
            "thesis_ratio_lambda_d": float(interp.lambda_d(SEED_THESIS_REFERENCE_PA / 1e3)[()]),
        }
    return out


def _fmt(value: float, digits: int = 4) -> str:
    return "out of table" if not math.isfinite(value) else f"{value:.{digits}g}"


def seed_study_markdown(study: dict[str, Any]) -> str:
    """The study as Markdown tables (generated; see docs/seed_study.md)."""
    lines: list[str] = []
    for kin, s in study.items():
        lines += [
            f"### {kin.replace('_', ' ')}",
            "",
            f"Table `{s['table_id']}`.",
            "",
            f"- Reference (E_gel = 1 kPa, lambda_d = 1.25): **E_cell = "
            f"{s['reference_e_cell_pa']:.1f} Pa** (E_cell/E_gel = {s['reference_ratio']:.4f}); "
            f"the thesis: {SEED_THESIS_REFERENCE_PA} Pa.",
            f"- The thesis's reference cell (ratio 1.133 on 1 kPa) gives lambda_d = "
            f"{_fmt(s['thesis_ratio_lambda_d'], 5)} here, not 1.25.",
            "",
            "Predicted lambda_d of the reference cell (figure 12):",
            "",
            "| E_gel (kPa) | " + " | ".join(f"{g:g}" for g in SEED_GELS_KPA) + " |",
            "|---|" + "---|" * len(SEED_GELS_KPA),
            "| lambda_d | "
            + " | ".join(_fmt(v, 5) for v in s["predicted_lambda_d"].values())
            + " |",
            "",
            "Cell stiffness (Pa) for each target lambda_d and gel (figure 11):",
            "",
            "| lambda_d \\ E_gel (kPa) | " + " | ".join(f"{g:g}" for g in SEED_GELS_KPA) + " |",
            "|---|" + "---|" * len(SEED_GELS_KPA),
        ]
        for lam, row in s["stiffness_pa"].items():
            lines.append(f"| {lam:g} | " + " | ".join(_fmt(v, 4) for v in row) + " |")
        lines.append("")
    return "\n".join(lines)
