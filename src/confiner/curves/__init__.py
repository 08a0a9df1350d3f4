"""Master curves: lambda_d against E_cell/E_gel, computed once, looked up instantly.

Names are imported on first use, so that a look-up does not load the FE model.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

_LAZY = {
    "compute_points": "confiner.curves._build",
    "curve_base_config": "confiner.curves._build",
    "curve_key": "confiner.curves._build",
    "solve_point": "confiner.curves._build",
    "build_curve": "confiner.curves._curve",
    "curve_from_points": "confiner.curves._curve",
    "curve_label": "confiner.curves._curve",
    "log_ratio_grid": "confiner.curves._grid",
    "CurveInterpolant": "confiner.curves._interpolate",
    "leave_one_out_error": "confiner.curves._interpolate",
    "default_curve": "confiner.curves._shipped",
    "shipped_curves": "confiner.curves._shipped",
    "MasterCurve": "confiner.curves._table",
    "write_atomic": "confiner.curves._table",
}
"""Public name -> the private module that defines it (imported on first use)."""

if TYPE_CHECKING:
    from confiner.curves._build import compute_points, curve_base_config, curve_key, solve_point
    from confiner.curves._curve import build_curve, curve_from_points, curve_label
    from confiner.curves._grid import log_ratio_grid
    from confiner.curves._interpolate import CurveInterpolant, leave_one_out_error
    from confiner.curves._shipped import default_curve, shipped_curves
    from confiner.curves._table import MasterCurve, write_atomic


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "CurveInterpolant",
    "MasterCurve",
    "build_curve",
    "compute_points",
    "curve_base_config",
    "curve_from_points",
    "curve_key",
    "curve_label",
    "default_curve",
    "leave_one_out_error",
    "log_ratio_grid",
    "shipped_curves",
    "solve_point",
    "write_atomic",
]
