"""Look-up identification against the analytic curve's exact inverse."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.curves import CurveInterpolant
from confiner.identify import identify_cells
from tests.identification._analytic import analytic_curve, lam


@pytest.fixture(scope="module")
def curve():
    return analytic_curve(per_decade=12)


def test_recovers_the_modulus_in_pascal(curve):
    ratios = np.array([0.02, 0.1, 0.5, 2.0, 20.0])
    d0 = np.array([10.0, 12.0, 15.0, 20.0, 8.0])
    gel = np.array([1.0, 5.0, 10.0, 30.0, 2.5])
    ident = identify_cells(d0, d0 * lam(ratios), gel, curve=curve)
    assert list(ident.status) == ["ok"] * 5
    # 12 points per decade: PCHIP inverse error < 0.2 % on this curve.
    np.testing.assert_allclose(ident.e_cell_pa, ratios * gel * 1e3, rtol=2e-3)


def test_scale_invariance_diameter_and_gel(curve):
    """Only Df/D0 matters, and E_cell scales with E_gel (dimensionless model)."""
    a = identify_cells(15.0, 18.0, 5.0, curve=curve)
    b = identify_cells(30.0, 36.0, 5.0, curve=curve)
    c = identify_cells(15.0, 18.0, 20.0, curve=curve)
    assert b.e_cell_pa[0] == pytest.approx(a.e_cell_pa[0], rel=1e-12)
    assert c.e_cell_pa[0] == pytest.approx(4 * a.e_cell_pa[0], rel=1e-12)


def test_bad_rows_are_reported_and_others_computed(curve):
    d0 = [15.0, -1.0, np.nan, 15.0, 15.0, 15.0]
    df = [18.0, 18.0, 18.0, 18.0, 15.0 * lam(0.001), 18.0]
    gel = [5.0, 5.0, 5.0, 0.0, 5.0, 5.0]
    sd = [0.0, 0.0, 0.0, 0.0, 0.0, -0.1]
    ident = identify_cells(d0, df, gel, sigma_d_um=sd, curve=curve)
    assert ident.status[0] == "ok"
    assert ident.status[1] == "invalid_input: d0_um must be > 0"
    assert ident.status[2] == "invalid_input: d0_um missing or not a number"
    assert ident.status[3] == "invalid_input: e_gel_kpa must be > 0"
    assert ident.status[4] == "out_of_range" and "softer than" in ident.note[4]
    assert ident.status[5] == "invalid_input: sigma_d_um must be >= 0"
    assert np.isfinite(ident.e_cell_pa[0]) and np.isnan(ident.e_cell_pa[1:]).all()


def test_shrunk_or_too_stiff_cell_is_out_of_range(curve):
    ident = identify_cells([15.0, 15.0], [14.0, 15.0 * lam(200.0)], 5.0, curve=curve)
    assert list(ident.status) == ["out_of_range", "out_of_range"]
    assert "stiffer than" in ident.note[0]


def test_delta_interval_matches_closed_form_slope(curve):
    """sigma_lnE = |d ln r / d lambda| * sigma_lambda with the analytic derivative."""
    r, d0, sd = 0.3, 15.0, 0.1
    df = d0 * float(lam(r))
    ident = identify_cells(d0, df, 5.0, sigma_d_um=sd, curve=curve)
    lam0 = df / d0
    h = 1e-6
    from tests.identification._analytic import ratio_of

    dlnr = (np.log(ratio_of(lam0 + h)) - np.log(ratio_of(lam0 - h))) / (2 * h)
    sigma = abs(dlnr) * sd / d0 * np.sqrt(1 + lam0**2)
    expected_high = ident.e_cell_pa[0] * np.exp(1.959963985 * sigma)
    assert ident.e_cell_high_pa[0] == pytest.approx(expected_high, rel=5e-3)
    assert ident.e_cell_low_pa[0] < ident.e_cell_pa[0] < ident.e_cell_high_pa[0]


def test_monte_carlo_agrees_with_delta_for_small_errors(curve):
    ident_d = identify_cells(
        15.0, 15.0 * lam(0.3), 5.0, sigma_d_um=0.05, sigma_e_gel_rel=0.05, curve=curve
    )
    ident_m = identify_cells(
        15.0,
        15.0 * lam(0.3),
        5.0,
        sigma_d_um=0.05,
        sigma_e_gel_rel=0.05,
        curve=curve,
        method="monte_carlo",
        n_samples=40000,
    )
    # 40000 samples: percentile noise ~1 %; the linearisation error is smaller still.
    assert ident_m.e_cell_low_pa[0] == pytest.approx(ident_d.e_cell_low_pa[0], rel=0.02)
    assert ident_m.e_cell_high_pa[0] == pytest.approx(ident_d.e_cell_high_pa[0], rel=0.02)


def test_flat_curve_gives_flagged_wide_interval(curve):
    stiff = identify_cells(15.0, 15.0 * lam(50.0), 5.0, sigma_d_um=0.3, curve=curve)
    soft = identify_cells(15.0, 15.0 * lam(0.1), 5.0, sigma_d_um=0.3, curve=curve)
    assert stiff.status[0] == "ok" and "wide_interval" in stiff.note[0]
    assert "wide_interval" not in soft.note[0]


def test_accepts_an_interpolant_and_scalars(curve):
    ident = identify_cells(15.0, 18.0, 5.0, curve=CurveInterpolant(curve))
    assert len(ident) == 1 and ident.metadata["table_id"] == curve.table_id
