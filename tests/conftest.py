"""Shared fixtures: small, fast configurations of the full model, and the figure recorder.

With ``CONFINER_VERIFY_LOG=path`` set (``make verify`` does), every figure a test
passes to the ``record`` fixture, and every test outcome, is appended to that
JSON-lines file; ``docs/verification.md`` is rendered from it, so each number on
that page is one a test measured and asserted in that run.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable

import pytest

from confiner import Config
from confiner.model import Model, build_model, solve
from confiner.results import Result

#: A small but complete model (coarse mesh, 10 x 10 D0 gel): ~10 s per solve.
SMALL = {"mesh.preset": "coarse", "geometry.gel_radius": 10.0, "geometry.gel_height": 10.0}


#: The small 3D model (the coarse 3D preset at refinement 0.5: one core and one shell
#: element across the cell, a 2 x 2 x 2 D0 gel quarter, pressed by 0.2 D0): seconds.
SMALL_3D = {
    "model.kinematics": "3d",
    "mesh.preset": "coarse",
    "mesh.refinement": 0.5,
    "geometry.gel_height": 2.0,
    "geometry.gel_radius": 2.0,
    "load.displacement": 0.2,
}


def small_config(**updates: object) -> Config:
    """The small model with dotted-key overrides."""
    return Config().with_updates({**SMALL, **updates})


def solved(config: Config) -> tuple[Model, Result]:
    """Build and solve ``config``: the model (in its final state) and the result."""
    model = build_model(config)
    return model, solve(model)


@pytest.fixture(scope="session")
def small_solved() -> tuple[Model, Result]:
    """One converged solve of the small model at E_cell/E_gel = 1 (shared)."""
    return solved(small_config())


@pytest.fixture(scope="session")
def small_result(small_solved: tuple[Model, Result]) -> Result:
    """The result of the shared small solve."""
    return small_solved[1]


@pytest.fixture(scope="session")
def small_model(small_solved: tuple[Model, Result]) -> Model:
    """The model of the shared small solve, in its final state."""
    return small_solved[0]


_LOG = os.environ.get("CONFINER_VERIFY_LOG")


def _append(entry: dict[str, object]) -> None:
    if _LOG:
        with open(_LOG, "a", encoding="utf-8") as fh:
            fh.write(json.dumps(entry) + "\n")


@pytest.fixture
def record(request: pytest.FixtureRequest) -> Callable[..., None]:
    """Record a measured figure for the verification report (no-op unless logging).

    Call as ``record(check, measured, reference, tolerance, why="")``: the check's
    name, the measured value (a number or a formatted string), what it is
    compared with, the asserted tolerance and the reason for that tolerance.
    """

    def _record(
        check: str, measured: object, reference: str, tolerance: str, why: str = ""
    ) -> None:
        _append(
            {
                "kind": "figure",
                "test": request.node.nodeid,
                "check": check,
                "measured": measured if isinstance(measured, str) else f"{measured:.4g}",
                "reference": reference,
                "tolerance": tolerance,
                "why": why,
            }
        )

    return _record


def pytest_runtest_logreport(report: pytest.TestReport) -> None:
    """Log each test's outcome (call phase, or the phase where it was skipped/failed)."""
    if report.when == "call" or (report.when == "setup" and not report.passed):
        _append(
            {
                "kind": "outcome",
                "test": report.nodeid,
                "outcome": report.outcome,
                "duration_s": round(report.duration, 2),
            }
        )
