"""The piston program: the load as a function of time."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

PROGRAM_KINDS = ("travel", "pressure")


@dataclass(frozen=True)
class PistonProgram:
    """A piecewise-linear load path: the piston travel (or pressure) against time.

    Parameters
    ----------
    times : tuple of float
        Increasing breakpoints, starting at 0 (dimensionless time; physical
        seconds enter through a time scale at the edges).
    values : tuple of float
        The travel (D0) or the pressure (E_gel) at each breakpoint, 0 at time 0.
    kind : {"travel", "pressure"}
        What the values are.

    Examples
    --------
    >>> program = PistonProgram.ramp(0.5)
    >>> program.value(0.5), program.end_time
    (0.25, 1.0)
    >>> hold = PistonProgram((0.0, 1.0, 3.0), (0.0, 0.5, 0.5))
    >>> hold.segments()
    [(0.0, 1.0), (1.0, 3.0)]
    """

    times: tuple[float, ...]
    values: tuple[float, ...]
    kind: str = "travel"

    def __post_init__(self) -> None:
        if self.kind not in PROGRAM_KINDS:
            raise ValueError(f"kind must be one of {PROGRAM_KINDS}, got {self.kind!r}")
        t = np.asarray(self.times, dtype=float)
        if len(t) < 2 or len(t) != len(self.values):
            raise ValueError(
                "a program needs at least two (time, value) breakpoints, as many of each"
            )
        if t[0] != 0.0 or np.any(np.diff(t) <= 0.0):
            raise ValueError(f"program times must start at 0 and increase, got {self.times}")
        if self.values[0] != 0.0:
            raise ValueError(f"a program starts unloaded (value 0 at time 0), got {self.values[0]}")
        if not np.all(np.isfinite(np.asarray(self.values, dtype=float))):
            raise ValueError(f"program values must be finite, got {self.values}")

    @classmethod
    def ramp(cls, value: float, duration: float = 1.0, kind: str = "travel") -> PistonProgram:
        """A linear ramp from 0 to ``value`` over ``duration``."""
        return cls((0.0, float(duration)), (0.0, float(value)), kind)

    @property
    def end_time(self) -> float:
        """Time of the last breakpoint."""
        return float(self.times[-1])

    @property
    def final_value(self) -> float:
        """Value at the end of the program."""
        return float(self.values[-1])

    def value(self, time: float) -> float:
        """The load at ``time`` (linear between breakpoints, held after the end)."""
        times, values = self.times, self.values
        for k in range(1, len(times)):
            if time <= times[k] or k == len(times) - 1:
                t0, t1 = times[k - 1], times[k]
                v0, v1 = values[k - 1], values[k]
                if time >= t1:
                    return float(v1)
                # The slope first: a ramp from (0, 0) to (1, v) gives exactly time * v,
                # and one from (0, 0) to (v, v) exactly time.
                return float(v0 + (time - t0) * ((v1 - v0) / (t1 - t0)))
        return float(values[-1])  # pragma: no cover - the loop always returns

    def segments(self) -> list[tuple[float, float]]:
        """The (start, end) time of each linear piece."""
        return [(self.times[k], self.times[k + 1]) for k in range(len(self.times) - 1)]
