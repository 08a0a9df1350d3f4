"""The full model with the Mooney-Rivlin and Ogden laws (issue 15, item 2).

The neo-Hooke limits of both laws give the seed law's lambda_d through the whole
solve (1e-8: the solver's own reproducibility is ~5e-8 at gap_tolerance 1e-7 on
a soft cell and ~1e-12 at E_cell/E_gel = 1, where these run); the stiffening and
softening laws converge to valid states over the modulus range.
"""

import json

import numpy as np
import pytest

from confiner import simulate
from confiner.cli import main
from confiner.curves import MasterCurve

from ..conftest import SMALL

LIMIT_TOL = 1e-8


def test_ogden_alpha_2_from_the_cli_is_neo_hooke(small_result, capsys, record) -> None:
    small = [f"{key}={value}" for key, value in SMALL.items()]
    args = ["simulate", "--json"]
    for item in [*small, "cell.material=ogden", "cell.ogden_alpha=[2.0]",
                 "cell.ogden_mu_fractions=[1.0]", "gel.material=ogden"]:  # fmt: skip
        args += ["--set", item]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["config"]["cell"]["ogden_alpha"] == [2.0]
    diff = abs(out["lambda_d"] - small_result.lambda_d)
    record("Ogden N = 1, alpha = 2 (cell and gel) vs neo-Hooke, full solve", f"{diff:.1e}",
           "lambda_d of eq. (5)", "1e-8", "solver tolerances")  # fmt: skip
    assert diff < LIMIT_TOL


def test_a_mooney_rivlin_curve_without_c01_is_neo_hooke(small_result, tmp_path, capsys,
                                                        record) -> None:  # fmt: skip
    """`confiner curve build --set cell.material=...` and `identify --curve` for another law."""
    out = tmp_path / "mr.tsv"
    small = [item for key, value in SMALL.items() for item in ("--set", f"{key}={value}")]
    laws = ["--set", "cell.material=mooney_rivlin", "--set", "gel.material=mooney_rivlin"]
    args = ["curve", "build", "-q", "--out", str(out), "--ratios", "1,2", *small, *laws]
    assert main(args) == 0
    curve = MasterCurve.load(out)
    assert curve.metadata["config"]["cell"]["material"] == "mooney_rivlin"
    at_one = float(curve.lambda_d[np.argmin(np.abs(curve.ratio - 1.0))])
    diff = abs(at_one - small_result.lambda_d)
    record("Mooney-Rivlin C01 = 0 (cell and gel) vs neo-Hooke, full solve", f"{diff:.1e}",
           "lambda_d of eq. (5)", "1e-8", "solver tolerances")  # fmt: skip
    assert diff < LIMIT_TOL
    capsys.readouterr()
    lam = 0.5 * (curve.lambda_d.min() + curve.lambda_d.max())
    ident = ["identify", "--json", "--curve", str(out), "--d0-um", "10", "--df-um",
             f"{10 * lam}", "--e-gel-kpa", "1"]  # fmt: skip
    assert main(ident) == 0
    found = json.loads(capsys.readouterr().out)
    assert found["status"] == "ok" and found["table_id"] == curve.metadata["table_id"]
    assert 1.0 < found["modulus_ratio"] < 2.0


@pytest.mark.slow
@pytest.mark.parametrize(
    "law",
    [
        {"cell.material": "mooney_rivlin", "cell.mooney_rivlin_c01_fraction": 0.5},
        {"cell.material": "ogden", "cell.ogden_alpha": [5.0]},
    ],
    ids=["mooney_rivlin_0.5", "ogden_alpha_5"],
)
def test_the_laws_converge_over_the_modulus_range(law, record) -> None:
    """E_cell/E_gel = 100 .. 0.01 on the default model: converged, valid states."""
    from confiner import Config

    lambdas = []
    for ratio in (100.0, 1.0, 0.1, 0.01):
        result = simulate(Config().with_updates({**law, "cell.modulus_ratio": ratio}))
        assert result.converged, (ratio, result.reason)
        assert result.min_jacobian > 0.0
        assert result.self_intersections == 0
        lambdas.append(result.lambda_d)
    record(f"{next(iter(law.values()))} {list(law.values())[-1]}: lambda_d at 100, 1, 0.1, "
           "0.01", ", ".join(f"{v:.4f}" for v in lambdas), "converged, J > 0", "valid")  # fmt: skip
    assert lambdas == sorted(lambdas)  # a softer cell widens more
