"""Exact inverse with forward FE solves, on the small model."""

from __future__ import annotations

import pytest

from confiner.identify import identify_one
from tests.conftest import small_config

# lambda_d of the small model refined 1.25x at E_cell/E_gel = 0.5 (a forward solve,
# 2026-12-16, glass contact along the edges; the plain coarse mesh's soft cell reaches
# 1.005e-3 D0 into the gel, beyond the validity bound);
# if the model changes, this golden value changes with tests/regression's.
LAMBDA_AT_HALF = 1.1755667631657276
REFINED = {"mesh.refinement": 1.25}


def test_recovers_the_modulus_of_a_forward_solve():
    tol = 5e-4
    res = identify_one(
        15.0, 15.0 * LAMBDA_AT_HALF, 4.0, config=small_config(**REFINED), lambda_tol=tol
    )
    assert res.status == "ok", res.reason
    assert abs(res.lambda_d - LAMBDA_AT_HALF) <= tol
    # d lambda / d ln(ratio) ~ 0.13 here, so tol 5e-4 in lambda is 0.4 % in E_cell.
    assert res.e_cell_pa == pytest.approx(0.5 * 4000.0, rel=6e-3)
    assert res.n_solves <= 8 and len(res.solves) == res.n_solves


def test_invalid_input_needs_no_solve():
    res = identify_one(0.0, 18.0, 5.0, config=small_config())
    assert res.status.startswith("invalid_input") and res.n_solves == 0
