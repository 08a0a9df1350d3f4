"""Identification: from measured diameters (µm) and gel modulus (kPa) to E_cell (Pa)."""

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
