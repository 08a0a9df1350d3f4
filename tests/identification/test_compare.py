"""Comparing conditions: Welch on ln E, Hedges' g, Holm, the mixed model."""

from __future__ import annotations

import math
import sys

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from confiner.identify import MeasurementTableError, compare_groups, natural_order
from confiner.identify._compare import hedges_g, holm, welch_ratio


def lognormal(groups: dict[str, tuple[float, float, int]], seed: int = 7) -> pd.DataFrame:
    """Cells with E ~ median * exp(sd * N(0, 1)) per group: {name: (median_pa, sd, n)}."""
    rng = np.random.default_rng(seed)
    rows = []
    for name, (median, sd, n) in groups.items():
        e = median * np.exp(sd * rng.standard_normal(n))
        rows += [{"group": name, "e_cell_pa": v, "status": "ok"} for v in e]
    return pd.DataFrame(rows)


def dishes(
    ratio: float, n_dish: int, n_cell: int, dish_sd: float, cell_sd: float, seed: int = 11
) -> pd.DataFrame:
    """Two groups with a random dish intercept; dishes labelled 1..n_dish in each group."""
    rng = np.random.default_rng(seed)
    rows = []
    for name, median in (("control", 1000.0), ("treated", 1000.0 * ratio)):
        for d in range(1, n_dish + 1):
            shift = dish_sd * rng.standard_normal()
            e = median * np.exp(shift + cell_sd * rng.standard_normal(n_cell))
            rows += [{"group": name, "dish": d, "e_cell_pa": v, "status": "ok"} for v in e]
    return pd.DataFrame(rows)


def test_ratio_interval_covers_the_true_ratio_and_p_equals_scipy_welch():
    frame = lognormal({"a": (1000.0, 0.4, 40), "b": (500.0, 0.3, 35)})
    cmp = compare_groups(frame)
    (c,) = cmp.contrasts
    assert cmp.reference == "a" and c.group == "b" and not cmp.holm
    # One fixed sample: its 99.9 % interval covers the truth (fails 1 in 1000 seeds);
    # the nominal coverage itself is the next test's.
    (wide,) = compare_groups(frame, confidence=0.999).contrasts
    assert wide.ratio_low < 0.5 < wide.ratio_high
    assert wide.ratio_low < c.ratio_low < c.ratio < c.ratio_high < wide.ratio_high
    y = np.log(frame["e_cell_pa"].to_numpy())
    ya, yb = y[frame["group"] == "a"], y[frame["group"] == "b"]
    welch = stats.ttest_ind(yb, ya, equal_var=False)
    assert c.p_welch == pytest.approx(float(welch.pvalue), rel=1e-9)
    assert c.welch_df == pytest.approx(float(welch.df), rel=1e-12)
    assert c.p_mann_whitney == pytest.approx(float(stats.mannwhitneyu(yb, ya).pvalue), rel=1e-12)
    assert c.ratio == pytest.approx(math.exp(yb.mean() - ya.mean()), rel=1e-12)
    ga = cmp.groups[0]
    assert ga.n == 40 and ga.geometric_mean_pa == pytest.approx(math.exp(ya.mean()), rel=1e-12)
    ga_wide = compare_groups(frame, confidence=0.999).groups[0]
    assert ga_wide.geometric_mean_low_pa < 1000.0 < ga_wide.geometric_mean_high_pa
    assert ga.geometric_mean_low_pa < ga.geometric_mean_pa < ga.geometric_mean_high_pa
    assert ga.log_sd == pytest.approx(float(np.std(ya, ddof=1)), rel=1e-12)
    assert ga.median_pa == pytest.approx(float(np.median(frame["e_cell_pa"][:40])), rel=1e-12)


def test_welch_interval_coverage_is_nominal():
    # 2000 experiments with unequal variances and sizes: coverage 0.95 +- 4 SE (SE 0.005).
    rng = np.random.default_rng(3)
    hits = 0
    for _ in range(2000):
        y = math.log(0.5) + 0.6 * rng.standard_normal(8)
        y_ref = 0.2 * rng.standard_normal(20)
        _, low, high, _, _ = welch_ratio(y, y_ref, 0.95)
        hits += low < 0.5 < high
    assert 0.93 <= hits / 2000 <= 0.97


def test_hedges_g_against_a_hand_computation():
    y, y_ref = np.array([1.0, 2.0, 3.0, 4.0]), np.array([0.0, 1.0, 2.0])
    # means 2.5 and 1; variances 5/3 and 1; pooled variance (3 * 5/3 + 2 * 1) / 5 = 1.4
    d = 1.5 / math.sqrt(1.4)
    j = math.gamma(2.5) / (math.sqrt(2.5) * math.gamma(2.0))  # m = 5
    g_hand = j * d
    se_hand = math.sqrt(7 / 12 + g_hand**2 / 14)
    g, low, high = hedges_g(y, y_ref, 0.95)
    assert g == pytest.approx(g_hand, rel=1e-12)
    assert (low, high) == pytest.approx((g_hand - 1.959964 * se_hand, g_hand + 1.959964 * se_hand))
    # the familiar approximation J = 1 - 3 / (4 m - 1) agrees to 1 %
    assert g == pytest.approx((1 - 3 / 19) * d, rel=1e-2)


def test_three_groups_get_holm_and_natural_order():
    frame = lognormal(
        {"gel 15": (400.0, 0.3, 20), "gel 5": (1000.0, 0.3, 20), "gel 10": (900.0, 0.3, 20)}
    )
    cmp = compare_groups(frame)
    assert [g.group for g in cmp.groups] == ["gel 5", "gel 10", "gel 15"]
    assert cmp.reference == "gel 5" and cmp.holm
    raw = [c.p_welch for c in cmp.contrasts]
    assert [c.p_welch_holm for c in cmp.contrasts] == pytest.approx(holm(raw).tolist())
    assert all(c.p_welch_holm >= c.p_welch for c in cmp.contrasts)
    assert cmp.contrasts[1].ratio_high < 1.0  # gel 15 is softer
    other = compare_groups(frame, reference="gel 15")
    assert other.reference == "gel 15" and {c.group for c in other.contrasts} == {"gel 5", "gel 10"}


def test_holm_matches_the_step_down_definition():
    p = [0.01, 0.04, 0.03, 0.5]
    # sorted 0.01, 0.03, 0.04, 0.5 times 4, 3, 2, 1 -> 0.04, 0.09, 0.08 -> 0.09 (monotone), 0.5
    assert holm(p).tolist() == pytest.approx([0.04, 0.09, 0.09, 0.5])
    assert np.isnan(holm([np.nan, 0.2])[0]) and holm([np.nan, 0.2])[1] == pytest.approx(0.2)


def test_only_ok_cells_are_used_and_the_rest_are_counted():
    frame = lognormal({"a": (1000.0, 0.3, 10), "b": (500.0, 0.3, 10)})
    bad = pd.DataFrame(
        {
            "group": ["a", "b", "a", None],
            "e_cell_pa": [np.nan, np.nan, 5.0, 700.0],
            "status": ["out_of_range", "invalid_input: df_um missing or not a number", "ok", "ok"],
        }
    )
    bad.loc[2, "e_cell_pa"] = -5.0
    cmp = compare_groups(pd.concat([frame, bad], ignore_index=True))
    assert cmp.n_used == 20 and cmp.n_excluded == 4
    assert cmp.excluded == {
        "out_of_range": 1,
        "invalid_input": 1,
        "ok but no positive e_cell_pa": 1,
        "no group": 1,
    }
    assert cmp.excluded_text().startswith("4 cell(s) excluded: ")


def test_bad_requests_name_the_problem():
    frame = lognormal({"a": (1000.0, 0.3, 5), "b": (500.0, 0.3, 5)})
    with pytest.raises(MeasurementTableError, match="column 'condition' is not in the results"):
        compare_groups(frame, by="condition")
    with pytest.raises(MeasurementTableError, match="reference 'c' is not a group; the groups"):
        compare_groups(frame, reference="c")
    with pytest.raises(MeasurementTableError, match="replicate column 'dish'"):
        compare_groups(frame, replicate="dish")
    with pytest.raises(ValueError, match="confidence must be in"):
        compare_groups(frame, confidence=95)
    with pytest.raises(MeasurementTableError, match="no cell can be compared"):
        compare_groups(frame.assign(status="out_of_range"))


def test_natural_order():
    assert natural_order(["15", "5", "1", "5"]) == ["1", "5", "15"]
    assert natural_order(["b", "A", "a10", "a9"]) == ["A", "a9", "a10", "b"]


def test_mixed_model_recovers_group_and_dish_effects():
    pytest.importorskip("statsmodels")
    frame = dishes(0.5, n_dish=8, n_cell=12, dish_sd=0.3, cell_sd=0.25)
    cmp = compare_groups(frame, reference="control")
    mixed = cmp.mixed
    assert mixed is not None and mixed.fitted and mixed.replicate == "dish" and mixed.note == ""
    (m,) = mixed.contrasts
    assert m.ratio_low < 0.5 < m.ratio_high
    assert mixed.df == 14.0  # 16 dishes (nested: labels 1..8 in each group) - 2 groups
    # Dish SD from 16 dishes: a chi-square with ~14 df, so +-40 % is about 3 SE.
    assert 0.3 * 0.6 < mixed.replicate_sd < 0.3 * 1.4
    assert mixed.residual_sd == pytest.approx(0.25, rel=0.1)  # 176 df: SE ~5 %
    # Ignoring the dishes understates the uncertainty of the group effect.
    (c,) = cmp.contrasts
    assert m.ratio_high / m.ratio_low > 1.5 * (c.ratio_high / c.ratio_low)


def test_balanced_mixed_model_effect_is_the_difference_of_group_means():
    pytest.importorskip("statsmodels")
    frame = dishes(0.7, n_dish=4, n_cell=6, dish_sd=0.2, cell_sd=0.3, seed=5)
    cmp = compare_groups(frame, reference="control")
    y = np.log(frame["e_cell_pa"].to_numpy())
    treated = (frame["group"] == "treated").to_numpy()
    closed_form = math.exp(y[treated].mean() - y[~treated].mean())
    assert cmp.mixed is not None and cmp.mixed.fitted
    # Balanced: the GLS estimate equals the OLS one whatever the variance components.
    assert cmp.mixed.contrasts[0].ratio == pytest.approx(closed_form, rel=1e-9)


def test_a_boundary_fit_is_said():
    pytest.importorskip("statsmodels")
    cells = np.array([900.0, 1000.0, 1100.0, 1250.0])  # every dish the same: no dish effect
    rows = [
        {"group": g, "dish": d, "e_cell_pa": v * f, "status": "ok"}
        for g, f in (("a", 1.0), ("b", 0.5))
        for d in (1, 2, 3)
        for v in cells
    ]
    mixed = compare_groups(pd.DataFrame(rows)).mixed
    assert mixed is not None and mixed.fitted and mixed.note.startswith("boundary fit")
    assert mixed.contrasts[0].ratio == pytest.approx(0.5, rel=1e-9)
    assert mixed.replicate_sd < 1e-3 * mixed.residual_sd


def test_mixed_model_needs_two_replicates_per_group():
    pytest.importorskip("statsmodels")
    frame = dishes(0.5, n_dish=3, n_cell=5, dish_sd=0.2, cell_sd=0.3)
    frame.loc[frame["group"] == "treated", "dish"] = 1
    mixed = compare_groups(frame).mixed
    assert mixed is not None and not mixed.fitted and mixed.contrasts == []
    assert "treated have fewer than 2 replicates" in mixed.note


def test_without_statsmodels_the_replicate_path_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "statsmodels.regression.mixed_linear_model", None)
    frame = dishes(0.5, n_dish=3, n_cell=5, dish_sd=0.2, cell_sd=0.3)
    cmp = compare_groups(frame)
    assert cmp.contrasts[0].ratio_high < 1.0 and np.isfinite(cmp.contrasts[0].p_welch)
    assert cmp.mixed is not None and not cmp.mixed.fitted
    assert "pip install 'confiner[stats]'" in cmp.mixed.note


def test_failed_mixed_fit_falls_back_to_replicate_means(monkeypatch):
    sm = pytest.importorskip("statsmodels.regression.mixed_linear_model")

    def fail(*args, **kwargs):
        raise np.linalg.LinAlgError("Singular matrix")

    monkeypatch.setattr(sm.MixedLM, "fit", fail)
    frame = dishes(0.5, n_dish=4, n_cell=5, dish_sd=0.2, cell_sd=0.3)
    mixed = compare_groups(frame, reference="control").mixed
    assert mixed is not None and not mixed.fitted
    assert mixed.method == "Welch t-test on replicate means of ln E"
    assert "Singular matrix" in mixed.note and "fell back" in mixed.note
    means = frame.assign(y=np.log(frame["e_cell_pa"])).groupby(["group", "dish"])["y"].mean()
    expected = welch_ratio(means["treated"].to_numpy(), means["control"].to_numpy())
    assert mixed.contrasts[0].ratio == pytest.approx(expected[0], rel=1e-12)
    assert mixed.contrasts[0].p_value == pytest.approx(expected[4], rel=1e-12)
