"""The piston program in time on a small confiner model.

- An elastic model's answer does not depend on the program's timing: a ramp-hold ends
  where the plain ramp to the same travel does, and the release goes back to the
  undeformed cell.
- A history-dependent cell (the Kelvin-Voigt-type test law of
  ``tests/unit/test_stateful_law.py``) creeps during a hold (lambda_d grows, the
  piston force relaxes) towards the elastic answer, and recovers after the release.
- The history has one row per step, in the program's time and in seconds, with the
  model's own columns measured while each step's state is live.
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config
from confiner.model import Model, build_model, solve
from confiner.results import Result, history_columns
from tests.unit.test_stateful_law import _ViscousNeoHooke

#: A small model: coarse mesh at half its element counts, a 4 x 4 D0 gel, 0.15 D0 travel;
#: larger steps than the default (the program's answer, not the mesh, is under test).
TINY = {
    "mesh.preset": "coarse",
    "mesh.refinement": 0.5,
    "geometry.gel_height": 4.0,
    "geometry.gel_radius": 4.0,
    "load.displacement": 0.15,
    "solver.initial_step": 0.25,
    "solver.max_step": 0.5,
}
#: Ramp in 0.5, hold 2, release in 0.5: breakpoints at 0.5, 2.5 and 3.0 (t_s = 2 s).
RAMP_HOLD_RELEASE = {
    "load.speed": 0.3,
    "load.hold": 2.0,
    "load.release": True,
    "load.time_scale_s": 2.0,
}
#: The contact is converged to a KKT residual of 1e-7 D0 at every step; lambda_d of two
#: such states of one elastic problem agree to ~1e-7 (docs/model.md, contact).
CONTACT_TOLERANCE = 1e-6


def _tiny(**updates: object) -> Config:
    return Config().with_updates({**TINY, **updates})


@pytest.fixture(scope="module")
def plain_ramp() -> Result:
    result = solve(build_model(_tiny()))
    assert result.converged, result.reason
    return result


@pytest.fixture(scope="module")
def elastic_program() -> tuple[Model, Result]:
    model = build_model(_tiny(**RAMP_HOLD_RELEASE))
    # The model's own columns: an interior pressure and a body's column that reads
    # the problem's time (so it must be measured while the step is live).
    model.interior_pressure = lambda u: model.cell_volume_ratio(u) - 1.0
    model.gel.history_columns = lambda u: {"state_time": model.problem.time}
    result = solve(model)
    assert result.converged, result.reason
    return model, result


def _row_at(result: Result, time: float) -> dict[str, float]:
    rows = [h for h in result.history if h["time"] == pytest.approx(time, abs=1e-12)]
    assert len(rows) == 1, f"no single step at time {time}"
    return dict(rows[0])


def test_an_elastic_ramp_hold_ends_where_the_ramp_does(
    plain_ramp: Result, elastic_program: tuple[Model, Result], record
) -> None:
    _, result = elastic_program
    held = _row_at(result, 2.5)
    error = abs(held["lambda_d"] - plain_ramp.lambda_d)
    record("program in time: elastic ramp-hold vs ramp, lambda_d", error, "0",
           f"{CONTACT_TOLERANCE:g}", "contact KKT residual 1e-7 D0 at every step")  # fmt: skip
    assert error < CONTACT_TOLERANCE
    assert held["piston_force"] == pytest.approx(plain_ramp.piston_force, rel=1e-5)
    # Nothing changes in an elastic hold: one step, the state of the ramp's end.
    assert _row_at(result, 0.5)["lambda_d"] == pytest.approx(held["lambda_d"], abs=1e-9)


def test_the_release_goes_back_to_the_undeformed_cell(
    elastic_program: tuple[Model, Result], record
) -> None:
    _, result = elastic_program
    assert result.displacement == 0.0
    record("program in time: elastic release, |lambda_d - 1|", abs(result.lambda_d - 1.0),
           "0", "1e-8", "no load, no history: u = 0 to the Newton tolerance")  # fmt: skip
    assert result.lambda_d == pytest.approx(1.0, abs=1e-8)
    assert result.height == pytest.approx(0.5, abs=1e-8)
    assert abs(result.piston_force) < 1e-8


def test_the_history_has_every_step_in_time_and_seconds(
    elastic_program: tuple[Model, Result],
) -> None:
    model, result = elastic_program
    rows = result.history
    assert len(rows) == len(result.steps) == result.load_steps
    times = np.array([h["time"] for h in rows])
    assert np.all(np.diff(times) > 0.0) and times[-1] == pytest.approx(3.0, abs=1e-12)
    assert {0.5, 2.5} <= {round(t, 12) for t in times}  # the breakpoints are steps
    assert [h["time_s"] for h in rows] == pytest.approx(list(2.0 * times), rel=1e-15)
    names = history_columns(rows)
    assert names[:9] == [
        "time", "time_s", "displacement", "lambda_d", "height", "piston_force",
        "piston_pressure", "energy", "newton_iterations",
    ]  # fmt: skip
    assert names[9:] == ["interior_pressure", "state_time"]
    for row, step in zip(rows, result.steps, strict=True):
        assert row["interior_pressure"] == pytest.approx(model.cell_volume_ratio(step.u) - 1.0)
        assert row["state_time"] == pytest.approx(row["time"], abs=1e-12)
        assert row["displacement"] == pytest.approx(step.load, abs=1e-15)


@pytest.fixture(scope="module")
def viscous_program() -> Result:
    """The Kelvin-Voigt cell: ramp in 0.05, hold 4, release in 0.05, rest 4."""
    config = _tiny(
        **{
            "load.speed": 3.0,
            "load.hold": 4.0,
            "load.release": True,
            "load.rest": 4.0,
            "solver.max_time_step": 0.5,
        }
    )
    model = build_model(config)
    model.cell.material = _ViscousNeoHooke(model.cell.material, 0.2)
    result = solve(model)
    assert result.converged, result.reason
    return result


def test_a_viscous_cell_creeps_during_the_hold_and_recovers_after_the_release(
    viscous_program: Result, plain_ramp: Result, record
) -> None:
    result = viscous_program
    rows = result.history
    hold = [h for h in rows if 0.05 - 1e-12 <= h["time"] <= 4.05 + 1e-12]
    rest = [h for h in rows if h["time"] >= 4.1 - 1e-12]
    assert len(hold) >= 9 and len(rest) >= 8  # max_time_step = 0.5 over 4 time units
    lam = np.array([h["lambda_d"] for h in hold])
    force = np.array([h["piston_force"] for h in hold])
    elastic = plain_ramp.lambda_d
    # Creep: the cell widens at fixed travel, the piston force relaxes, towards the
    # elastic state from below.
    assert np.all(np.diff(lam) > 0.0) and np.all(np.diff(force) < 0.0)
    assert lam[0] < 1.0 + 0.2 * (elastic - 1.0)  # the fast ramp: the dashpot holds the cell
    record("viscous cell: lambda_d after a hold of 4 vs the elastic one",
           abs(lam[-1] - elastic), "elastic ramp", "2e-4",
           "Kelvin-Voigt creep, measured ~exp(-t / 0.7): 3.5e-5 after 4")  # fmt: skip
    assert lam[-1] < elastic and elastic - lam[-1] < 2e-4
    # Recovery: unloaded, the cell narrows back to lambda_d = 1 (on a bonded base the
    # footprint's diameter 1 is the least lambda_d can be).
    back = np.array([h["lambda_d"] for h in rest])
    assert all(h["displacement"] == 0.0 for h in rest)
    assert back[0] > 1.0 + 0.5 * (elastic - 1.0)
    assert back[1] < back[0] and np.all(np.diff(back) <= 0.0)
    assert back[-1] == pytest.approx(1.0, abs=1e-9)


def test_an_elastic_pressure_program_ends_where_its_final_pressure_does(record) -> None:
    """Up to P/E_gel = 0.0012 in 1, hold 1, down to 0.0006 in 1: the end state is the
    pressure ramp's to 0.0006, and every step is at the program's time."""
    pressure = {"load.mode": "pressure", "load.displacement": 0.5}
    program = solve(
        build_model(_tiny(**pressure, **{"load.program": [[1, 0.0012], [2, 0.0012], [3, 0.0006]]}))
    )
    plain = solve(build_model(_tiny(**pressure, **{"load.pressure_ratio": 0.0006})))
    assert program.converged and plain.converged, (program.reason, plain.reason)
    error = abs(program.lambda_d - plain.lambda_d)
    record("program in time: elastic pressure up-hold-down vs ramp, lambda_d", error, "0",
           f"{CONTACT_TOLERANCE:g}", "contact KKT residual 1e-7 D0 at every step")  # fmt: skip
    assert error < CONTACT_TOLERANCE
    assert program.piston_pressure == pytest.approx(0.0006, rel=1e-9)
    times = [h["time"] for h in program.history]
    assert np.all(np.diff(times) > 0.0) and {1.0, 2.0, 3.0} <= set(times)
    # On the first segment a step's time is where the program reaches its pressure.
    for h in program.history:
        if h["time"] <= 1.0:
            assert h["piston_pressure"] == pytest.approx(0.0012 * h["time"], rel=1e-9)
    held = [h for h in program.history if 1.0 <= h["time"] <= 2.0]
    assert held[0]["lambda_d"] == pytest.approx(held[-1]["lambda_d"], abs=1e-12)
