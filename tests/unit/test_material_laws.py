"""Mooney-Rivlin and Ogden (eq. 34) in the style of seed eq. 5 (shared/verification.md 11).

Derivatives by finite differences, the neo-Hooke limits, the small-strain moduli,
and the homogeneous closed forms (uniaxial stress, equibiaxial, simple shear)
derived here from the principal-stretch forms of the energies, independently of
the laws' tensor expressions.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from confiner.materials import (
    LAWS,
    MooneyRivlin,
    NeoHooke,
    Ogden,
    lame_parameters,
    law_from_settings,
    ogden_moduli,
)
from confiner.materials._tensor import det3

NU = 0.45

LAWS_UNDER_TEST = {
    "mooney_rivlin_0.25": MooneyRivlin.from_youngs(1.0, NU, 0.25),
    "mooney_rivlin_0.9": MooneyRivlin.from_youngs(1.0, NU, 0.9),
    "ogden_alpha_-2": Ogden.from_youngs(1.0, NU, (-2.0,), (1.0,)),
    "ogden_alpha_9": Ogden.from_youngs(1.0, NU, (9.0,), (1.0,)),
    "ogden_3_terms": Ogden.from_youngs(1.0, NU, (1.3, 5.0, -2.0), (0.4, 0.4, 0.2)),
}


def _random_f(n: int = 6, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.eye(3) + 0.2 * rng.normal(size=(n, 3, 3))


def _rotation(seed: int) -> np.ndarray:
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    return q * np.sign(np.diag(r))


def _equal_stretch_states() -> np.ndarray:
    """F = I, equibiaxial diag(s, s, a) (also rotated on both sides), all three equal."""
    R, Q = _rotation(1), _rotation(2)
    return np.array([np.eye(3), np.diag([1.2, 1.2, 0.7]), R @ np.diag([0.8, 0.8, 1.3]) @ Q,
                     1.1 * np.eye(3), R @ np.diag([0.9, 1.1, 0.9])])  # fmt: skip


def _fd_stress(law, F, eps=1e-6):
    num = np.zeros_like(F)
    for k in range(3):
        for L in range(3):
            d = np.zeros((3, 3))
            d[k, L] = eps
            num[:, k, L] = (law.energy(F + d) - law.energy(F - d)) / (2 * eps)
    return num


def _fd_tangent(law, F, eps=1e-6):
    num = np.zeros((len(F), 3, 3, 3, 3))
    for k in range(3):
        for L in range(3):
            d = np.zeros((3, 3))
            d[k, L] = eps
            num[..., k, L] = (law.stress(F + d) - law.stress(F - d)) / (2 * eps)
    return num


def _cauchy(law, F: np.ndarray) -> np.ndarray:
    return np.einsum("...iJ,...kJ->...ik", law.stress(F), F) / det3(F)[..., None, None]


def _kirchhoff_principal(law, stretches: np.ndarray) -> np.ndarray:
    """Principal Kirchhoff stresses tau_i = l_i dPsi/dl_i from the principal-stretch form."""
    l1, l2, l3 = stretches
    log_j = np.log(l1 * l2 * l3)
    sq = np.asarray(stretches) ** 2
    if isinstance(law, MooneyRivlin):
        i1 = sq.sum()
        m = 2.0 * (law.c10 + 2.0 * law.c01)
        return 2.0 * law.c10 * sq + 2.0 * law.c01 * sq * (i1 - sq) - m + law.lmbda * log_j
    tau = law.lmbda * log_j * np.ones(3)
    for mu, alpha in zip(law.mu, law.alpha, strict=True):
        tau = tau + mu * (np.asarray(stretches) ** alpha - 1.0)
    return tau


@pytest.mark.parametrize("name", list(LAWS_UNDER_TEST))
def test_stress_and_tangent_are_the_derivatives(name, record) -> None:
    law = LAWS_UNDER_TEST[name]
    F = np.concatenate([_random_f(), _equal_stretch_states()])
    err_p = np.abs(_fd_stress(law, F) - law.stress(F)).max() / np.abs(law.stress(F)).max()
    num = _fd_tangent(law, F)
    err_a = np.abs(num - law.tangent(F)).max() / np.abs(num).max()
    record(f"{name}: P = dPsi/dF and A = dP/dF (incl. equal stretches, F = I)",
           f"P {err_p:.1e}, A {err_a:.1e}", "central FD, h = 1e-6", "1e-6 relative",
           "FD truncation + round-off")  # fmt: skip
    assert err_p < 1e-6
    assert err_a < 1e-6
    A = law.tangent(F)
    assert np.abs(A - np.einsum("...iJkL->...kLiJ", A)).max() < 1e-12 * np.abs(A).max()


@pytest.mark.parametrize("name", list(LAWS_UNDER_TEST))
def test_stress_free_with_the_small_strain_moduli_of_e_and_nu(name) -> None:
    """Psi(I) = 0, P(I) = 0 and A(I) = the linear-elastic tangent of E = 1, nu."""
    law = LAWS_UNDER_TEST[name]
    eye = np.eye(3)[None]
    assert law.energy(eye)[0] == pytest.approx(0.0, abs=1e-15)
    assert np.abs(law.stress(eye)).max() < 1e-14
    mu, lmbda = lame_parameters(1.0, NU)
    d = np.eye(3)
    linear = (lmbda * np.einsum("iJ,kL->iJkL", d, d) + mu * np.einsum("ik,JL->iJkL", d, d)
              + mu * np.einsum("iL,Jk->iJkL", d, d))  # fmt: skip
    assert np.abs(law.tangent(eye)[0] - linear).max() < 1e-12


def test_the_tangent_is_continuous_through_equal_stretches() -> None:
    """Ogden's principal-stretch tangent at l1 = l2 is the limit of l1 -> l2."""
    law = LAWS_UNDER_TEST["ogden_3_terms"]
    at = law.tangent(np.diag([1.2, 1.2, 0.7])[None])[0]
    for gap in (1e-4, 1e-7, 1e-10, 1e-14):
        near = law.tangent(np.diag([1.2 * (1 + gap), 1.2, 0.7])[None])[0]
        # A is smooth in F: the difference is O(gap), never 0/0 noise
        assert np.abs(near - at).max() <= 1e-12 + 10 * gap * np.abs(at).max()


@pytest.mark.parametrize("nu", [0.3, 0.49])
def test_the_neo_hooke_limits_are_exact(nu) -> None:
    """MR with C01 = 0 and Ogden with N = 1, alpha = 2 are eq. (5), to round-off."""
    seed = NeoHooke.from_youngs(1.0, nu)
    F = np.concatenate([_random_f(20, seed=5), _equal_stretch_states()])
    scale_a = np.abs(seed.tangent(F)).max()
    for law in (MooneyRivlin.from_youngs(1.0, nu, 0.0), Ogden.from_youngs(1.0, nu)):
        assert np.abs(law.energy(F) - seed.energy(F)).max() < 1e-14
        assert np.abs(law.stress(F) - seed.stress(F)).max() < 1e-14
        assert np.abs(law.tangent(F) - seed.tangent(F)).max() < 1e-14 * scale_a


def test_parameters_from_young_and_nu() -> None:
    mu, lmbda = lame_parameters(1.0, 0.49)
    mr = MooneyRivlin.from_youngs(1.0, 0.49, 0.5)
    assert mr.c01 / (mr.c10 + mr.c01) == pytest.approx(0.5, rel=1e-15)
    assert mr.mu == pytest.approx(mu, rel=1e-15)
    assert mr.lmbda == pytest.approx(lmbda - 4.0 * mr.c01, rel=1e-15)
    og = Ogden.from_youngs(1.0, 0.49, (5.0, -2.0), (0.75, 0.25))
    assert og.mu == pytest.approx((2 * 0.75 * mu / 5.0, 2 * 0.25 * mu / -2.0), rel=1e-15)
    assert og.shear_modulus == pytest.approx(mu, rel=1e-15)
    assert og.lmbda == lmbda
    assert ogden_moduli(mu, (2.0,), (1.0,)) == (mu,)
    with pytest.raises(ValueError, match=r"nu >= 0\.3214"):
        MooneyRivlin.from_youngs(1.0, 0.3, 0.9)
    with pytest.raises(ValueError, match="non-zero"):
        Ogden.from_youngs(1.0, 0.3, (0.0,), (1.0,))


def test_scaled_and_split_volumetric() -> None:
    F = _random_f(seed=8)
    for law in LAWS_UNDER_TEST.values():
        np.testing.assert_allclose(law.scaled(3.0).stress(F), 3.0 * law.stress(F), rtol=1e-13)
        rest, vol = law.split_volumetric(2.0)
        U, _, _ = vol.values(det3(F))
        np.testing.assert_allclose(rest.energy(F) + U, law.energy(F), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("name", list(LAWS_UNDER_TEST))
@pytest.mark.parametrize("s", [0.6, 1.4])
def test_uniaxial_stress(name, s, record) -> None:
    """F = diag(a, a, s) with sigma_xx = sigma_yy = 0: a from tau_1(a, a, s) = 0."""
    law = LAWS_UNDER_TEST[name]
    a = brentq(lambda x: _kirchhoff_principal(law, np.array([x, x, s]))[0], 0.3, 3.0,
               xtol=1e-15, rtol=1e-15)  # fmt: skip
    stretches = np.array([a, a, s])
    expected_zz = _kirchhoff_principal(law, stretches)[2] / (a * a * s)
    sigma = _cauchy(law, np.diag(stretches)[None])[0]
    record(f"{name}: uniaxial stress s = {s}", f"a = {a:.10f}, sigma_zz = {sigma[2, 2]:.10f}",
           "principal-stretch form, lateral stretch by brentq", "1e-10", "round-off")  # fmt: skip
    assert np.abs(sigma[:2, :2]).max() < 1e-10
    assert sigma[2, 2] == pytest.approx(expected_zz, abs=1e-10)
    assert (sigma[2, 2] < 0) == (s < 1)


@pytest.mark.parametrize("name", list(LAWS_UNDER_TEST))
@pytest.mark.parametrize("s", [0.8, 1.3])
def test_equibiaxial_stress(name, s) -> None:
    """F = diag(s, s, a) with sigma_zz = 0 (two equal stretches): a from tau_3 = 0."""
    law = LAWS_UNDER_TEST[name]
    a = brentq(lambda x: _kirchhoff_principal(law, np.array([s, s, x]))[2], 0.3, 3.0,
               xtol=1e-15, rtol=1e-15)  # fmt: skip
    stretches = np.array([s, s, a])
    expected = _kirchhoff_principal(law, stretches)[0] / (s * s * a)
    sigma = _cauchy(law, np.diag(stretches)[None])[0]
    assert abs(sigma[2, 2]) < 1e-10
    assert sigma[0, 0] == pytest.approx(expected, abs=1e-10)
    assert sigma[1, 1] == pytest.approx(expected, abs=1e-10)
    assert np.abs(sigma - np.diag(np.diag(sigma))).max() < 1e-12


@pytest.mark.parametrize("name", list(LAWS_UNDER_TEST))
@pytest.mark.parametrize("gamma", [0.3, 1.0])
def test_simple_shear(name, gamma) -> None:
    """F = I + gamma e1 (x) e2 (J = 1): principal stretches l = gamma/2 + sqrt(1 + gamma^2/4),
    1/l, 1, principal axes at theta with tan(2 theta) = 2 / gamma."""
    law = LAWS_UNDER_TEST[name]
    F = np.eye(3)
    F[0, 1] = gamma
    l1 = 0.5 * gamma + np.sqrt(1.0 + 0.25 * gamma**2)
    tau = _kirchhoff_principal(law, np.array([l1, 1.0 / l1, 1.0]))
    theta = 0.5 * np.arctan2(2.0, gamma)
    c, s = np.cos(theta), np.sin(theta)
    sigma = _cauchy(law, F[None])[0]
    assert sigma[0, 1] == pytest.approx((tau[0] - tau[1]) * s * c, abs=1e-10)
    assert sigma[0, 0] == pytest.approx(tau[0] * c**2 + tau[1] * s**2, abs=1e-10)
    assert sigma[1, 1] == pytest.approx(tau[0] * s**2 + tau[1] * c**2, abs=1e-10)
    assert sigma[2, 2] == pytest.approx(tau[2], abs=1e-10)
    if isinstance(law, MooneyRivlin):  # the classic results: sigma_12 = mu gamma, ...
        assert sigma[0, 1] == pytest.approx(law.mu * gamma, abs=1e-12)
        assert sigma[2, 2] == pytest.approx(2.0 * law.c01 * gamma**2, abs=1e-12)


def test_registry_builds_every_configured_law() -> None:
    from confiner.config import MATERIALS, Config
    from confiner.config._schema import MAX_C01_FRACTION
    from confiner.materials._mooney_rivlin import MAX_C01_FRACTION as LAW_MAX

    assert set(LAWS) == set(MATERIALS)
    assert MAX_C01_FRACTION == LAW_MAX
    config = Config().with_updates(
        {"cell.material": "ogden", "cell.ogden_alpha": [5.0, -2.0],
         "cell.ogden_mu_fractions": [0.5, 0.5], "gel.material": "mooney_rivlin",
         "gel.mooney_rivlin_c01_fraction": 0.25}
    )  # fmt: skip
    cell = law_from_settings(2.0, config.cell)
    assert isinstance(cell, Ogden) and cell.alpha == (5.0, -2.0)
    assert cell.shear_modulus == pytest.approx(lame_parameters(2.0, 0.49)[0], rel=1e-15)
    gel = law_from_settings(1.0, config.gel)
    assert isinstance(gel, MooneyRivlin) and gel.c01 / gel.mu == pytest.approx(0.125)
    assert isinstance(law_from_settings(1.0, Config().cell), NeoHooke)
