"""The shipped master curves: complete, monotone, and reproduced by fresh forward solves.

A fresh solve at a grid ratio must reproduce the stored lambda_d to solver
reproducibility (the table matches the current code); a fresh solve between grid
points must agree with the interpolant within the table's stated interpolation
error (the leave-one-out estimate in its metadata).
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config, simulate
from confiner.curves import CurveInterpolant, default_curve, shipped_curves

KINEMATICS = ("axisymmetric", "plane_strain")


def _curve(kinematics: str):
    return default_curve(Config().with_updates({"model.kinematics": kinematics}))


@pytest.mark.parametrize("kinematics", KINEMATICS)
def test_shipped_curve_is_complete_and_monotone(kinematics):
    curve = _curve(kinematics)
    meta = curve.metadata
    assert meta["config"]["model"]["kinematics"] == kinematics
    assert curve.converged.all(), meta["status_counts"]
    assert curve.ratio.max() == 100.0 and curve.ratio.min() <= 0.01
    assert np.all(np.diff(curve.lambda_d) > 0)  # stiff -> soft: widening grows
    assert np.all(curve.points["min_jacobian"] > 0)
    assert np.all(curve.points["max_penetration"] <= 1e-3)
    assert meta["git_commit"] != "unknown" and meta["table_id"] == curve.table_id
    CurveInterpolant(curve)  # accepted by the look-up code
    assert len(shipped_curves()) == len(KINEMATICS)


def test_table_reproduced_at_a_grid_point():
    curve = _curve("axisymmetric")
    i = int(np.flatnonzero(curve.ratio == 10.0)[0])
    fresh = simulate(Config().with_updates({"cell.modulus_ratio": 10.0}))
    # Same code, same inputs: only the Newton tolerance separates the two (~1e-9).
    assert fresh.lambda_d == pytest.approx(curve.lambda_d[i], abs=1e-7)
    assert fresh.energy == pytest.approx(curve.points["energy"][i], rel=1e-6)


@pytest.mark.parametrize(("kinematics", "ratio"), [("axisymmetric", 1.8), ("plane_strain", 4.0)])
def test_interpolant_agrees_with_fresh_solves_between_points(kinematics, ratio):
    curve = _curve(kinematics)
    assert not np.any(np.isclose(curve.ratio, ratio))
    fresh = simulate(Config().with_updates({"model.kinematics": kinematics,
                                            "cell.modulus_ratio": ratio}))  # fmt: skip
    assert fresh.converged
    table = float(CurveInterpolant(curve).lambda_d(ratio)[()])
    # Local stated error: the leave-one-out errors of the two neighbouring grid points.
    per_point = curve.metadata["interpolation_error"]["per_point"]
    near = sorted(per_point, key=lambda p: abs(np.log(p["ratio"] / ratio)))[:2]
    stated = max(p["lambda_d"] for p in near)
    assert abs(table - fresh.lambda_d) <= stated
    assert stated <= curve.metadata["interpolation_error"]["lambda_d_max"]
