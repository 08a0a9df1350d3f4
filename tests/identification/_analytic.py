"""An analytic stand-in for a master curve: tests of the look-up code, not of the physics.

lambda_d(r) = 1 + A / (1 + B r^C) is smooth, strictly decreasing and has a closed
-form inverse, so interpolation and identification errors can be measured exactly.
"""

from __future__ import annotations

import numpy as np

from confiner import Config
from confiner.curves import curve_from_points, log_ratio_grid

A, B, C = 1.2, 3.0, 0.6


def lam(ratio):
    return 1.0 + A / (1.0 + B * np.asarray(ratio, dtype=float) ** C)


def ratio_of(lambda_d):
    lambda_d = np.asarray(lambda_d, dtype=float)
    return ((A / (lambda_d - 1.0) - 1.0) / B) ** (1.0 / C)


def analytic_curve(per_decade: int = 6, fail: tuple[float, ...] = ()):
    points = []
    for r in log_ratio_grid(100.0, 0.01, per_decade):
        bad = any(abs(r - f) < 1e-9 * f for f in fail)
        points.append(
            {
                "ratio": float(r),
                "status": "failed" if bad else "converged",
                "reason": "test failure" if bad else "converged",
                "lambda_d": float("nan") if bad else float(lam(r)),
                "height": 0.4,
                "energy": 0.1 / (1 + r),
            }
        )
    return curve_from_points(Config().with_updates({"mesh.preset": "coarse"}), points)
