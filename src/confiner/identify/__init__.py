"""Identification: from measured diameters (µm) and gel modulus (kPa) to E_cell (Pa)."""

from confiner.identify._adaptation import AdaptationReport, adaptation_check
from confiner.identify._batch import (
    IMAGEJ_MAPPING,
    BatchReport,
    MeasurementTableError,
    identify_file,
    identify_frame,
    read_measurements,
)
from confiner.identify._compare import (
    Comparison,
    GroupContrast,
    GroupSummary,
    MixedContrast,
    MixedModelResult,
    compare_groups,
    natural_order,
)
from confiner.identify._exact import ExactIdentification, bisection_solve_count, identify_one
from confiner.identify._lookup import Identification, identify_cells

__all__ = [
    "IMAGEJ_MAPPING",
    "AdaptationReport",
    "BatchReport",
    "Comparison",
    "ExactIdentification",
    "GroupContrast",
    "GroupSummary",
    "Identification",
    "MeasurementTableError",
    "MixedContrast",
    "MixedModelResult",
    "adaptation_check",
    "bisection_solve_count",
    "compare_groups",
    "identify_cells",
    "identify_file",
    "identify_frame",
    "identify_one",
    "natural_order",
    "read_measurements",
]
