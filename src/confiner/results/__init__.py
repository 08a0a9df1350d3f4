"""Simulation results, derived quantities and file output."""

from confiner.results._history import (
    HISTORY_COLUMNS,
    check_history_output,
    history_columns,
    write_history,
)
from confiner.results._measure import cell_height, contact_radius, lateral_diameter, sample_edges
from confiner.results._result import (
    STATUS_CONVERGED,
    STATUS_FAILED,
    STATUS_INVALID,
    Result,
    ResultMesh,
)
from confiner.results._vtu import write_state_vtu, write_vtu

__all__ = [
    "HISTORY_COLUMNS",
    "STATUS_CONVERGED",
    "STATUS_FAILED",
    "STATUS_INVALID",
    "Result",
    "ResultMesh",
    "cell_height",
    "check_history_output",
    "contact_radius",
    "history_columns",
    "lateral_diameter",
    "sample_edges",
    "write_history",
    "write_state_vtu",
    "write_vtu",
]
