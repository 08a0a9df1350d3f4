"""The Newtonian-fluid law: its stress -> 2 eta dev D for small steps, exact derivatives."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.materials import NewtonianFluid, StatefulLaw


def _states(rng: np.random.Generator, n: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Committed F_n and a nearby F (both with J > 0)."""
    Fn = np.eye(3) + 0.2 * rng.normal(size=(n, 3, 3))
    F = Fn + 0.05 * rng.normal(size=(n, 3, 3))
    assert np.all(np.linalg.det(Fn) > 0) and np.all(np.linalg.det(F) > 0)
    return Fn, F


def test_the_fluid_follows_the_stateful_protocol() -> None:
    assert isinstance(NewtonianFluid(1.0, 10.0, 1e-4), StatefulLaw)


def test_stress_and_tangent_against_finite_differences() -> None:
    rng = np.random.default_rng(7)
    Fn, F = _states(rng)
    law = NewtonianFluid(0.7, 3.0, 0.01).incremental(Fn, 0.2)
    P, A = law.stress(F), law.tangent(F)
    h = 1e-6
    for i in range(3):
        for j in range(3):
            dF = np.zeros((3, 3))
            dF[i, j] = h
            dW = (law.energy(F + dF) - law.energy(F - dF)) / (2 * h)
            assert np.allclose(dW, P[:, i, j], rtol=1e-7, atol=1e-8)
            dP = (law.stress(F + dF) - law.stress(F - dF)) / (2 * h)
            assert np.allclose(dP, A[:, :, :, i, j], rtol=1e-6, atol=1e-7)
    # Major symmetry: the tangent of a potential.
    assert np.allclose(A, np.einsum("...iJkL->...kLiJ", A), atol=1e-12)


@pytest.mark.parametrize("dt", [1e-3, 1e-5])
def test_cauchy_stress_tends_to_the_newtonian_stress(dt: float, record) -> None:
    """F = (I + L dt) F_n: sigma -> 2 eta dev sym(L), with an error O(dt)."""
    rng = np.random.default_rng(11)
    Fn = np.eye(3) + 0.3 * rng.normal(size=(3, 3))
    L = rng.normal(size=(3, 3))
    eta = 0.4
    fluid = NewtonianFluid(eta, bulk_modulus=1.0, shear_modulus=0.0)
    F = (np.eye(3) + L * dt) @ Fn
    P = fluid.incremental(Fn[None], dt).stress(F[None])[0]
    sigma = P @ F.T / np.linalg.det(F)
    D = 0.5 * (L + L.T)
    newtonian = 2 * eta * (D - np.trace(D) / 3 * np.eye(3))
    # The bulk part: K ln J / J I, J = det(F) / det(F_n) ~ 1 + tr(L) dt.
    volumetric = np.log(np.linalg.det(F)) / np.linalg.det(F) * np.eye(3)
    error = np.max(np.abs(sigma - volumetric - newtonian)) / np.max(np.abs(newtonian))
    record(
        f"fluid law: sigma vs 2 eta dev D, dt = {dt:g}",
        f"{error:.1e}",
        "Newtonian",
        f"{20 * dt:g}",
        "backward-Euler strain, error O(|L| dt)",
    )
    assert error < 20 * dt


def test_at_rest_the_fluid_is_its_elastic_part() -> None:
    fluid = NewtonianFluid(1.0, 10.0, 0.01)
    F = np.eye(3)[None] + 0.1
    step = fluid.incremental(fluid.initial_state((1,)), np.inf)
    assert np.allclose(step.stress(F), fluid.stress(F), atol=0.0)
    assert np.allclose(fluid.updated_state(F, fluid.initial_state((1,)), 0.1), F)


def test_bad_parameters_are_refused() -> None:
    with pytest.raises(ValueError, match="viscosity must be > 0"):
        NewtonianFluid(0.0, 1.0)
    with pytest.raises(ValueError, match="bulk modulus must be > 0"):
        NewtonianFluid(1.0, -1.0)
