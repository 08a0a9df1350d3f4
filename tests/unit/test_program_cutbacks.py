"""Cut-backs inside a program in time: a failed step is restored and retried shorter.

On the Kelvin-Voigt test block of ``tests/unit/test_stateful_law.py`` Newton is held to
a few iterations, so that the long steps fail and are halved. Every committed step
must still be backward Euler from the state of the step before it at the step's own
duration: a state left over from a failed attempt would show at once.
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner.materials import NeoHooke
from confiner.solver import (
    NewtonSettings,
    PistonProgram,
    SteppingSettings,
    make_linear_solver,
    ramp,
)
from tests.unit.test_stateful_law import ETA, _block_problem, _reference, _ViscousNeoHooke


def test_cut_back_steps_of_a_ramp_hold_are_backward_euler(record) -> None:
    elastic = NeoHooke.from_youngs(1.0, 0.3)
    problem, _, right = _block_problem(_ViscousNeoHooke(elastic, ETA))
    program = PistonProgram((0.0, 0.5, 4.0), (0.0, 0.3, 0.3))
    newton = NewtonSettings(
        residual_rtol=1e-12, residual_atol=1e-13, increment_atol=1e-12, max_iterations=4
    )
    stepping = SteppingSettings(
        initial_step=1.0, max_step=1.0, max_time_step=2.0, equilibrate_each_step=True
    )
    result = ramp(problem, program, make_linear_solver("superlu"), newton, stepping)
    assert result.converged, result.reason
    times = np.array([rec.time for rec in result.steps])
    # Uncut, the program would be 3 steps: the ramp in one, the hold in two (2 and 1.5).
    spans = np.diff(np.concatenate([[0.0], times]))
    assert len(times) > 3 and spans[0] < 0.5, times  # the ramp's one step was cut back
    assert np.all(spans <= 2.0 + 1e-12) and times[-1] == pytest.approx(4.0, abs=1e-12)
    assert {0.5, 4.0} <= set(np.round(times, 12))
    lateral = [1.0 + float(np.mean(rec.u[2 * right])) for rec in result.steps]
    expected = _reference(elastic, ETA, list(times), [rec.load for rec in result.steps])
    error = max(abs(a - b) for a, b in zip(lateral, expected, strict=True))
    record("program in time: cut-back steps against 1D backward Euler", f"{error:.1e}",
           "homogeneous root", "1e-9", "exact on a patch; Newton tolerance 1e-12")  # fmt: skip
    assert error < 1e-9
