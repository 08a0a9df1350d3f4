"""The viscoelastic law on homogeneous states against the standard linear solid (SLS)
in closed form (shared/verification.md 11), at small strain (1e-4).

Only the isochoric part relaxes (shear modulus G(t) = G0 g(t), bulk K constant), so:
- uniaxial strain F = diag(1, 1, s) has the P-wave modulus M(t) = K + 4/3 G(t), a
  Prony series with the law's own times;
- uniaxial stress F = diag(a, a, s) (a from sigma_xx = 0, a 1D root per step) is an SLS
  with E_0 = 9 K G0 / (3K + G0), E_inf = 9 K G_inf / (3K + G_inf) and the time
  tau_E = tau (3K + G0) / (3K + G_inf) (Laplace transform of E = 9 K G / (3 K + G)).
The load is a fast ramp (t_r = 0.1 tau) then a hold; the closed forms are those of
the ramp-hold (the Boltzmann integral of a linear ramp), so the only errors are the
small-strain one (relative O(1e-4)) and the time integration's.

The exponential integrator assumes the fictitious stress linear in time over a step:
exact for a prescribed piecewise-linear strain (uniaxial strain), second order where
the strain itself relaxes (the lateral stretch of uniaxial stress, creep).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
import pytest
from scipy.optimize import brentq

from confiner.materials import NeoHooke, Viscoelastic

EPS = 1e-4  # the strain amplitude: small strain
TAU = 1.0
T_RAMP = 0.1 * TAU
HOLD = 5.0 * TAU
T_END = T_RAMP + HOLD
NU = 0.3  # compressible enough that uniaxial stress differs from uniaxial strain


def _moduli(base: NeoHooke) -> tuple[float, float]:
    return base.mu, base.lmbda + 2.0 * base.mu / 3.0


def _grid(level: int) -> np.ndarray:
    """Ramp in 2 * 2^level steps, hold in steps of 0.5 tau / 2^level (uniform refinement)."""
    ramp = np.linspace(0.0, T_RAMP, 2 * 2**level + 1)
    hold = np.arange(1, round(HOLD / (0.5 * TAU)) * 2**level + 1)
    return np.concatenate([ramp, T_RAMP + hold * 0.5 * TAU / 2**level])


def _ramp_hold(t: np.ndarray, rate: float, relaxed: float, terms: list[tuple[float, float]]):
    """Boltzmann integral of a ramp of ``rate`` over [0, T_RAMP] with the kernel
    relaxed + sum_i c_i exp(-t / tau_i): the closed form of the ramp-hold response."""
    m = np.minimum(t, T_RAMP)
    out = relaxed * m
    for c, tau in terms:
        out = out + c * tau * (np.exp(-(t - m) / tau) - np.exp(-t / tau))
    return rate * out


def _root(f: Callable[[float], float]) -> float:
    return brentq(f, 1.0 - 20 * EPS, 1.0 + 20 * EPS, xtol=1e-16, rtol=1e-15)


def _stress_history(law: Viscoelastic, times: np.ndarray, lateral_free: bool) -> np.ndarray:
    """P_zz at each time under the prescribed axial ramp-hold (lateral free or fixed)."""
    state = law.initial_state(())
    out = [0.0]
    for t0, t1 in itertools.pairwise(times):
        step = law.incremental(state, t1 - t0)
        s = 1.0 + EPS * min(t1, T_RAMP) / T_RAMP
        a = 1.0
        if lateral_free:
            a = _root(lambda a, s=s, step=step: float(step.stress(np.diag([a, a, s]))[0, 0]))
        F = np.diag([a, a, s])
        out.append(float(step.stress(F)[2, 2]))
        state = law.updated_state(F, state, t1 - t0)
    return np.array(out)


def _creep_history(law: Viscoelastic, times: np.ndarray, stress: float) -> np.ndarray:
    """Axial strain s - 1 in uniaxial strain under a ramp-hold of P_zz to ``stress``."""
    state = law.initial_state(())
    out = [0.0]
    for t0, t1 in itertools.pairwise(times):
        step = law.incremental(state, t1 - t0)
        target = stress * min(t1, T_RAMP) / T_RAMP
        s = _root(lambda s, step=step, target=target: float(
            step.stress(np.diag([1.0, 1.0, s]))[2, 2]) - target)  # fmt: skip
        out.append(s - 1.0)
        state = law.updated_state(np.diag([1.0, 1.0, s]), state, t1 - t0)
    return np.array(out)


def _study(run: Callable[[np.ndarray], np.ndarray], exact: Callable[[np.ndarray], np.ndarray]):
    """Step-size study on the coarsest grid's times, 4 levels of dt = tau/2 .. tau/16.

    Returns the largest error against the closed form per level and the observed
    order in dt from the differences between successive levels (which cancel the
    small-strain error, the same on every level), both relative to the final value.
    """
    # Each level halves every step: the coarse grid's times are every 2^level-th.
    values = [run(_grid(level))[:: 2**level] for level in range(4)]
    reference = exact(_grid(0))
    scale = abs(reference[-1])
    errors = np.array([np.abs(v - reference).max() / scale for v in values])
    changes = np.array([np.abs(a - b).max() / scale for a, b in itertools.pairwise(values)])
    order = float(np.polyfit(np.arange(len(changes)) * np.log(0.5), np.log(changes), 1)[0])
    return errors, changes, order


def test_sls_relaxation_in_uniaxial_stress(record) -> None:
    base = NeoHooke.from_youngs(1.0, NU)
    g = 0.6
    law = Viscoelastic(base, (g,), (TAU,))
    G0, K = _moduli(base)
    G_inf = (1.0 - g) * G0
    E0, E_inf = 9 * K * G0 / (3 * K + G0), 9 * K * G_inf / (3 * K + G_inf)
    tau_E = TAU * (3 * K + G0) / (3 * K + G_inf)

    def exact(t):
        return _ramp_hold(t, EPS / T_RAMP, E_inf, [(E0 - E_inf, tau_E)])

    errors, _, order = _study(lambda t: _stress_history(law, t, lateral_free=True), exact)
    record("SLS relaxation, uniaxial stress: error at dt = tau/2 .. tau/16",
           ", ".join(f"{e:.1e}" for e in errors), "closed form (ramp-hold)", "1e-3",
           "small strain 1e-4; exponential integrator")  # fmt: skip
    record("SLS relaxation, uniaxial stress: observed order in dt", f"{order:.2f}",
           "2 (stress linear in time over a step)", "1.8-2.2")  # fmt: skip
    assert errors.max() < 1e-3
    assert 1.8 < order < 2.2
    # The relaxation is real: the stress falls by E_inf / E0.
    assert exact(np.array([T_END]))[0] / exact(np.array([T_RAMP]))[0] < 0.75


def test_prony_relaxation_in_uniaxial_strain_is_exact_for_any_step(record) -> None:
    """A prescribed piecewise-linear strain: the exponential integrator has no time error."""
    base = NeoHooke.from_youngs(1.0, NU)
    g, tau = (0.3, 0.4), (0.2 * TAU, 2.0 * TAU)
    law = Viscoelastic(base, g, tau)
    G0, K = _moduli(base)
    M_inf = K + 4.0 / 3.0 * G0 * (1.0 - sum(g))

    def exact(t):
        terms = [(4.0 / 3.0 * G0 * gi, ti) for gi, ti in zip(g, tau, strict=True)]
        return _ramp_hold(t, EPS / T_RAMP, M_inf, terms)

    errors, changes, _ = _study(lambda t: _stress_history(law, t, lateral_free=False), exact)
    record("Prony (2 terms) relaxation, uniaxial strain: error at dt = tau/2 .. tau/16",
           ", ".join(f"{e:.1e}" for e in errors), "closed form (ramp-hold)", "1e-3",
           "exact integrator; what is left is the small-strain error O(1e-4)")  # fmt: skip
    assert errors.max() < 1e-3
    # No time-step error: successive grids agree to far below the small-strain error
    # (what is left is the finite-strain S_bar, not linear in the strain: O(EPS dt^2)).
    record("Prony relaxation, uniaxial strain: change between dt levels",
           f"{changes.max():.1e}", "0 (exact integrator)", "1e-6")  # fmt: skip
    assert changes.max() < 1e-6


def test_sls_creep_in_uniaxial_strain(record) -> None:
    base = NeoHooke.from_youngs(1.0, NU)
    g = 0.6
    law = Viscoelastic(base, (g,), (TAU,))
    G0, K = _moduli(base)
    M0, M_inf = K + 4.0 / 3.0 * G0, K + 4.0 / 3.0 * G0 * (1.0 - g)
    tau_c = TAU * M0 / M_inf
    stress = EPS * M0

    def exact(t):
        return _ramp_hold(t, stress / T_RAMP, 1.0 / M_inf, [(-(1.0 / M_inf - 1.0 / M0), tau_c)])

    errors, _, order = _study(lambda t: _creep_history(law, t, stress), exact)
    record("SLS creep, uniaxial strain: error at dt = tau/2 .. tau/16",
           ", ".join(f"{e:.1e}" for e in errors), "closed form (ramp-hold)", "1e-3",
           "small strain 1e-4; exponential integrator")  # fmt: skip
    record("SLS creep, uniaxial strain: observed order in dt", f"{order:.2f}",
           "2", "1.8-2.2")  # fmt: skip
    assert errors.max() < 1e-3
    assert 1.8 < order < 2.2
    assert exact(np.array([T_END]))[0] / exact(np.array([T_RAMP]))[0] > 1.2  # it creeps


@pytest.mark.parametrize("dt", [0.1, 2.0])
def test_a_long_hold_relaxes_to_the_relaxed_law(dt) -> None:
    """After many relaxation times the stress is the relaxed law's, whatever the step."""
    base = NeoHooke.from_youngs(1.0, NU)
    law = Viscoelastic(base, (0.6,), (TAU,))
    times = np.concatenate([[0.0, T_RAMP], T_RAMP + dt * np.arange(1, int(40 * TAU / dt) + 1)])
    P = _stress_history(law, times, lateral_free=False)
    s = 1.0 + EPS
    relaxed = float(law.relaxed.stress(np.diag([1.0, 1.0, s]))[2, 2])
    assert P[-1] == pytest.approx(relaxed, rel=1e-12)
