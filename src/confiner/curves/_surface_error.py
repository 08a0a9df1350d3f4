"""Interpolation error of a master surface, by leave-one-out along each axis."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from confiner.curves._surface_interpolate import NO_WIDENING, SurfaceCore, SurfaceInterpolant


def surface_leave_one_out(interp: SurfaceInterpolant) -> dict[str, Any]:
    """Interpolation-error estimate of a surface: drop each interior row (a ratio)
    and each interior column (a second-axis value) in turn and predict its points.

    Dropping a node doubles the local spacing along that axis, so the figures are
    an upper estimate, as for the 1D tables. The error in log10 ratio is that of
    identifying the dropped point's lambda_d at its second-axis value.

    Returns
    -------
    dict
        ``log10_ratio_max``, ``ratio_rel_max`` (as a relative E_cell error),
        ``lambda_d_max``, the same per axis under ``ratio_axis`` and
        ``second_axis``, ``ratio_rel_max_lambda_ge_1_05`` (where lambda_d >= 1.05:
        below, the curve is flat), ``n_points``, ``n_foot_points`` (lambda_d = 1: no
        inverse, so no ratio error) and ``per_point``.
    """
    core = interp.core
    per_point: list[dict[str, Any]] = []
    for along, n_nodes in (("ratio", len(core.x)), ("second", len(core.y))):
        for i in range(1, n_nodes - 1):
            if along == "ratio":
                reduced = SurfaceCore(
                    np.delete(core.x, i), core.y, np.delete(core.lam, i, 0), core.log_axis
                )
                xs, ys, lams = np.full(len(core.y), core.x[i]), core.y, core.lam[i, :]
            else:
                reduced = SurfaceCore(
                    core.x, np.delete(core.y, i), np.delete(core.lam, i, 1), core.log_axis
                )
                xs, ys, lams = core.x, np.full(len(core.x), core.y[i]), core.lam[:, i]
            x_pred = reduced.inverse(lams, ys, extrapolate=True)["x"]
            lam_pred = reduced.forward(xs, ys)
            for x, y, lam, xp, lp in zip(xs, ys, lams, x_pred, lam_pred, strict=True):
                per_point.append(
                    {
                        "ratio": float(10.0**x),
                        "axis_value": float(core.axis_value(y)),
                        "dropped": along,
                        "lambda_d_value": float(lam),
                        "log10_ratio": abs(float(xp) - float(x)),
                        "lambda_d": abs(float(lp) - float(lam)),
                    }
                )

    def worst(points: list[dict[str, Any]], key: str) -> float:
        # A point in a foot (lambda_d = 1, no widening) has no inverse: NaN, left out.
        return max((p[key] for p in points if not math.isnan(p[key])), default=0.0)

    summary: dict[str, Any] = {
        "log10_ratio_max": worst(per_point, "log10_ratio"),
        "lambda_d_max": worst(per_point, "lambda_d"),
        "n_points": int(core.lam.size),
        "n_foot_points": int(np.count_nonzero(core.lam <= 1.0 + NO_WIDENING)),
    }
    summary["ratio_rel_max"] = float(10.0 ** summary["log10_ratio_max"] - 1.0)
    useful = [p for p in per_point if p["lambda_d_value"] >= 1.05]
    summary["ratio_rel_max_lambda_ge_1_05"] = float(10.0 ** worst(useful, "log10_ratio") - 1.0)
    for along in ("ratio", "second"):
        part = [p for p in per_point if p["dropped"] == along]
        summary[f"{along}_axis"] = {
            "ratio_rel_max": float(10.0 ** worst(part, "log10_ratio") - 1.0),
            "lambda_d_max": worst(part, "lambda_d"),
            "n_dropped_points": len(part),
        }
    summary["per_point"] = per_point
    return summary
