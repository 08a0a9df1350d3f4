"""Master surface: file round trip, monotone 2D interpolation, exact inverse on the grid,
leave-one-out error against the measured error, range statuses, the compiled kernel."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from confiner import Config, ExtrapolationWarning, OutOfTableRangeWarning
from confiner.curves import (
    CurveInterpolant,
    MasterSurface,
    SurfaceInterpolant,
    curve_from_points,
    surface_leave_one_out,
)
from confiner.curves._surface_interpolate import SurfaceCore, valid_block
from confiner.curves._surface_table import is_surface_file
from tests.identification._surface_analytic import (
    AXIS,
    PRESSURES,
    analytic_surface,
    lam,
    ratio_of,
)


@pytest.fixture(params=["compiled", "numpy"])
def kernel(request, monkeypatch):
    """Run a test with the numba inverse and with its numpy form."""
    if request.param == "numpy":
        monkeypatch.setattr(SurfaceCore, "compiled", False)
    else:
        pytest.importorskip("numba")
    return request.param


def _grid_points(surface: MasterSurface):
    ratios, values, lam_grid, _ = surface.grid()
    r, p = np.meshgrid(ratios, values, indexing="ij")
    return r.ravel(), p.ravel(), lam_grid.ravel()


def test_analytic_helper_is_consistent():
    r = np.logspace(-2, 2, 7)
    np.testing.assert_allclose(ratio_of(lam(r, 0.03), 0.03), r, rtol=1e-12)


def test_inverse_round_trip_on_the_grid_is_exact(kernel):
    surface = analytic_surface()
    interp = SurfaceInterpolant(surface)
    r, p, lam_grid = _grid_points(surface)
    x, inside = interp.log10_ratio(lam_grid, p)
    assert inside.all()
    # Algebraic identity: at a node the Hermite piece returns the node's value.
    assert np.max(np.abs(x - np.log10(r))) < 1e-10
    np.testing.assert_allclose(interp.lambda_d(r, p), lam_grid, rtol=0, atol=1e-12)


def test_compiled_and_numpy_inverse_agree(monkeypatch):
    pytest.importorskip("numba")
    interp = SurfaceInterpolant(analytic_surface())
    rng = np.random.default_rng(3)
    n = 5000
    lam_q = rng.uniform(0.98, 2.2, n)
    p_q = 10 ** rng.uniform(-2.6, -0.8, n)  # some outside 0.005..0.1
    lam_q[:10] = np.nan
    core = interp.core
    a = core.inverse(lam_q, core.to_y(p_q), extrapolate=True)
    monkeypatch.setattr(SurfaceCore, "compiled", False)
    b = core.inverse(lam_q, core.to_y(p_q), extrapolate=True)
    for key in a:
        fa, fb = a[key].astype(float), b[key].astype(float)
        np.testing.assert_array_equal(np.isnan(fa), np.isnan(fb), err_msg=key)
        # Round-off of the same arithmetic in another order (slopes near a node: 1e-11).
        np.testing.assert_allclose(fa, fb, rtol=1e-9, atol=1e-12, equal_nan=True, err_msg=key)


def test_a_column_is_the_1d_curve(kernel):
    """At a grid value of the second axis the surface is that column's master curve."""
    surface = analytic_surface()
    interp = SurfaceInterpolant(surface)
    ratios = surface.grid()[0]
    p = 0.02
    points = [
        {"ratio": float(r), "status": "converged", "reason": "", "lambda_d": float(lam(r, p))}
        for r in ratios
    ]
    curve = CurveInterpolant(curve_from_points(Config(), points))
    q = np.linspace(curve.lambda_range[0], curve.lambda_range[1], 400)
    x1, _ = curve.log10_ratio(q)
    x2, inside = interp.log10_ratio(q, np.full(q.shape, p))
    assert inside.all()
    np.testing.assert_allclose(x2, x1, rtol=0, atol=1e-12)  # round-off
    np.testing.assert_allclose(interp.slope(q, p), curve.slope(q), rtol=1e-9)


def test_interpolant_is_monotone_in_both_axes():
    interp = SurfaceInterpolant(analytic_surface())
    r = np.logspace(-2, 2, 301)
    p = np.geomspace(0.005, 0.1, 41)
    grid = interp.lambda_d(r[:, None] * np.ones((1, len(p))), np.ones((len(r), 1)) * p[None, :])
    assert np.all(np.diff(grid, axis=0) < 0)  # stiffer cell, less widening
    assert np.all(np.diff(grid, axis=1) > 0)  # more pressure, more widening (as the data)


def test_leave_one_out_bounds_the_measured_error(record):
    """The leave-one-out figure (doubled spacing) is an upper estimate of the error of
    the full table, measured against the closed form at off-grid points."""
    interp = SurfaceInterpolant(analytic_surface())
    loo = surface_leave_one_out(interp)
    rng = np.random.default_rng(1)
    n = 20000
    r = 10 ** rng.uniform(-1.9, 1.9, n)
    p = 10 ** rng.uniform(np.log10(0.005), -1.0, n)
    x, inside = interp.log10_ratio(lam(r, p), p, warn=False)
    err = np.abs(10 ** (x[inside] - np.log10(r[inside])) - 1)
    assert inside.mean() > 0.99
    measured = float(err.max())
    record("surface E_cell error off grid (analytic)", measured, "LOO", "<= LOO max")
    assert measured <= loo["ratio_rel_max"]
    # Along the ratio (6 per decade) the figure is the 1D tables' order (~1 %); the
    # 5-value pressure axis dominates.
    assert loo["ratio_axis"]["ratio_rel_max"] < 0.02
    assert loo["second_axis"]["ratio_rel_max"] > loo["ratio_axis"]["ratio_rel_max"]
    assert loo["n_points"] == 25 * len(PRESSURES)
    assert all(np.isfinite(q["log10_ratio"]) for q in loo["per_point"])


def test_table_round_trip(tmp_path):
    surface = analytic_surface()
    path = surface.save(tmp_path / "s.tsv")
    assert is_surface_file(path)
    back = MasterSurface.load(path)
    assert back.axis == AXIS and back.content_hash() == surface.content_hash()
    np.testing.assert_array_equal(back.grid()[2], surface.grid()[2])  # repr() floats: exact
    assert not list(tmp_path.glob(".*")), "temporary files left behind"


def test_bad_files_are_refused(tmp_path):
    bad = tmp_path / "x.tsv"
    bad.write_text('# {"format": "confiner-master-curve"}\nratio\n1\n')
    assert not is_surface_file(bad)
    with pytest.raises(ValueError, match="not a confiner master surface"):
        MasterSurface.load(bad)
    bad.write_text('# {"format": "confiner-master-surface"}\nratio\n1\n')
    with pytest.raises(ValueError, match="does not name the second axis"):
        MasterSurface.load(bad)


def test_outside_is_nan_with_warnings_and_never_extrapolated_along_the_axis():
    interp = SurfaceInterpolant(analytic_surface())
    with pytest.warns(OutOfTableRangeWarning):
        x, inside = interp.log10_ratio([0.9, 3.0, 1.3], [0.02, 0.02, 0.5])
    assert np.isnan(x).all() and not inside.any()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        x, inside = interp.log10_ratio([1.01, 1.3], [0.02, 0.5], extrapolate=True)
    assert {w.category for w in caught} == {ExtrapolationWarning, OutOfTableRangeWarning}
    assert np.isfinite(x[0]) and x[0] > 2.0 and not inside[0]  # beyond ratio 100
    assert np.isnan(x[1])  # P/E_gel 0.5 is outside 0.005..0.1: no number, even so
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        interp.log10_ratio([1.3], [0.02])  # inside: no warning


def test_failed_points_shrink_the_valid_block():
    surface = analytic_surface(fail=((0.01, 0.1), (0.0146780, 0.1)))
    interp = SurfaceInterpolant(surface)
    ratios, _values, _, _ = surface.grid()
    rows, cols = interp.rows_used, interp.cols_used
    # Dropping two soft rows (2 x 5 points) keeps more than dropping one column (25).
    assert (rows.stop - rows.start, cols.stop - cols.start) == (23, 5)
    assert ratios[rows.stop - 1] > 0.0147
    ok = np.ones((3, 3), bool)
    ok[1, 1] = False
    assert valid_block(ok) == (slice(0, 3), slice(0, 1))


def test_non_monotone_column_is_refused():
    surface = analytic_surface()
    ratios, values, grid, status = surface.grid()
    grid = grid.copy()
    grid[10, 2] = grid[9, 2] - 1e-3  # a softer cell widening less: another branch
    bad = MasterSurface.from_grid(AXIS, ratios, values, grid, status, {"table_id": "b"})
    with pytest.raises(ValueError, match=r"not strictly decreasing .* = 0\.02"):
        SurfaceInterpolant(bad)


def test_crossing_columns_between_grid_values_are_refused():
    ratios = np.array([1.0, 0.5, 0.1])
    # Ordered at every grid value, but the stiff row rises fast (concave) and the next
    # one slowly (convex) between the first two: they cross near a quarter of the way.
    grid = np.array([[1.39, 1.5, 1.5001], [1.4, 1.6, 2.6], [1.9, 2.1, 3.1]])
    surface = MasterSurface.from_grid(AXIS, ratios, [0.01, 0.02, 0.03], grid)
    with pytest.raises(ValueError, match="columns cross"):
        SurfaceInterpolant(surface)


def test_an_axis_with_zero_is_interpolated_linearly():
    ratios = [1.0, 0.3, 0.1]
    values = [0.0, 0.5, 1.0]
    grid = np.array([[1.1 + 0.1 * v for v in values], [1.2 + 0.1 * v for v in values]])
    grid = np.vstack([grid, [[1.3 + 0.1 * v for v in values]]])
    interp = SurfaceInterpolant(
        MasterSurface.from_grid("geometry.cell_height", ratios, values, grid)
    )
    assert not interp.core.log_axis
    # lambda_d linear in the value: the PCHIP along it is the straight line.
    np.testing.assert_allclose(interp.lambda_d([0.3], [0.25]), [1.225], rtol=1e-13)


def test_two_ratios_are_a_straight_inverse(kernel):
    """With two ratio nodes both PCHIPs are the straight line (scipy's two-point case)."""
    surface = MasterSurface.from_grid(AXIS, [1.0, 0.1], [0.01, 0.1], [[1.1, 1.2], [1.3, 1.4]])
    x, inside = SurfaceInterpolant(surface).log10_ratio([1.15, 1.2], [0.01, 0.01])
    assert inside.all()
    np.testing.assert_allclose(x, [-0.25, -0.5], rtol=0, atol=1e-14)


def test_charts_refuse_values_outside_the_surface(tmp_path):
    from confiner import UsageError
    from confiner.charts import plot_surface_abacus, plot_surface_against_axis

    surface = analytic_surface()
    with pytest.raises(UsageError, match=r"P/E_gel 0\.5 is outside .* 0\.005\.\.0\.1"):
        plot_surface_abacus(surface, tmp_path / "a.png", values=[0.02, 0.5])
    with pytest.raises(UsageError, match="E_cell/E_gel 1000 is outside"):
        plot_surface_against_axis(surface, tmp_path / "p.png", ratios=[1000.0])
    assert not list(tmp_path.iterdir())


def _footed_surface() -> MasterSurface:
    """A flat cap's surface: at h0/D0 = 0.2 and 0.3 the stiff end does not widen at all
    (lambda_d = 1, the foot), at 0.5 every ratio widens."""
    ratios = [10.0, 3.0, 1.0, 0.3, 0.1]
    heights = [0.2, 0.3, 0.5]
    grid = [
        [1.0, 1.0, 1.004],
        [1.0, 1.0 + 3e-7, 1.02],
        [1.0, 1.01, 1.09],
        [1.06, 1.12, 1.25],
        [1.2, 1.3, 1.45],
    ]
    return MasterSurface.from_grid(
        "geometry.cell_height", ratios, heights, grid, metadata={"table_id": "foot"}
    )


def test_a_foot_is_interpolated_forward_and_refused_inverse(kernel):
    f = SurfaceInterpolant(_footed_surface())
    # Forward: the foot is data (lambda_d = 1 there), the widening part is the 1D curve.
    np.testing.assert_allclose(f.lambda_d([10.0, 3.0, 1.0], [0.2, 0.2, 0.5]), [1.0, 1.0, 1.09])
    # Inverse on the grid: exact where the cell widens, at every height.
    for ratio, h, value in ((0.3, 0.2, 1.06), (1.0, 0.3, 1.01), (10.0, 0.5, 1.004)):
        x, inside = f.log10_ratio([value], [h], warn=False)
        assert inside[0]
        assert x[0] == pytest.approx(np.log10(ratio), abs=1e-12)
    # Between the last widening node and the foot the inverse is still monotone.
    lams = np.linspace(1.0 + 2e-6, 1.06, 50)
    x, inside = f.log10_ratio(lams, np.full(50, 0.2), warn=False)
    assert inside.all() and np.all(np.diff(x) < 0)
    assert x[0] <= np.log10(1.0) + 1e-12  # at most as stiff as the first foot node
    # In the foot: no number, not even extrapolated, and flagged.
    for extrapolate in (False, True):
        out = f.invert([1.0, 1.0 + 5e-7, 0.999], [0.2, 0.25, 0.3], extrapolate=extrapolate)
        assert out["no_widening"].all() and not out["inside"].any()
        assert np.isnan(out["x"]).all()
    # Where there is no foot the stiff side is extrapolated as before.
    out = f.invert([1.002], [0.5], extrapolate=True)
    assert not out["no_widening"][0] and np.isfinite(out["x"][0]) and out["x"][0] > 1.0


def test_compiled_and_numpy_agree_on_a_foot(monkeypatch):
    pytest.importorskip("numba")
    f = SurfaceInterpolant(_footed_surface())
    rng = np.random.default_rng(3)
    lams = np.concatenate(
        [
            rng.uniform(1.0, 1.5, 3000),
            rng.uniform(0.999, 1.0 + 1e-6, 1000),
            [1.0, 1.0 + 1e-6, 1.0 + 2e-6],
        ]
    )
    hs = np.concatenate([rng.uniform(0.19, 0.51, 4000), [0.2, 0.3, 0.45]])
    fast = f.invert(lams, hs, extrapolate=True)
    monkeypatch.setattr(SurfaceCore, "compiled", False)
    slow = f.invert(lams, hs, extrapolate=True)
    for key in ("inside", "y_inside", "no_widening"):
        np.testing.assert_array_equal(fast[key], slow[key], err_msg=key)
    assert fast["no_widening"].sum() > 100
    # Next to the foot the node lambda_d - 1 is 3e-7 (ratio 3 at h0 0.3): its relative
    # round-off is 1e-16 / 3e-7 ~ 3e-10, and the slopes there (~1e5) carry it.
    for key in ("x", "slope", "lam_lo", "lam_hi"):
        np.testing.assert_allclose(fast[key], slow[key], rtol=1e-8, atol=1e-12, err_msg=key)


def test_a_column_that_widens_again_after_its_foot_is_refused():
    s = _footed_surface()
    points = dict(s.points)
    lam_col = points["lambda_d"].copy()
    i = np.flatnonzero((points["ratio"] == 10.0) & (points["geometry.cell_height"] == 0.2))
    lam_col[i] = 1.001  # stiffer than a foot node, yet wider
    points["lambda_d"] = lam_col
    with pytest.raises(ValueError, match="not strictly decreasing"):
        SurfaceInterpolant(MasterSurface(s.axis, points, dict(s.metadata)))
