"""The shipped synthetic example experiment: reproducible, and it gives back its truth."""

from __future__ import annotations

import importlib.util
import json
import math
import warnings
from pathlib import Path

import pytest

from confiner.data import example_experiment, example_experiment_description
from confiner.identify import compare_groups, identify_file

SCRIPT = Path(__file__).resolve().parents[2] / "studies" / "make_example_experiment.py"


def _script():
    spec = importlib.util.spec_from_file_location("make_example_experiment", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_shipped_files_are_what_the_script_makes():
    text, description = _script().make_example()
    assert example_experiment().read_text(encoding="utf-8") == text
    shipped = json.loads(example_experiment_description().read_text(encoding="utf-8"))
    assert shipped == description and shipped["synthetic"] is True
    assert "SYNTHETIC" in shipped["what"]
    lines = text.splitlines()
    assert 30 <= len(lines) - 1 <= 40
    assert not any(line.startswith("#") for line in lines)


def test_identifying_it_recovers_the_true_medians():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        results, report = identify_file(example_experiment())
    truth = json.loads(example_experiment_description().read_text(encoding="utf-8"))
    bad = truth["bad_row"]["cell_id"]
    status = dict(zip(results["cell_id"], results["status"], strict=True))
    assert status.pop(bad) == "invalid_input: df_um missing or not a number"
    assert set(status.values()) == {"ok"} and report.counts == {"ok": 35, "invalid_input": 1}
    cmp = compare_groups(results, reference="control")
    assert cmp.excluded == {"invalid_input": 1}
    medians = truth["true_median_e_cell_pa"]
    n_dish = truth["dishes_per_condition"]
    for g in cmp.groups:
        # Standard error of ln(geometric mean): cell scatter (measured, includes the
        # diameter noise) over n cells plus the dish scatter over 3 dishes; 3 SE.
        se = math.sqrt(g.log_sd**2 / g.n + truth["dish_log_sd"] ** 2 / n_dish)
        assert abs(math.log(g.geometric_mean_pa / medians[g.group])) < 3 * se
    pytest.importorskip("statsmodels")
    assert cmp.mixed is not None and cmp.mixed.fitted
    (m,) = cmp.mixed.contrasts
    assert m.ratio_low < truth["true_ratio_blebbistatin_to_control"] < m.ratio_high
