"""The suspended sphere: held only by frictionless contact, in global equilibrium."""

from __future__ import annotations

import numpy as np
import pytest

from tests.conftest import small_config, solved


@pytest.fixture(scope="module")
def sphere_solved():
    return solved(small_config(**{"geometry.cell_shape": "suspended_sphere"}))


@pytest.fixture(scope="module")
def sphere(sphere_solved):
    return sphere_solved[1]


def test_sphere_reaches_a_valid_equilibrium(sphere):
    assert sphere.status == "converged", sphere.reason
    assert sphere.min_jacobian > 0.5 and sphere.max_penetration <= 1e-3
    # Squeezed between gel and glass: shorter (from 1) and wider (from 1).
    assert 0.5 < sphere.height < 1.0 and sphere.lambda_d > 1.05
    assert 0.98 < sphere.volume_ratio < 1.0  # nu = 0.49: nearly incompressible


def test_glass_carries_the_piston_force(sphere, sphere_solved, record):
    """At delta = 0.5 the gel does not reach the glass: all the piston force goes
    through the cell into the glass contact (global equilibrium, to the Newton
    tolerance)."""
    model = sphere_solved[0]
    x = model.problem.positions(sphere.steps[-1].u)
    glass = model.cell_glass
    reaction = float(np.sum(glass.surface.weight * glass.pressure(x)))
    record(
        "suspended sphere: glass reaction = piston force",
        f"{abs(reaction / sphere.piston_force - 1):.1e}",
        "global equilibrium",
        "1e-6",
        "Newton tolerance",
    )
    assert np.all(model.gel_glass.pressure(x) == 0.0)
    assert reaction == pytest.approx(sphere.piston_force, rel=1e-6)
