"""The culture's unit cell under a pressure: the force-controlled piston against
displacement control at the same travel."""

from __future__ import annotations

import pytest

from confiner import Config, simulate
from tests.conftest import small_config

#: A small unit cell: coarse mesh, 2 D0 gel, cells 2 D0 apart (area per cell 4 D0^2).
UNIT = {"mesh.preset": "coarse", "geometry.gel_height": 2.0, "geometry.cell_spacing": 2.0}


@pytest.mark.slow  # two solves, 191 s on a 2-core machine loaded 12-fold (~40 s idle)
def test_pressure_mode_equals_displacement_mode_at_the_same_travel(record) -> None:
    pres = simulate(Config().with_updates({**UNIT, "load.mode": "pressure",
                                           "load.pressure_ratio": 0.05}))  # fmt: skip
    assert pres.status == "converged", pres.reason
    assert pres.piston_pressure == pytest.approx(0.05, rel=1e-9)  # force balance at the result
    assert pres.piston_force == pytest.approx(0.05 * 4.0, rel=1e-9)  # P x area per cell
    disp = simulate(Config().with_updates({**UNIT, "load.displacement": pres.displacement}))
    assert disp.status == "converged", disp.reason
    record(
        "unit cell (spacing 2 D0), P = 0.05 E_gel, then displacement control at its travel",
        f"force {abs(disp.piston_force / pres.piston_force - 1):.1e}, lambda_d "
        f"{abs(disp.lambda_d / pres.lambda_d - 1):.1e}",
        "the same equilibrium",
        "1e-6 / 1e-6",
        "contact KKT tolerance 1e-7 D0 on both; the piston's force balance is a Newton unknown",
    )
    assert disp.piston_force == pytest.approx(pres.piston_force, rel=1e-6)
    assert disp.lambda_d == pytest.approx(pres.lambda_d, rel=1e-6)
    assert pres.history[-1]["displacement"] == pytest.approx(pres.displacement, rel=1e-12)


def test_pressure_mode_near_zero_pressure(record) -> None:
    # docs/model.md noted the pressure mode as ill-conditioned below the pressure at
    # which the far-field gel reaches the glass (here ~1e-3 E_gel): the travel was
    # searched on a force that hardly grows with it. Under a dead piston force the
    # travel is an unknown of the solve.
    res = simulate(small_config(**{"load.mode": "pressure", "load.pressure_ratio": 1e-6}))
    assert res.status == "converged", res.reason
    assert res.piston_pressure == pytest.approx(1e-6, rel=1e-9)
    record(
        "pressure mode at P = 1e-6 E_gel (small free-sided model)",
        f"travel {res.displacement:.3g} D0, lambda_d - 1 = {res.lambda_d - 1:.1e}",
        "a just-touching state: small travel, no widening to speak of",
        "travel < 0.05 D0, lambda_d - 1 < 1e-4",
        "the cell alone carries the force (~1e-3 of the gel's far-field force at 0.5 D0)",
    )
    assert 0.0 < res.displacement < 0.05
    assert 0.0 <= res.lambda_d - 1.0 < 1e-4


@pytest.mark.slow
def test_issue_20_failing_case_converges(record) -> None:
    """E_cell/E_gel = 0.3, P/E_gel = 0.1 on the free-sided 50 x 39 slab (issue 20).

    It failed after 1178 Newton iterations: the Uzawa multipliers cycled with period 2
    at the squeezed cell's rim (a contact-held state of negative stiffness); the
    equilibration now raises the penalties when the KKT residual stalls.
    """
    res = simulate(Config().with_updates({"cell.modulus_ratio": 0.3, "load.mode": "pressure",
                                          "load.pressure_ratio": 0.1}))  # fmt: skip
    assert res.status == "converged", res.reason
    record(
        "issue 20's failing pressure case (ratio 0.3, P = 0.1 E_gel, free 50 x 39 gel)",
        f"converged in {res.newton_iterations} Newton iterations, travel {res.displacement:.4f}"
        f" D0, lambda_d {res.lambda_d:.5f}",
        "a valid state (was: failed after 1178 iterations)",
        "status converged, P within 1e-9",
        "force balance is a Newton equation; the contact KKT residual below 1e-7 D0",
    )
    assert res.piston_pressure == pytest.approx(0.1, rel=1e-9)
    assert res.max_penetration < 1e-3
