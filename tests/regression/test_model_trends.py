"""Golden numbers and physical trends of the small model (regenerate golden values
only with a reason in the commit message)."""

import pytest

from confiner import simulate
from tests.conftest import small_config, solved

# Small model (coarse mesh, 10 x 10 D0 gel), E_cell/E_gel = 1, nu = 0.49, delta = 0.5.
# Deterministic computation; Newton tolerance 1e-9 -> reproducible to ~1e-9 (rel 1e-6 here
# to absorb BLAS/LAPACK differences between machines).
GOLDEN_LAMBDA_D = 1.0938931289
GOLDEN_HEIGHT = 0.3899317997


def test_golden_small_model(small_result) -> None:
    assert small_result.lambda_d == pytest.approx(GOLDEN_LAMBDA_D, rel=1e-6)
    assert small_result.height == pytest.approx(GOLDEN_HEIGHT, rel=1e-6)


def test_softer_cell_spreads_more(small_result) -> None:
    # Refined 1.25x: on the plain coarse mesh the soft cell's nodes reach 1.005e-3 D0 into
    # the gel, beyond the validity bound (7.9e-4 refined; the trends are 100x the mesh error).
    soft = simulate(small_config(**{"cell.modulus_ratio": 0.5, "mesh.refinement": 1.25}))
    assert soft.status == "converged", soft.reason
    assert soft.lambda_d > small_result.lambda_d + 0.05
    assert soft.height < small_result.height
    assert soft.volume_ratio < small_result.volume_ratio


def test_plane_strain_spreads_less_than_axisymmetric(small_result) -> None:
    ps = simulate(small_config(**{"model.kinematics": "plane_strain"}))
    assert ps.status == "converged", ps.reason
    assert 1.0 < ps.lambda_d < small_result.lambda_d


def test_sliding_base_spreads_more_than_bonded(small_result) -> None:
    sliding = simulate(small_config(**{"geometry.cell_base": "sliding"}))
    assert sliding.status == "converged", sliding.reason
    assert sliding.lambda_d > small_result.lambda_d


def test_very_soft_cell_converges_to_a_valid_state() -> None:
    """E_cell/E_gel = 0.01 (issue 2 range): bonded corner stays valid, volume really drops."""
    soft = simulate(small_config(**{"cell.modulus_ratio": 0.01}))
    assert soft.status == "converged", soft.reason
    assert soft.lambda_d > 2.0
    assert soft.min_jacobian > 0.1
    assert 0.75 < soft.volume_ratio < 0.9  # nu = 0.49 under strong confinement


def test_golden_small_model_without_compiled_kernels(monkeypatch, small_result) -> None:
    """The numpy element and contact routines (no numba) give the same golden numbers."""
    monkeypatch.setenv("CONFINER_NO_NUMBA", "1")
    model, plain = solved(small_config())
    assert plain.status == "converged", plain.reason
    assert not any(b.compiled for b in model.problem.bodies)
    assert plain.lambda_d == pytest.approx(GOLDEN_LAMBDA_D, rel=1e-6)
    assert plain.height == pytest.approx(GOLDEN_HEIGHT, rel=1e-6)
    assert plain.lambda_d == pytest.approx(small_result.lambda_d, rel=1e-8)


def test_ramp_penalty_changes_the_path_not_the_answer(small_result, small_model) -> None:
    """Full penalty on the ramp (1) and the default softer ramp reach the same KKT state."""
    full_model, full = solved(small_config(**{"contact.ramp_penalty": 1.0}))
    assert full.status == "converged", full.reason
    assert full.lambda_d == pytest.approx(small_result.lambda_d, rel=1e-6)
    assert full.energy == pytest.approx(small_result.energy, rel=1e-7)
    # The ramp leaves the model's penalties as they were built.
    rebuilt = [c.penalty for c in small_model.problem.contacts]
    reference = [c.penalty for c in full_model.problem.contacts]
    for a, b in zip(rebuilt, reference, strict=True):
        assert a == pytest.approx(b, rel=1e-15)


def test_timings_split_contact_and_projection(small_result) -> None:
    """The time split the benchmarks report: contact and projection are parts of the whole."""
    t = small_result.timings
    assert set(t) >= {"assembly_s", "linear_solve_s", "line_search_s", "contact_s",
                      "projection_s", "total_s"}  # fmt: skip
    assert 0.0 < t["contact_s"] < t["assembly_s"] + t["line_search_s"]
    assert 0.0 < t["projection_s"] < t["assembly_s"]  # a soft-contact step is convexified
    assert t["assembly_s"] + t["linear_solve_s"] + t["line_search_s"] <= t["total_s"]
