"""The piston program of a configuration: a table in time, or the ramp-hold-release shorthand.

Pure Python (the configuration is read before numpy is imported). Times are in units
of ``load.time_scale_s`` seconds; values are the piston travel / D0 (displacement
mode) or the pressure P / E_gel (pressure mode).
"""

from __future__ import annotations

import math
from itertools import pairwise
from typing import Any

from confiner._errors import ConfigError

#: Largest value of a program breakpoint, by ``load.mode`` (as ``load.displacement`` and
#: ``load.pressure_ratio`` allow).
MAX_VALUE = {"displacement": 2.0, "pressure": 10.0}
#: Largest time of a program, a hold, a rest, or a time scale (in its units).
MAX_TIME = 1e9
#: Largest ramp speed (value per unit time).
MAX_SPEED = 1e9

_EXAMPLE = (
    "TOML: program = [[0, 0], [1, 0.5], [10, 0.5]]; --set 'load.program=[[1, 0.5], [10, 0.5]]'"
)


def _number(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{key} must be a finite number, got {value!r}")
    return float(value)


def _pairs(value: Any) -> tuple[tuple[float, float], ...]:
    """``load.program`` as (time, value) pairs of floats, (0, 0) put first if it is missing."""
    if not isinstance(value, list | tuple) or not value:
        raise ConfigError(
            f"load.program must be a non-empty list of [time, value] pairs, got {value!r} "
            f"({_EXAMPLE})"
        )
    pairs = []
    for item in value:
        if not isinstance(item, list | tuple) or len(item) != 2:
            raise ConfigError(
                f"load.program entry {item!r} is not a [time, value] pair ({_EXAMPLE})"
            )
        time, value = _number("load.program time", item[0]), _number("load.program value", item[1])
        pairs.append((time, value))
    if pairs[0][0] != 0.0:
        pairs.insert(0, (0.0, 0.0))
    return tuple(pairs)


def _check_pairs(pairs: tuple[tuple[float, float], ...], mode: str) -> None:
    times = [t for t, _ in pairs]
    values = [v for _, v in pairs]
    if pairs[0][1] != 0.0:
        raise ConfigError(
            f"load.program starts at time 0 with value {pairs[0][1]!r}; the piston starts "
            "unloaded: make the first pair [0, 0] (or leave it out)"
        )
    for t0, t1 in pairwise(times):
        if not t1 > t0:
            raise ConfigError(
                f"load.program times must increase: {t1!r} follows {t0!r}; give the pairs "
                "in time order, each time once"
            )
    if times[-1] > MAX_TIME:
        raise ConfigError(
            f"load.program time {times[-1]!r} is beyond {MAX_TIME:g}; use a larger "
            "load.time_scale_s (seconds per unit time) instead"
        )
    high = MAX_VALUE[mode]
    what = "travel / D0" if mode == "displacement" else "pressure / E_gel"
    for v in values:
        if not 0.0 <= v <= high:
            raise ConfigError(
                f"load.program value {v!r} is outside the allowed range [0, {high:g}] "
                f"(load.mode = {mode!r}: the {what})"
            )
    if max(values) == 0.0:
        raise ConfigError("load.program never loads the piston: give a value above 0")
    if mode == "pressure" and min(values[1:]) == 0.0:
        raise ConfigError(
            "load.program: a pressure of 0 after time 0 leaves the piston without support "
            "(a dead load on a free slab); release in load.mode = 'displacement'"
        )


def check_load_program(load: Any) -> None:
    """Validate (and normalise) the program keys of a ``LoadConfig``.

    ``load.program`` is stored as a tuple of (time, value) float pairs starting with
    (0, 0).

    Raises
    ------
    ConfigError
        Naming the key, the value, the allowed range and the fix.
    """
    speed, hold, rest = load.speed, load.hold, load.rest
    if speed is not None:
        speed = _number("load.speed", speed)
        if not 0.0 < speed <= MAX_SPEED:
            raise ConfigError(
                f"load.speed = {speed!r} is outside the allowed range (0, {MAX_SPEED:g}] "
                "(value per unit time); leave it unset for a ramp over unit time"
            )
    for key, value in (("load.hold", hold), ("load.rest", rest)):
        if not 0.0 <= _number(key, value) <= MAX_TIME:
            raise ConfigError(f"{key} = {value!r} is outside the allowed range [0, {MAX_TIME:g}]")
    if not isinstance(load.release, bool):
        raise ConfigError(f"load.release must be true or false, got {load.release!r}")
    if rest and not load.release:
        raise ConfigError(
            f"load.rest = {rest!r} is the time at zero load after a release; set "
            "load.release = true or leave load.rest at 0"
        )
    if load.mode == "pressure" and load.release:
        raise ConfigError(
            "load.release = true in load.mode = 'pressure': a pressure of 0 leaves the "
            "piston without support; release in load.mode = 'displacement'"
        )
    scale = _number("load.time_scale_s", load.time_scale_s)
    if not 0.0 < scale <= MAX_TIME:
        raise ConfigError(
            f"load.time_scale_s = {load.time_scale_s!r} is outside the allowed range "
            f"(0, {MAX_TIME:g}] (seconds per unit of time)"
        )
    if isinstance(load.program, list | tuple) and not load.program:
        object.__setattr__(load, "program", ())
        return
    pairs = _pairs(load.program)
    _check_pairs(pairs, load.mode)
    object.__setattr__(load, "program", pairs)
    shorthand = [
        key
        for key, value, default in (
            ("load.speed", load.speed, None),
            ("load.hold", hold, 0.0),
            ("load.release", load.release, False),
            ("load.rest", rest, 0.0),
        )
        if value != default
    ]
    if shorthand:
        raise ConfigError(
            f"load.program and {', '.join(shorthand)} both describe the load in time; "
            "give the table or the shorthand, not both"
        )
    key, default = (
        ("load.displacement", 0.5) if load.mode == "displacement" else ("load.pressure_ratio", 0.05)
    )
    if getattr(load, key.split(".")[1]) != default:
        raise ConfigError(
            f"{key} = {getattr(load, key.split('.')[1])!r} and load.program both give the "
            f"load; leave {key} out (the program's values are the load)"
        )


def program_breakpoints(load: Any) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """The (times, values) of the piston program that a validated ``LoadConfig`` describes.

    Examples
    --------
    >>> from confiner.config import LoadConfig
    >>> program_breakpoints(LoadConfig())
    ((0.0, 1.0), (0.0, 0.5))
    >>> program_breakpoints(LoadConfig(speed=0.25, hold=3.0, release=True, rest=1.0))
    ((0.0, 2.0, 5.0, 7.0, 8.0), (0.0, 0.5, 0.5, 0.0, 0.0))
    >>> program_breakpoints(LoadConfig(program=[[1, 0.2], [4, 0.2]]))
    ((0.0, 1.0, 4.0), (0.0, 0.2, 0.2))
    """
    if load.program:
        return tuple(t for t, _ in load.program), tuple(v for _, v in load.program)
    peak = float(load.displacement if load.mode == "displacement" else load.pressure_ratio)
    ramp = 1.0 if load.speed is None else peak / load.speed
    times, values = [0.0, ramp], [0.0, peak]
    if load.hold:
        times.append(times[-1] + load.hold)
        values.append(peak)
    if load.release:
        times.append(times[-1] + ramp)
        values.append(0.0)
    if load.rest:
        times.append(times[-1] + load.rest)
        values.append(0.0)
    return tuple(times), tuple(values)
