"""Steps of a piston program in time: their size in time, and equilibrated steps.

A ramp of today's kind is stepped in fractions of the load and only its final state is
an equilibrium to the contact tolerance (the steps before it carry one Uzawa update
each, at softened penalties: cheap, and nothing but the end is reported). A program in
time reports every step (the outputs over time) and a history-dependent law commits
its state from every step, so there each step is brought to the contact tolerance.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

from confiner.solver._program import PistonProgram

if TYPE_CHECKING:
    from confiner.solver._stepping import SteppingSettings


def step_bounds(
    stepping: SteppingSettings, span: float, still: bool = False
) -> tuple[float, float]:
    """(largest, smallest) step of a program segment lasting ``span``, as fractions of it.

    ``stepping.max_step``, or less where ``stepping.max_time_step`` asks for it; the
    smallest is ``stepping.min_step``, or a hundredth of the largest if that is less
    (a cut-back may still halve a step in time six times). A ``still`` segment (a
    hold of a model without history: nothing changes in it) is one step.

    Examples
    --------
    >>> from confiner.solver import SteppingSettings
    >>> step_bounds(SteppingSettings(), 3.0)
    (0.25, 0.0001)
    >>> step_bounds(SteppingSettings(max_time_step=0.5), 10.0)
    (0.05, 0.0001)
    >>> step_bounds(SteppingSettings(max_time_step=0.01), 100.0, still=True)
    (1.0, 0.0001)
    """
    largest = 1.0 if still else min(stepping.max_step, stepping.max_time_step / span)
    return largest, min(stepping.min_step, 0.01 * largest)


def is_in_time(program: PistonProgram, stateful: bool) -> bool:
    """Whether every step of ``program`` is an output: more than one segment, or a
    history-dependent material (whose answer depends on the path)."""
    return len(program.times) > 2 or stateful


def program_stepping(
    stepping: SteppingSettings, program: PistonProgram, stateful: bool
) -> SteppingSettings:
    """``stepping`` for ``program``: each step equilibrated where the program is in time
    (:func:`is_in_time`); the single ramp of an elastic model unchanged."""
    if not is_in_time(program, stateful) or stepping.equilibrate_each_step:
        return stepping
    return dataclasses.replace(stepping, equilibrate_each_step=True)
