"""A cut-back (a load step that fails and is retried shorter) leaves no trace in the
viscoelastic history: the same accepted steps give the same answer as a run that never
failed, and without the restore they would not.

The block of tests/unit/test_stateful_law.py (plane strain, distorted quad9, top pulled,
one side free) under a ramp-hold; Newton to 1e-12, no extrapolated start, so two runs
through the same accepted times agree to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest

import confiner.solver._stepping as stepping_module
from confiner.fem import SolidBody
from confiner.materials import NeoHooke, Viscoelastic
from confiner.solver import (
    NewtonSettings,
    PistonProgram,
    SteppingSettings,
    make_linear_solver,
    ramp,
)

from .test_stateful_law import _block_problem

NEWTON = NewtonSettings(residual_rtol=1e-12, residual_atol=1e-13, increment_atol=1e-12)
PROGRAM = PistonProgram((0.0, 1.0, 3.0), (0.0, 0.1, 0.1))


def _law() -> Viscoelastic:
    return Viscoelastic(NeoHooke.from_youngs(1.0, 0.3), (0.5, 0.3), (0.3, 2.0))


def _run(program: PistonProgram, step: float):
    problem, _, right = _block_problem(_law())
    stepping = SteppingSettings(initial_step=step, max_step=step, grow=1.0, extrapolate=False)
    result = ramp(problem, program, make_linear_solver("superlu"), NEWTON, stepping)
    assert result.converged, result.reason
    return result, [1.0 + float(np.mean(rec.u[2 * right])) for rec in result.steps]


def _failing_once(monkeypatch: pytest.MonkeyPatch, attempt: int) -> list[int]:
    """Make the ``attempt``-th Newton solve report failure (after it ran)."""
    real, calls = stepping_module.newton_solve, [0]

    def solve(*args, **kwargs):
        result = real(*args, **kwargs)
        calls[0] += 1
        if calls[0] == attempt:
            result.converged = False
        return result

    monkeypatch.setattr(stepping_module, "newton_solve", solve)
    return calls


def _same_steps_without_failure(times: list[float]) -> PistonProgram:
    """The program with a breakpoint at every accepted time (the same load path)."""
    values = tuple(PROGRAM.value(t) for t in times)
    return PistonProgram((0.0, *times), (0.0, *values))


def test_a_cut_back_gives_the_answer_of_a_run_without_one(monkeypatch, record) -> None:
    _failing_once(monkeypatch, attempt=3)  # the third step's first try
    failed, lateral = _run(PROGRAM, 0.25)
    monkeypatch.undo()
    times = [rec.time for rec in failed.steps]
    assert np.any(np.isclose(np.diff([0.0, *times]), 0.125)), "a step was cut back"
    again, reference = _run(_same_steps_without_failure(times), 1.0)
    assert [rec.time for rec in again.steps] == pytest.approx(times, abs=1e-14)
    difference = max(abs(a - b) for a, b in zip(lateral, reference, strict=True))
    record("viscoelastic cut-back: lateral stretch against the same steps without one",
           f"{difference:.1e}", "run without failure", "1e-11", "Newton to 1e-12")  # fmt: skip
    assert difference < 1e-11
    # The hold relaxes: the answer depends on the history, so the check has teeth.
    hold = [a for a, t in zip(lateral, times, strict=True) if t > 1.0]
    assert abs(hold[-1] - hold[0]) > 1e-3


def test_without_the_restore_the_cut_back_would_change_the_answer(monkeypatch) -> None:
    """The negative control: the same failing run, with a body that keeps the history
    the failed try committed instead of going back to the saved one."""
    _failing_once(monkeypatch, attempt=3)
    reference = _run(PROGRAM, 0.25)[1][-1]
    _failing_once(monkeypatch, attempt=3)
    monkeypatch.setattr(SolidBody, "restore_state", lambda self, saved: None)
    broken = _run(PROGRAM, 0.25)[1][-1]
    assert abs(broken - reference) > 1e-6
