"""A viscoelastic cell in the confiner model: its elastic limits.

The small model of tests/conftest.py (coarse mesh, 10 x 10 D0 gel, attached bonded
hemisphere, axisymmetric, E_cell/E_gel = 1, nu = 0.49, travel 0.5 D0 ramped over one
time unit t_s), with a one-term Prony series g = 0.6 on the cell:
- relaxation time 1e6 t_s: the ramp is instantaneous for the cell, lambda_d is the
  elastic one with the instantaneous (base) law (expected error ~ g dt / tau ~ 1e-7);
- relaxation time 1 t_s, held to 1000 t_s: lambda_d is the elastic one with the relaxed
  law (a hold step of ~100 t_s leaves a history of exp(-100): none);
- fractions 0: the elastic model to round-off.
"""

from __future__ import annotations

import dataclasses

import pytest

from confiner.materials import NeoHooke, Viscoelastic, lame_parameters
from confiner.model import build_model, solve, solver_settings
from confiner.solver import PistonProgram
from tests.conftest import small_config

G = 0.6


def _stretch_error(value: float, reference: float) -> float:
    """Relative error in lambda_d."""
    return abs(value - reference) / reference


def test_zero_fractions_are_the_elastic_model(record) -> None:
    model = build_model(small_config())
    model.bodies["cell"].material = Viscoelastic(NeoHooke.from_youngs(1.0, 0.49), (0.0,), (1.0,))
    assert model.problem.stateful
    result = solve(model)
    assert result.status == "converged"
    # A history-dependent law brings every step to the contact tolerance (each step's
    # state is an equilibrium); the elastic reference takes the same path. (The plain
    # elastic ramp, equilibrated at its end only, lands 8.4e-9 away: within the contact
    # tolerance's spread of reruns, ~5e-8.)
    _, stepping = solver_settings(small_config())
    elastic = solve(
        build_model(small_config()),
        stepping=dataclasses.replace(stepping, equilibrate_each_step=True),
    )
    difference = abs(result.lambda_d - elastic.lambda_d)
    record("viscoelastic cell, g = 0: lambda_d against the elastic model", f"{difference:.1e}",
           "elastic solve", "1e-12", "the same law evaluated by another path")  # fmt: skip
    assert difference <= 1e-12


def test_an_instantaneous_ramp_gives_the_instantaneous_elastic_answer(small_result, record) -> None:
    config = small_config(**{"cell.prony_fractions": [G], "cell.prony_times": [1e6]})
    model = build_model(config)
    assert model.problem.stateful
    result = solve(model)
    assert result.status == "converged"
    error = _stretch_error(result.lambda_d, small_result.lambda_d)
    record("viscoelastic cell, ramp 1e-6 tau: lambda_d against the instantaneous elastic",
           error, "elastic solve, base law", "1e-3", "issue 16: 0.1 %")  # fmt: skip
    assert error < 1e-3
    assert result.history[-1]["time"] == pytest.approx(1.0)


@pytest.mark.slow
def test_a_long_hold_gives_the_relaxed_elastic_answer(small_result, record) -> None:
    law = Viscoelastic(NeoHooke.from_youngs(1.0, 0.49), (G,), (1.0,))
    elastic = build_model(small_config())
    elastic.bodies["cell"].material = law.relaxed
    relaxed = solve(elastic)
    config = small_config(**{"cell.prony_fractions": [G], "cell.prony_times": [1.0]})
    held = solve(build_model(config), program=PistonProgram((0.0, 1.0, 1000.0), (0.0, 0.5, 0.5)))
    assert relaxed.status == "converged" and held.status == "converged"
    assert any(h["time"] > 1.0 for h in held.history), "the hold was stepped"
    error = _stretch_error(held.lambda_d, relaxed.lambda_d)
    record("viscoelastic cell, hold 1000 tau: lambda_d against the relaxed elastic",
           error, "elastic solve, relaxed law", "1e-3", "issue 16: 0.1 %")  # fmt: skip
    assert error < 1e-3
    # What the relaxed law is not: a neo-Hooke cell of the relaxed small-strain moduli
    # (shear g_inf mu, bulk K unchanged); it differs at finite strain.
    mu, lmbda = lame_parameters(1.0, 0.49)
    mu_inf, K = (1.0 - G) * mu, lmbda + 2.0 * mu / 3.0
    e_inf = 9.0 * K * mu_inf / (3.0 * K + mu_inf)
    nu_inf = (3.0 * K - 2.0 * mu_inf) / (2.0 * (3.0 * K + mu_inf))
    matched = solve(build_model(small_config(**{"cell.modulus_ratio": e_inf, "cell.nu": nu_inf})))
    assert matched.status == "converged"
    gap = _stretch_error(relaxed.lambda_d, matched.lambda_d)
    record("relaxed law against neo-Hooke with E_inf, nu_inf (small-strain matched)",
           gap, "information", "none", "finite-strain difference of the two laws")  # fmt: skip
    assert relaxed.lambda_d > small_result.lambda_d + 0.05  # far softer than the base law
