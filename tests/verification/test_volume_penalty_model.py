"""The volume penalty in the confiner model (``cell.volume_penalty``): V/V0 -> 1 like
1/p, the answer against the near-incompressible cell, Newton iterations."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from confiner import Config, simulate
from confiner.fem._volume_penalty import VolumePenalty
from confiner.model import build_model
from confiner.solver._low_rank import LowRankTangent
from tests.conftest import small_config, solved


def test_default_model_has_no_term_and_a_sparse_tangent() -> None:
    """p = 0 (the default): no term, today's csr_matrix tangent and solver path."""
    problem = build_model(small_config()).problem
    assert problem.terms == []
    K = problem.tangent(np.zeros(problem.n_dofs))
    assert not isinstance(K, LowRankTangent)
    penalised = build_model(small_config(**{"cell.volume_penalty": 10.0})).problem
    (term,) = penalised.terms
    assert isinstance(term, VolumePenalty) and term.stiffness == 10.0
    assert isinstance(penalised.tangent(np.zeros(penalised.n_dofs)), LowRankTangent)
    both = build_model(small_config(**{"cell.volume_penalty": 1, "gel.volume_penalty": 1}))
    assert [t.name for t in both.problem.terms] == ["cell", "gel"]


def test_penalised_small_model_holds_the_cell_volume(small_result, record) -> None:
    """nu = 0.49, p = 100 on the small model: valid, V/V0 within 0.5 % of 1 (the
    displacement cell loses 1.8 %), the boundary V equal to the Gauss-point V, and the
    cell spreads more than without the penalty."""
    model, result = solved(small_config(**{"cell.volume_penalty": 100.0}))
    assert result.status == "converged", result.reason
    u = result.steps[-1].u  # the last converged load step
    (term,) = model.problem.terms
    record(
        "confiner small model, nu 0.49, cell.volume_penalty 100: V/V0, lambda_d, iterations",
        f"{result.volume_ratio:.5f} (p = 0: {small_result.volume_ratio:.5f}), "
        f"{result.lambda_d:.6f} (p = 0: {small_result.lambda_d:.6f}), "
        f"{result.newton_iterations} (p = 0: {small_result.newton_iterations})",
        "V/V0 -> 1 as p grows",
        "|V/V0 - 1| < 5e-3; boundary and Gauss V/V0 equal to 1e-10",
        "1 - V/V0 ~ (bulk stress) / (p E): 2.7e-3 measured",
    )
    assert abs(result.volume_ratio - 1.0) < 5e-3
    assert abs(small_result.volume_ratio - 1.0) > 0.01
    gauss = model.cell.volume(u) / model.cell.reference_volume()
    assert term.volume_ratio(u) == pytest.approx(gauss, abs=1e-10)
    assert result.lambda_d > small_result.lambda_d
    assert result.newton_iterations <= 2 * small_result.newton_iterations


PENALTIES = (0.0, 10.0, 100.0, 1000.0)


@pytest.fixture(scope="module")
def study() -> dict[str, object]:
    """Default mesh and gel: nu = 0.3 at p = 0, 10, 100, 1000; nu = 0.49 at p = 0 and
    1000; the mixed cell at nu = 0.4999 (the near-incompressible reference)."""
    runs = {}
    for p in PENALTIES:
        runs[f"0.3/{p:g}"] = simulate(
            Config().with_updates({"cell.nu": 0.3, "cell.volume_penalty": p})
        )
    runs["0.49/0"] = simulate(Config())
    runs["0.49/1000"] = simulate(Config().with_updates({"cell.volume_penalty": 1000.0}))
    runs["mixed"] = simulate(
        Config().with_updates({"cell.nu": 0.4999, "cell.formulation": "mixed"})
    )
    return runs


@pytest.mark.slow
def test_volume_ratio_tends_to_one_like_one_over_p(study, record) -> None:
    results = [study[f"0.3/{p:g}"] for p in PENALTIES]
    for r in results:
        assert r.status == "converged", r.reason
    loss = np.array([1.0 - r.volume_ratio for r in results])
    slope = np.polyfit(np.log(PENALTIES[1:]), np.log(loss[1:]), 1)[0]
    record(
        "confiner model, nu 0.3, cell.volume_penalty 0, 10, 100, 1000: 1 - V/V0",
        ", ".join(f"{v:.3g}" for v in loss) + f" (slope {slope:.3f})",
        "falls like 1/p",
        "log-log slope -1 +- 0.1 over p = 10 to 1000",
        "1 - V/V0 = (mean pressure) / (p E) once p E dominates the bulk modulus",
    )
    record(
        "confiner model, nu 0.3, cell.volume_penalty 0, 10, 100, 1000: lambda_d, iterations",
        ", ".join(f"{r.lambda_d:.6f} ({r.newton_iterations})" for r in results),
        "the answer settles as V/V0 -> 1",
        "monotone; |change 100 -> 1000| < 1e-3 lambda_d",
        "lambda_d - lambda_d(inf) ~ 1/p like the volume",
    )
    assert abs(slope + 1.0) < 0.1
    lam = [r.lambda_d for r in results]
    assert all(b > a for a, b in itertools.pairwise(lam))
    assert abs(lam[3] - lam[2]) < 1e-3 * lam[3]


@pytest.mark.slow
def test_penalty_against_the_near_incompressible_cell(study, record) -> None:
    """The penalty holds the cell's total volume, not J = 1 at every point: a nu = 0.3
    cell compresses under the gel and swells in its bulge at the same total volume, so
    it does not become the incompressible cell; a nu = 0.49 cell (J near 1 pointwise
    already) does, nearly."""
    mixed, soft, stiff = study["mixed"], study["0.3/1000"], study["0.49/1000"]
    base = study["0.49/0"]
    for r in (mixed, soft, stiff, base):
        assert r.status == "converged", r.reason
    gap_soft = soft.lambda_d / mixed.lambda_d - 1.0
    gap_stiff = stiff.lambda_d / mixed.lambda_d - 1.0
    gap_base = base.lambda_d / mixed.lambda_d - 1.0
    record(
        "confiner model: lambda_d against the mixed cell at nu 0.4999 "
        f"({mixed.lambda_d:.6f}, V/V0 {mixed.volume_ratio:.5f})",
        f"nu 0.3 p 1000: {gap_soft:+.2%}; nu 0.49 p 0: {gap_base:+.2%}; "
        f"nu 0.49 p 1000: {gap_stiff:+.3%}",
        "the near-incompressible answer",
        "nu 0.49 + p 1000 within 0.2 %; nu 0.3 + p 1000 off by > 1 %",
        "the penalty holds the total volume only; at nu 0.49 the material holds J ~ 1 "
        "(its own bulk modulus, 16.7 E, leaves J - 1 ~ 1e-2 locally: +0.10 % measured)",
    )
    assert abs(gap_stiff) < 2e-3
    assert abs(gap_stiff) < abs(gap_base)
    assert abs(gap_soft) > 1e-2
