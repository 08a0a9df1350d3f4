"""Exceptions raised by confiner."""

from __future__ import annotations


class ConfinerError(Exception):
    """Base class of confiner's errors."""


class ConfigError(ConfinerError, ValueError):
    """A configuration value is missing, unknown or out of range.

    The message names the key, the value given and what is allowed.
    """


class ConvergenceError(ConfinerError, RuntimeError):
    """The nonlinear solve did not reach a valid equilibrium.

    Attributes
    ----------
    result : Result or None
        The failed result, with ``status`` and ``reason`` filled in.
    """

    def __init__(self, message: str, result: object | None = None) -> None:
        super().__init__(message)
        self.result = result


class MeasurementTableError(ConfinerError, ValueError):
    """A measurement table as a whole cannot be used (unreadable, columns missing)."""


class OutputFileError(ConfinerError, OSError):
    """An output file cannot be written as asked (it is an input, exists, or is not writable)."""


class UsageError(ConfinerError, ValueError):
    """Options that do not fit together or a value outside its range (command line or API)."""


class ImplausibleInputWarning(UserWarning):
    """An input lies outside the range a lab measures (a unit typed wrong?)."""


class OutOfTableRangeWarning(UserWarning):
    """A measurement lies outside the valid region of a master curve; the answer is NaN."""


class ExtrapolationWarning(UserWarning):
    """A master curve was extrapolated beyond its computed points (opt-in)."""
