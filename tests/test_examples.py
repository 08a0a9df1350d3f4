"""Examples double as tests: import each and check its key numbers."""

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_basic_simulation() -> None:
    ex = _load("basic_simulation")
    assert ex.result.status == "converged"
    # softer than the gel: wider than the E_cell = E_gel case (1.091), narrower than 0.3 (~1.25)
    assert 1.11 < ex.result.lambda_d < 1.25
    assert ex.result.lambda_d == pytest.approx(
        float(ex.summary.split("lambda_d = ")[1][:6]), abs=1e-4
    )
