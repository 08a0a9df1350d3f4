"""The pieces the three look-ups share (curve, tension curve, surface): the Monte Carlo
sampler, the interval by either method, and the status and note assembly.

The paths themselves are tested in test_identify_lookup.py, test_tension_identify.py
and test_surface_identify.py; here each piece on inputs whose answer is known.
"""

from __future__ import annotations

from statistics import NormalDist

import numpy as np

from confiner.identify._lookup_common import (
    STATUS_EXTRAPOLATED,
    STATUS_IMPLAUSIBLE,
    STATUS_OK,
    STATUS_OUT_OF_RANGE,
    Inversion,
    monte_carlo,
)
from confiner.identify._plausible import implausible_reasons

Z95 = NormalDist().inv_cdf(0.975)


def _inputs(n: int, **values: float) -> tuple[np.ndarray, ...]:
    base = {"d0": 10.0, "df": 12.0, "egel": 5.0, "sd": 0.0, "se": 0.0} | values
    return tuple(np.full(n, base[k]) for k in ("d0", "df", "egel", "sd", "se"))


def test_the_sampler_draws_normal_diameters_and_a_log_normal_gel() -> None:
    d0, df, egel, sd, se = _inputs(1, sd=0.1, se=0.2)
    ok = np.array([True])

    def of(which: int):  # the sampled input itself, and "inside" where it is above its value
        def sample(idx, d0_s, df_s, egel_s):
            value = (d0_s, df_s, egel_s)[which]
            return value, value > (d0, df, egel)[which][idx, None]

        return sample

    for which, centre in ((0, 10.0), (1, 12.0)):
        low, high, outside = monte_carlo(of(which), d0, df, egel, sd, se, ok, 0.95, 200_000, 3)
        # 2e5 samples: the 2.5 % quantile to ~0.3 % of its distance from the centre.
        np.testing.assert_allclose([centre - low[0], high[0] - centre], Z95 * 0.1, rtol=0.01)
        assert abs(outside[0] - 0.5) < 0.01  # half the samples above the centre
    low, high, _ = monte_carlo(of(2), d0, df, egel, sd, se, ok, 0.95, 200_000, 3)
    np.testing.assert_allclose(np.log([5.0 / low[0], high[0] / 5.0]), Z95 * 0.2, rtol=0.01)


def test_the_sampler_is_seeded_and_skips_cells_without_an_answer() -> None:
    d0, df, egel, sd, se = _inputs(3, sd=0.3)
    ok = np.array([True, False, True])

    def sample(idx, d0_s, df_s, egel_s):
        return df_s / d0_s, np.ones(d0_s.shape, bool)

    first = monte_carlo(sample, d0, df, egel, sd, se, ok, 0.9, 500, 11)
    again = monte_carlo(sample, d0, df, egel, sd, se, ok, 0.9, 500, 11)
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a, b)  # the same seed: the same numbers
    low, high, outside = first
    assert np.isnan(low[1]) and np.isnan(high[1]) and outside[1] == 0.0
    assert low[0] < 1.2 < high[0] and low[2] < 1.2 < high[2]


def test_the_delta_interval_is_log_normal_and_nan_without_an_answer() -> None:
    ok, value, anything = np.array([True, False]), np.array([100.0, 100.0]), np.ones(2)
    found = Inversion(_inputs(2), np.array(["", ""]), anything, ok, ok, anything)
    low, high, outside = found.interval(
        "delta", value, lambda: np.full(2, 0.1), lambda *a: a, 0.95, 0, None
    )
    np.testing.assert_allclose([low[0], high[0]], 100.0 * np.exp([-Z95 * 0.1, Z95 * 0.1]))
    assert np.isnan(low[1]) and np.isnan(high[1]) and not outside.any()


def test_statuses_and_notes_come_in_one_order() -> None:
    # Cells: plain; extrapolated from an implausible gel; out of range, implausible
    # gel; invalid (D0 missing); a wide interval with a tenth of its samples outside.
    d0 = np.array([10.0, 10.0, 10.0, np.nan, 10.0])
    df = np.array([12.0, 12.0, 30.0, 12.0, 12.0])
    egel = np.array([5.0, 0.01, 0.01, 5.0, 5.0])
    sd, se = np.zeros(5), np.array([0.0, 0.0, 0.0, 0.0, 0.8])
    reasons = np.array(["", "", "", "d0_um missing or not a number", ""], dtype=object)
    ok = np.array([True, True, False, False, True])
    inside = np.array([True, False, False, False, True])
    low = np.array([90.0, 80.0, np.nan, np.nan, 10.0])
    high = np.array([110.0, 120.0, np.nan, np.nan, 1000.0])
    outside = np.array([0.0, 0.0, 0.0, 0.0, 0.1])
    found = Inversion(
        (d0, df, egel, sd, se), reasons, lam=df / d0, ok=ok, inside=inside, slope_ln=np.full(5, 2.0)
    )
    marks = found.statuses(
        (low, high, outside),
        lambda out: np.where(out, "too soft", "(not out)"),
        lambda i: f"extrapolated cell {i}",
        table="curve",
    )
    implausible = implausible_reasons(d0, df, egel, sd, se)
    assert implausible[1] and implausible[2] and not implausible[0]
    assert list(marks.status) == [
        STATUS_OK,
        STATUS_IMPLAUSIBLE,  # implausible wins over extrapolated
        STATUS_OUT_OF_RANGE,
        "invalid_input: d0_um missing or not a number",
        STATUS_OK,
    ]
    assert marks.note[0] == ""
    assert marks.note[1] == f"{implausible[1]}; extrapolated cell 1"
    assert marks.note[2] == f"too soft; {implausible[2]}"
    assert marks.note[3] == ""
    assert marks.note[4].startswith("wide_interval (high/low = 100): the gel-modulus")
    assert marks.note[4].endswith("; 10% of samples outside the curve")
    assert list(marks.extrapolated) == [False, True, False, False, False]
    assert list(marks.suspect) == [False, True, False, False, False]
    assert STATUS_EXTRAPOLATED not in marks.status  # its only cell is implausible
