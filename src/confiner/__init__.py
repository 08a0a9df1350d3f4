"""confiner: finite-element model of the dynamic cell confiner.

Turns gel stiffness and measured cell diameters into cell stiffness. The core is
dimensionless: lengths in initial cell diameters D0, stresses in the gel's
Young's modulus E_gel.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from confiner._errors import (
    ConfigError,
    ConfinerError,
    ConvergenceError,
    ExtrapolationWarning,
    ImplausibleInputWarning,
    OutOfTableRangeWarning,
    OutputFileError,
    UsageError,
)
from confiner._version import __version__

# Everything else is imported on first use: the FE model pulls in numba and scipy,
# identification pandas, so that `confiner --help` and a single look-up start fast.
_LAZY = {
    "Config": "confiner.config",
    "load_config": "confiner.config",
    "build_model": "confiner.model",
    "simulate": "confiner.model",
    "Result": "confiner.results",
    "identify_cells": "confiner.identify",
    "identify_one": "confiner.identify",
    "identify_file": "confiner.identify",
    "adaptation_check": "confiner.identify",
    "MasterCurve": "confiner.curves",
    "build_curve": "confiner.curves",
    "default_curve": "confiner.curves",
}

if TYPE_CHECKING:  # the names for type checkers and the API reference
    from confiner.config import Config, load_config
    from confiner.curves import MasterCurve, build_curve, default_curve
    from confiner.identify import adaptation_check, identify_cells, identify_file, identify_one
    from confiner.model import build_model, simulate
    from confiner.results import Result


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
    "ImplausibleInputWarning",
    "MasterCurve",
    "OutOfTableRangeWarning",
    "OutputFileError",
    "Result",
    "UsageError",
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
