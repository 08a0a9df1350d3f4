"""Confiner models: named bodies and contact pairs, built from a configuration, and solved."""

from confiner.model._build import (
    Model,
    Supports,
    build_model,
    config_mesh,
    confiner_contacts,
    confiner_supports,
)
from confiner.model._history import StepColumns, history_rows
from confiner.model._mesh3d import config_mesh_3d
from confiner.model._problem import EnergyParts, Problem, ProblemState
from confiner.model._simulate import (
    piston_area,
    piston_program,
    simulate,
    solve,
    solver_settings,
)

__all__ = [
    "EnergyParts",
    "Model",
    "Problem",
    "ProblemState",
    "StepColumns",
    "Supports",
    "build_model",
    "config_mesh",
    "config_mesh_3d",
    "confiner_contacts",
    "confiner_supports",
    "history_rows",
    "piston_area",
    "piston_program",
    "simulate",
    "solve",
    "solver_settings",
]
