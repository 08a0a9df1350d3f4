"""``SteppingSettings.harden_on_failure``: a load step that fails at the ramp's softened
contact penalties restores the full ones and is retried at its size, once.

The failure is staged: Newton is made to fail at the first step beyond a travel while
any contact penalty is below its full value (what a soft cell's indefinite contact
zone does in 3D at E_cell/E_gel = 0.1, docs/3d.md); the small 2D model then shows the
path the stepping takes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import confiner.solver._stepping as stepping_module
from confiner import Config
from confiner.model import build_model, solve
from confiner.model._simulate import solver_settings
from confiner.solver._newton import NewtonResult

CONFIG = {"mesh.preset": "coarse", "load.displacement": 0.3}


def _staged(monkeypatch: pytest.MonkeyPatch, full: list[np.ndarray]) -> list[tuple[float, bool]]:
    """Make Newton fail beyond 0.1 D0 at softened penalties; return the (load, soft) calls."""
    original = stepping_module.newton_solve
    calls: list[tuple[float, bool]] = []

    def staged(problem, q0, load, *args, **kwargs):  # type: ignore[no-untyped-def]
        soft = any(np.any(p < f) for p, f in zip(problem.penalties(), full, strict=True))
        calls.append((load, soft))
        if soft and load > 0.1:
            return NewtonResult(q0, False, 1, np.inf, "staged failure")
        return original(problem, q0, load, *args, **kwargs)

    monkeypatch.setattr(stepping_module, "newton_solve", staged)
    return calls


@pytest.mark.parametrize("harden", [True, False])
def test_a_failed_softened_step_is_retried_at_the_full_penalties(
    monkeypatch: pytest.MonkeyPatch, harden: bool
) -> None:
    config = Config().with_updates(CONFIG)
    reference = solve(build_model(config))
    model = build_model(config)
    calls = _staged(monkeypatch, model.problem.penalties())
    newton, stepping = solver_settings(config)
    assert stepping.ramp_penalty == pytest.approx(0.3)
    stepping = dataclasses.replace(stepping, harden_on_failure=harden)
    result = solve(model, newton=newton, stepping=stepping)
    failed = [i for i, (load, soft) in enumerate(calls) if soft and load > 0.1]
    if harden:
        # One failed attempt, then the same load at the full penalties (not first
        # from the last state at the softened ones), and the ramp goes on.
        assert len(failed) == 1
        retry_load, retry_soft = calls[failed[-1] + 1]
        assert retry_load == calls[failed[-1]][0] and not retry_soft
        assert result.converged
        assert result.lambda_d == pytest.approx(reference.lambda_d, abs=1e-6)
    else:
        # Cut back until the step falls below its smallest size: every retry is soft.
        assert len(failed) > 5 and not result.converged
        assert "load step fell below" in result.reason


def test_the_3d_models_harden_and_the_2d_ones_do_not() -> None:
    two_d = solver_settings(Config())[1]
    three_d = solver_settings(Config().with_updates({"model.kinematics": "3d"}))[1]
    assert not two_d.harden_on_failure and three_d.harden_on_failure
