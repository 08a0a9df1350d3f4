"""Nonlinear solution: linear solvers, Newton-Raphson, load stepping."""

from confiner.solver._linear import LinearSolver, PardisoSolver, SuperLUSolver, make_linear_solver
from confiner.solver._newton import NewtonResult, NewtonSettings, Timings, newton_solve
from confiner.solver._program import PistonProgram
from confiner.solver._protocol import NonlinearProblem
from confiner.solver._stepping import (
    RampResult,
    SteppingSettings,
    StepRecord,
    ramp,
    ramp_to_force,
)

__all__ = [
    "LinearSolver",
    "NewtonResult",
    "NewtonSettings",
    "NonlinearProblem",
    "PardisoSolver",
    "PistonProgram",
    "RampResult",
    "StepRecord",
    "SteppingSettings",
    "SuperLUSolver",
    "Timings",
    "make_linear_solver",
    "newton_solve",
    "ramp",
    "ramp_to_force",
]
