"""Simulation results, derived quantities and file output."""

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
    "STATUS_CONVERGED",
    "STATUS_FAILED",
    "STATUS_INVALID",
    "Result",
    "ResultMesh",
    "cell_height",
    "contact_radius",
    "lateral_diameter",
    "sample_edges",
    "write_state_vtu",
    "write_vtu",
]
