"""A master curve over the cortical tension: the same machinery as the modulus ratio's.

The build is stubbed (an analytic lambda_d(T)), so these tests check the parameter's
plumbing: tasks set the tension and keep the moduli, the checkpoint resumes, the file
round trip keeps the parameter, the look-up inverts, the statuses and the messages.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import confiner.curves._build as build
from confiner import Config
from confiner._errors import UsageError
from confiner.curves import CurveInterpolant, MasterCurve, build_curve, curve_key
from confiner.curves._build import curve_base_config, curve_hash, curve_tasks

SHELL = Config().with_updates(
    {"cell.model": "cortex_shell", "cell.interior_modulus_ratio": 0.01, "mesh.preset": "coarse"}
)
TENSION = "cell.cortex_tension"


def lam_of(t: Any) -> np.ndarray:
    """A smooth, strictly decreasing stand-in for lambda_d(T/(E_gel D0))."""
    return 1.0 + 0.25 / (1.0 + 20.0 * np.asarray(t, dtype=float) ** 0.8)


def t_of(lam: Any) -> np.ndarray:
    return ((0.25 / (np.asarray(lam, dtype=float) - 1.0) - 1.0) / 20.0) ** (1.0 / 0.8)


def _stub(calls: list[float]):
    def simulate_point(config_data: dict[str, Any]) -> dict[str, Any]:
        t = float(config_data["cell"]["cortex_tension"])
        assert config_data["cell"]["interior_modulus_ratio"] == 0.01  # the moduli are kept
        calls.append(t)
        return {"status": "converged", "reason": "converged", "lambda_d": float(lam_of(t))}

    return simulate_point


@pytest.fixture
def curve(tmp_path, monkeypatch) -> MasterCurve:
    monkeypatch.setattr(build, "simulate_point", _stub([]))
    return build_curve(SHELL, checkpoint=tmp_path / "t.jsonl", parameter=TENSION)


def test_the_tension_grid_and_the_tasks(tmp_path) -> None:
    tasks = curve_tasks(SHELL.with_updates({"cell.cortex_tension": 0.3}), [0.1, 0.01], TENSION)
    assert [t.config.cell.cortex_tension for t in tasks] == [0.1, 0.01]
    assert all(t.config.cell.interior_modulus_ratio == 0.01 for t in tasks)
    assert tasks[0].fields["parameter"] == TENSION
    # One key whatever tension the configuration carried; never a modulus curve's key.
    assert curve_key(SHELL, TENSION) == curve_key(SHELL.with_updates({TENSION: 0.5}), TENSION)
    assert curve_key(SHELL, TENSION) != curve_key(SHELL)
    assert curve_hash(SHELL, TENSION) != curve_base_config(SHELL, TENSION).digest()
    # The modulus curve's keys and hashes are today's.
    assert curve_hash(Config()) == Config().with_updates({"cell.modulus_ratio": None}).digest()
    assert curve_hash(Config()) == "96275f7f5926e7d2"


def test_a_build_resumes_from_its_checkpoint(tmp_path, monkeypatch) -> None:
    calls: list[float] = []
    monkeypatch.setattr(build, "simulate_point", _stub(calls))
    checkpoint = tmp_path / "t.jsonl"
    build_curve(SHELL, [1.0, 0.1, 0.01], checkpoint=checkpoint, parameter=TENSION)
    assert sorted(calls) == [0.01, 0.1, 1.0]
    calls.clear()
    wider = build_curve(SHELL, [1.0, 0.1, 0.01, 0.001], checkpoint=checkpoint, parameter=TENSION)
    assert calls == [0.001]
    assert wider.ratio.tolist() == [1.0, 0.1, 0.01, 0.001]


def test_the_file_keeps_the_parameter_and_its_column(curve, tmp_path) -> None:
    assert curve.parameter == TENSION
    assert curve.ratio[0] == 1.0 and curve.ratio[-1] == 0.001 and len(curve) == 19
    assert curve.metadata["label"].endswith("-cortex_shell-solid-cortex_tension")
    assert "T/(E_gel D0)" in curve.metadata["description"]
    path = curve.save(tmp_path / "t.tsv")
    header = next(ln for ln in path.read_text().splitlines() if not ln.startswith("#"))
    assert header.split("\t")[0] == "cortex_tension"
    back = MasterCurve.load(path)
    assert back.parameter == TENSION and back.content_hash() == curve.content_hash()
    np.testing.assert_array_equal(back.ratio, curve.ratio)
    assert next(iter(back.metadata["units"])) == "cortex_tension"


def test_the_inverse_gives_the_tension_and_its_loo_error_is_stated(curve) -> None:
    interp = CurveInterpolant(curve)
    t = np.logspace(-2.9, -0.1, 200)
    x, inside = interp.log10_ratio(lam_of(t))
    assert inside.all()
    error = np.max(np.abs(10**x / t - 1))
    loo = curve.metadata["interpolation_error"]
    # The leave-one-out figure doubles the spacing: an upper estimate of the full table's.
    assert 0 < error < loo["ratio_rel_max"] < 0.02
    assert loo["n_points"] == len(curve)


def test_bad_parameters_are_one_line_errors() -> None:
    with pytest.raises(
        UsageError, match="cannot run over 'nu'; choose one of modulus_ratio, cortex_tension"
    ):
        curve_key(SHELL, "nu")
    with pytest.raises(UsageError, match=r"needs a cortex-shell cell.*cell\.model=cortex_shell"):
        curve_key(Config(), TENSION)
