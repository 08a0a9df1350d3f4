"""An analytic stand-in for a master surface: tests of the 2D look-up, not of the physics.

lambda_d(r, p) = 1 + (A + B p) / (1 + C r^K / (1 + D p)) is smooth, strictly
decreasing in the modulus ratio r and increasing in the second coordinate p (a
pressure ratio), with a closed-form inverse in r, so interpolation and
identification errors can be measured exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from confiner import Config
from confiner.curves import MasterSurface, log_ratio_grid, surface_from_points

A, B, C, D, K = 0.8, 4.0, 3.0, 10.0, 0.6
AXIS = "load.pressure_ratio"
PRESSURES = (0.005, 0.01, 0.02, 0.05, 0.1)
CONFIG = Config().with_updates({"load.mode": "pressure", "mesh.preset": "coarse"})


def lam(ratio: Any, p: Any) -> np.ndarray:
    r, p = np.asarray(ratio, dtype=float), np.asarray(p, dtype=float)
    return 1.0 + (A + B * p) / (1.0 + C * r**K / (1.0 + D * p))


def ratio_of(lambda_d: Any, p: Any) -> np.ndarray:
    lam_, p = np.asarray(lambda_d, dtype=float), np.asarray(p, dtype=float)
    return (((A + B * p) / (lam_ - 1.0) - 1.0) * (1.0 + D * p) / C) ** (1.0 / K)


def analytic_surface(
    per_decade: int = 6, pressures: tuple[float, ...] = PRESSURES, fail: tuple[Any, ...] = ()
) -> MasterSurface:
    """The analytic surface on the grid 100..0.01 x ``pressures``; ``fail`` lists
    (ratio, p) points given status ``failed``."""
    points = []
    for r in log_ratio_grid(100.0, 0.01, per_decade):
        for p in pressures:
            bad = any(abs(r - fr) < 1e-3 * fr and p == fp for fr, fp in fail)
            points.append(
                {
                    "ratio": float(r),
                    "axis_value": float(p),
                    "status": "failed" if bad else "converged",
                    "reason": "test failure" if bad else "converged",
                    "lambda_d": float("nan") if bad else float(lam(r, p)),
                }
            )
    return surface_from_points(CONFIG, AXIS, points)
