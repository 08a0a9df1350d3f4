"""Master curves: lambda_d against E_cell/E_gel, computed once, looked up instantly."""

from confiner.curves._build import compute_points, curve_base_config, curve_key, solve_point
from confiner.curves._curve import build_curve, curve_from_points, curve_label, curves_from_store
from confiner.curves._grid import log_ratio_grid
from confiner.curves._interpolate import CurveInterpolant, leave_one_out_error
from confiner.curves._shipped import default_curve, shipped_curves
from confiner.curves._table import MasterCurve, write_atomic

__all__ = [
    "CurveInterpolant",
    "MasterCurve",
    "build_curve",
    "compute_points",
    "curve_base_config",
    "curve_from_points",
    "curve_key",
    "curve_label",
    "curves_from_store",
    "default_curve",
    "leave_one_out_error",
    "log_ratio_grid",
    "shipped_curves",
    "solve_point",
    "write_atomic",
]
