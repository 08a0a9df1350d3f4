"""confiner: finite-element model of the dynamic cell confiner.

Turns gel stiffness and measured cell diameters into cell stiffness. The core is
dimensionless: lengths in initial cell diameters D0, stresses in the gel's
Young's modulus E_gel.
"""

from __future__ import annotations

from typing import Any

from confiner._errors import (
    ConfigError,
    ConfinerError,
    ConvergenceError,
    ExtrapolationWarning,
    OutOfTableRangeWarning,
)
from confiner._version import __version__
from confiner.config import Config, load_config
from confiner.model import build_model, simulate
from confiner.results import Result

# Identification and curves pull in pandas/scipy.interpolate: imported on first use.
_LAZY = {
    "identify_cells": "confiner.identify",
    "identify_one": "confiner.identify",
    "identify_file": "confiner.identify",
    "adaptation_check": "confiner.identify",
    "MasterCurve": "confiner.curves",
    "build_curve": "confiner.curves",
    "default_curve": "confiner.curves",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'confiner' has no attribute {name!r}")


__all__ = [
    "Config",
    "ConfigError",
    "ConfinerError",
    "ConvergenceError",
    "ExtrapolationWarning",
    "MasterCurve",
    "OutOfTableRangeWarning",
    "Result",
    "__version__",
    "adaptation_check",
    "build_curve",
    "build_model",
    "default_curve",
    "identify_cells",
    "identify_file",
    "identify_one",
    "load_config",
    "simulate",
]
