"""The piston program of a configuration: the table, the shorthand, their checks, the steps."""

from __future__ import annotations

import tomllib

import pytest

from confiner import Config
from confiner._errors import ConfigError
from confiner.config._load_program import program_breakpoints
from confiner.config._template import KEY_NOTES, config_template
from confiner.model import piston_program
from confiner.solver import PistonProgram, SteppingSettings
from confiner.solver._time_steps import program_stepping, step_bounds


def _load(**updates: object) -> Config:
    return Config().with_updates({f"load.{k}": v for k, v in updates.items()})


def test_the_default_is_todays_ramp_and_keeps_its_digest() -> None:
    config = Config()
    assert piston_program(config) == PistonProgram.ramp(0.5)
    assert config.digest() == "96275f7f5926e7d2"
    pressure = Config().with_updates({"load.mode": "pressure"})
    assert piston_program(pressure) == PistonProgram.ramp(0.05, kind="pressure")


def test_the_table_reads_from_toml_and_from_set() -> None:
    text = "[load]\nprogram = [[0, 0], [2, 0.3], [5, 0.3], [6, 0.0]]\ntime_scale_s = 0.5\n"
    config = Config.from_dict(tomllib.loads(text))
    assert config.load.program == ((0.0, 0.0), (2.0, 0.3), (5.0, 0.3), (6.0, 0.0))
    program = piston_program(config)
    assert program.times == (0.0, 2.0, 5.0, 6.0) and program.values == (0.0, 0.3, 0.3, 0.0)
    # [0, 0] may be left out; the same configuration either way (and the same digest).
    short = _load(program=[[2, 0.3], [5, 0.3], [6, 0]], time_scale_s=0.5)
    assert short == config and short.digest() == config.digest() != Config().digest()
    # to_dict holds lists (TOML and JSON), and reads back.
    data = config.to_dict()
    assert data["load"]["program"][1] == [2.0, 0.3]
    assert Config.from_dict(data) == config


def test_the_shorthand_builds_ramp_hold_release_rest() -> None:
    times, values = program_breakpoints(_load(speed=0.1, hold=3, release=True, rest=2).load)
    assert times == (0.0, 5.0, 8.0, 13.0, 15.0)
    assert values == (0.0, 0.5, 0.5, 0.0, 0.0)
    # Without a speed the ramp takes unit time, as today's.
    times, values = program_breakpoints(_load(hold=1.5, displacement=0.2).load)
    assert times == (0.0, 1.0, 2.5) and values == (0.0, 0.2, 0.2)
    pressure = Config().with_updates({"load.mode": "pressure", "load.speed": 0.02})
    assert program_breakpoints(pressure.load) == ((0.0, 2.5), (0.0, 0.05))


@pytest.mark.parametrize(
    ("updates", "message"),
    [
        ({"program": [[1, 0.5], [0.5, 0.2]]}, "times must increase: 0.5 follows 1.0"),
        ({"program": [[1, 0.5], [1, 0.2]]}, "times must increase"),
        ({"program": [[1, 2.5]]}, r"value 2.5 is outside the allowed range \[0, 2\]"),
        ({"program": [[1, -0.1]]}, r"value -0.1 is outside the allowed range"),
        ({"program": [[0, 0.2], [1, 0.5]]}, r"make the first pair \[0, 0\]"),
        ({"program": [[1, 0.0]]}, "never loads the piston"),
        ({"program": [[1]]}, r"entry \[1\] is not a \[time, value\] pair"),
        ({"program": "ramp"}, "must be a non-empty list of"),
        ({"program": [[1, "a"]]}, "load.program value must be a finite number"),
        ({"program": [[1, 0.5]], "hold": 2.0}, "load.program and load.hold both describe"),
        ({"program": [[1, 0.3]], "displacement": 0.3}, "leave load.displacement out"),
        ({"speed": 0.0}, r"load.speed = 0.0 is outside the allowed range \(0"),
        ({"hold": -1.0}, r"load.hold = -1.0 is outside the allowed range \[0"),
        ({"rest": 1.0}, "set load.release = true"),
        ({"release": 1}, "load.release must be true or false"),
        ({"time_scale_s": 0.0}, r"load.time_scale_s = 0.0 is outside the allowed range \(0"),
        ({"mode": "pressure", "release": True}, "without support"),
        ({"mode": "pressure", "program": [[1, 0.05], [2, 0.0]]}, "without support"),
        ({"program": [[2e9, 0.5]]}, "use a larger load.time_scale_s"),
    ],
)
def test_bad_programs_are_one_line_errors(updates: dict[str, object], message: str) -> None:
    with pytest.raises(ConfigError, match=message) as info:
        _load(**updates)
    assert "\n" not in str(info.value)


def test_the_time_step_key_and_the_template() -> None:
    config = Config().with_updates({"solver.max_time_step": 0.05})
    assert config.solver.max_time_step == 0.05
    with pytest.raises(ConfigError, match=r"solver.max_time_step = -1 is outside"):
        Config().with_updates({"solver.max_time_step": -1})
    for key in ("program", "speed", "hold", "release", "rest", "time_scale_s"):
        assert f"load.{key}" in KEY_NOTES
    assert "solver.max_time_step" in KEY_NOTES
    assert Config.from_dict(tomllib.loads(config_template())) == Config()


def test_step_bounds_in_time() -> None:
    plain = SteppingSettings()
    assert step_bounds(plain, 1.0) == (plain.max_step, plain.min_step)
    fine = SteppingSettings(max_time_step=0.5)
    assert step_bounds(fine, 10.0) == (0.05, plain.min_step)  # 20 steps at least
    assert step_bounds(fine, 10.0, still=True) == (1.0, plain.min_step)
    tiny = SteppingSettings(max_time_step=1e-3)
    largest, smallest = step_bounds(tiny, 100.0)
    assert largest == pytest.approx(1e-5) and smallest == pytest.approx(1e-7)


def test_only_a_program_in_time_equilibrates_every_step() -> None:
    plain = SteppingSettings()
    assert program_stepping(plain, PistonProgram.ramp(0.5), stateful=False) is plain
    hold = PistonProgram((0.0, 1.0, 2.0), (0.0, 0.5, 0.5))
    assert program_stepping(plain, hold, stateful=False).equilibrate_each_step
    assert program_stepping(plain, PistonProgram.ramp(0.5), stateful=True).equilibrate_each_step
