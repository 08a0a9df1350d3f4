"""Mechano-adaptation check on synthetic populations with a known exponent."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from confiner.identify import adaptation_check


def population(exponent: float, n_per_gel: int = 20, scatter: float = 0.3, seed: int = 3):
    rng = np.random.default_rng(seed)
    gels = np.repeat([1.0, 5.0, 10.0, 30.0], n_per_gel)
    e = 1000.0 * (gels / 5.0) ** exponent * np.exp(scatter * rng.standard_normal(len(gels)))
    return pd.DataFrame({"e_gel_kpa": gels, "e_cell_pa": e, "status": "ok", "group": "g"})


def test_no_adaptation_is_recognised():
    (rep,) = adaptation_check(population(0.0))
    assert rep.verdict == "consistent with one E_cell"
    assert rep.exponent_low < 0.0 < rep.exponent_high
    assert rep.e_cell_low_pa < 1000.0 < rep.e_cell_high_pa
    assert rep.n_cells == 80 and rep.n_gels == 4


@pytest.mark.parametrize(("b", "verdict"), [(0.3, "stiffens with gel"), (-0.3, "softens with gel")])
def test_trend_is_found_with_its_exponent(b, verdict):
    (rep,) = adaptation_check(population(b))
    assert rep.verdict == verdict and rep.p_trend < 1e-3
    assert rep.exponent_low < b < rep.exponent_high


def test_groups_bad_rows_and_single_gel():
    a = population(0.0).assign(group="a")
    one_gel = population(0.0).assign(group="b", e_gel_kpa=5.0)
    bad = pd.DataFrame(
        {"e_gel_kpa": [5.0], "e_cell_pa": [np.nan], "status": ["out_of_range"], "group": ["a"]}
    )
    reps = adaptation_check(pd.concat([a, one_gel, bad]))
    assert [r.group for r in reps] == ["a", "b"]
    assert reps[0].n_cells == 80
    assert reps[1].verdict == "one gel only: no trend test"
