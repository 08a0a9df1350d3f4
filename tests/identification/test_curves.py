"""Master-curve table: file round trip, provenance, monotone interpolation, range handling."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from confiner import Config, ExtrapolationWarning, OutOfTableRangeWarning
from confiner.curves import CurveInterpolant, MasterCurve, curve_base_config, log_ratio_grid
from tests.identification._analytic import analytic_curve, lam, ratio_of


def test_grid_spans_range_in_log_steps():
    grid = log_ratio_grid()
    assert grid[0] == 100.0 and grid[-1] == 0.01 and len(grid) == 25
    assert np.allclose(np.diff(np.log10(grid)), -1 / 6, atol=1e-5)


def test_table_round_trip_keeps_numbers_and_provenance(tmp_path):
    curve = analytic_curve()
    path = curve.save(tmp_path / "c.tsv")
    back = MasterCurve.load(path)
    assert back.table_id == curve.table_id and back.content_hash() == curve.content_hash()
    np.testing.assert_array_equal(back.lambda_d, curve.lambda_d)  # repr() floats: exact
    meta = back.metadata
    for key in (
        "confiner_version",
        "git_commit",
        "created_utc",
        "config_hash",
        "config",
        "mesh_preset",
        "units",
        "status_counts",
        "interpolation_error",
    ):
        assert key in meta, key
    assert meta["config_hash"] == curve_base_config(Config.from_dict(meta["config"])).digest()
    assert not list(tmp_path.glob(".*")), "temporary files left behind"


def test_not_a_curve_is_rejected(tmp_path):
    bad = tmp_path / "x.tsv"
    bad.write_text('# {"format": "other"}\nratio\n1\n')
    with pytest.raises(ValueError, match="not a confiner master curve"):
        MasterCurve.load(bad)


def test_interpolant_is_exact_at_points_and_accurate_between():
    curve = analytic_curve()
    interp = CurveInterpolant(curve)
    np.testing.assert_allclose(interp.lambda_d(curve.ratio), curve.lambda_d, rtol=1e-13)
    r = np.logspace(-1.99, 1.99, 500)
    assert np.max(np.abs(interp.lambda_d(r) - lam(r))) < 2e-3
    x, inside = interp.log10_ratio(lam(r))
    assert inside.all()
    # Relative E_cell error of the inverse with 6 points per decade.
    assert np.max(np.abs(10**x / r - 1)) < 0.01
    # The stored leave-one-out estimate bounds the true error (it doubles the spacing).
    est = curve.metadata["interpolation_error"]["ratio_rel_max"]
    assert np.max(np.abs(10**x / r - 1)) < est


def test_interpolant_is_monotone():
    interp = CurveInterpolant(analytic_curve(per_decade=2))
    r = np.logspace(-2, 2, 2000)
    assert np.all(np.diff(interp.lambda_d(r)) < 0)
    lam_grid = np.linspace(*interp.lambda_range, 2000)
    x, _ = interp.log10_ratio(lam_grid)
    assert np.all(np.diff(x) < 0)


def test_outside_the_table_is_nan_with_dedicated_warning():
    interp = CurveInterpolant(analytic_curve())
    with pytest.warns(OutOfTableRangeWarning):
        x, inside = interp.log10_ratio([lam(0.005), 1.5])
    assert np.isnan(x[0]) and not inside[0] and inside[1]
    with pytest.warns(ExtrapolationWarning):
        x, inside = interp.log10_ratio([lam(0.005)], extrapolate=True)
    assert np.isfinite(x[0]) and x[0] < -2 and not inside[0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        interp.log10_ratio([1.5])  # inside: no warning


def test_failed_points_cut_the_valid_region():
    curve = analytic_curve(fail=(0.0215443,))
    interp = CurveInterpolant(curve)
    # Longest unbroken run: 100 .. 0.0316 (the failed 0.0215 and beyond are excluded).
    assert 10 ** interp.log_ratio_range[0] == pytest.approx(0.0316228)
    assert curve.metadata["status_counts"] == {"converged": 24, "failed": 1}


def test_non_monotone_curve_is_refused():
    curve = analytic_curve()
    curve.points["lambda_d"][5] = curve.points["lambda_d"][3]
    with pytest.raises(ValueError, match="not strictly decreasing"):
        CurveInterpolant(curve)


def test_analytic_inverse_helper_is_consistent():
    r = np.array([0.02, 1.0, 50.0])
    np.testing.assert_allclose(ratio_of(lam(r)), r, rtol=1e-12)
