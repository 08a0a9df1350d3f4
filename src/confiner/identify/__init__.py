"""Identification: from measured diameters (µm) and gel modulus (kPa) to E_cell (Pa).

Names are imported on first use: a single look-up loads neither pandas nor the FE model.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_LAZY = {
    "IMAGEJ_MAPPING": "confiner.identify._batch",
    "BatchReport": "confiner.identify._batch",
    "MeasurementTableError": "confiner.identify._batch",
    "identify_file": "confiner.identify._batch",
    "identify_frame": "confiner.identify._batch",
    "read_measurements": "confiner.identify._batch",
    "status_counts": "confiner.identify._batch",
    "AdaptationReport": "confiner.identify._adaptation",
    "adaptation_check": "confiner.identify._adaptation",
    "ExactIdentification": "confiner.identify._exact",
    "bisection_solve_count": "confiner.identify._exact",
    "identify_one": "confiner.identify._exact",
    "fiji_measurements": "confiner.identify._fiji",
    "STATUSES": "confiner.identify._lookup",
    "Identification": "confiner.identify._lookup",
    "identify_cells": "confiner.identify._lookup",
    "provenance_path": "confiner.identify._results_file",
    "read_results": "confiner.identify._results_file",
    "write_results": "confiner.identify._results_file",
}
"""Public name -> the private module that defines it (imported on first use)."""

if TYPE_CHECKING:
    from confiner.identify._adaptation import AdaptationReport, adaptation_check
    from confiner.identify._batch import (
        IMAGEJ_MAPPING,
        BatchReport,
        MeasurementTableError,
        identify_file,
        identify_frame,
        read_measurements,
        status_counts,
    )
    from confiner.identify._exact import ExactIdentification, bisection_solve_count, identify_one
    from confiner.identify._fiji import fiji_measurements
    from confiner.identify._lookup import STATUSES, Identification, identify_cells
    from confiner.identify._results_file import provenance_path, read_results, write_results


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "IMAGEJ_MAPPING",
    "STATUSES",
    "AdaptationReport",
    "BatchReport",
    "ExactIdentification",
    "Identification",
    "MeasurementTableError",
    "adaptation_check",
    "bisection_solve_count",
    "fiji_measurements",
    "identify_cells",
    "identify_file",
    "identify_frame",
    "identify_one",
    "provenance_path",
    "read_measurements",
    "read_results",
    "status_counts",
    "write_results",
]
