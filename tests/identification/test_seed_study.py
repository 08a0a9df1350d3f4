"""The seed study's numbers follow from the curve (checked on the analytic curve)."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.study import SEED_GELS_KPA, seed_study, seed_study_markdown
from tests.identification._analytic import analytic_curve, lam, ratio_of


def test_seed_study_on_an_analytic_curve():
    study = seed_study({"axisymmetric": analytic_curve(per_decade=12)})["axisymmetric"]
    ref = float(ratio_of(1.25))
    assert study["reference_ratio"] == pytest.approx(ref, rel=3e-3)
    assert study["reference_e_cell_pa"] == pytest.approx(ref * 1e3, rel=3e-3)
    pred = np.array(list(study["predicted_lambda_d"].values()))
    np.testing.assert_allclose(pred, lam(ref / np.array(SEED_GELS_KPA)), rtol=1e-3)
    # Displacement control: at fixed lambda_d, E_cell is proportional to E_gel.
    row = np.array(study["stiffness_pa"][1.5])
    np.testing.assert_allclose(row / row[0], SEED_GELS_KPA, rtol=1e-12)
    text = seed_study_markdown({"axisymmetric": study, "plane_strain": study})
    assert "| 1.5 |" in text and "1133.3" in text and "## Plane strain" in text
