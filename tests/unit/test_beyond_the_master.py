"""The 3D validity check that the gel-cell contact stays on the gel's master surface."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from confiner import Config
from confiner.model._measure3d import beyond_the_master
from confiner.model._simulate import _validity
from confiner.results._validity import Penetration


def _pair(pressures: np.ndarray) -> SimpleNamespace:
    """A master grid over [0, 1]^2 (nodes 0-3) and three slave nodes (4-6)."""
    return SimpleNamespace(
        master=SimpleNamespace(ids=np.array([[0, 1, 2, 3]])),
        pressure=lambda x: pressures,
        positions=lambda x: x[4:7],
    )


X = np.array(
    [[0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1],  # the master's corners
     [0.2, 0.3, 0.9], [0.9, 0.1, 0.9], [1.25, 0.2, 0.5]],  # slave nodes
    dtype=float,
)  # fmt: skip


def test_contact_on_the_master_is_zero_and_beyond_it_is_the_distance() -> None:
    assert beyond_the_master(X, _pair(np.array([1.0, 1.0, 0.0]))) == 0.0
    # The third node presses 0.25 D0 beyond the master's edge x = 1.
    assert beyond_the_master(X, _pair(np.array([1.0, 1.0, 0.5]))) == pytest.approx(0.25)
    assert beyond_the_master(X, _pair(np.zeros(3))) == 0.0


def test_a_contact_beyond_the_master_makes_the_result_invalid() -> None:
    measured = {"min_jacobian": 0.5, "max_penetration": 0.0, "lambda_d": 1.5,
                "self_intersections": 0}  # fmt: skip
    config = Config().with_updates({"model.kinematics": "3d"})
    assert _validity(config, measured | {"beyond_the_master": 0.0}, Penetration(0.0, "")) is None
    status, reason = _validity(
        config, measured | {"beyond_the_master": 0.02}, Penetration(0.0, "")
    ) or ("", "")
    assert status == "invalid" and "beyond the gel's fine box" in reason
