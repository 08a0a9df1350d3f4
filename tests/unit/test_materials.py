"""Neo-Hooke (seed eq. 5): derivatives and closed forms (shared/verification.md 1)."""

import numpy as np
import pytest

from confiner.materials import NeoHooke, lame_parameters
from confiner.materials._tensor import det3, inv3


def _random_f(n: int = 6, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.eye(3) + 0.2 * rng.normal(size=(n, 3, 3))


def test_lame_parameters_match_reference_values() -> None:
    mu, lmbda = lame_parameters(1.0, 0.49)
    # shared/verification.md: nu = 0.49 -> mu = 0.335570, lambda = 16.442953
    assert mu == pytest.approx(0.335570, abs=1e-6)
    assert lmbda == pytest.approx(16.442953, abs=1e-6)


def test_energy_zero_and_stress_free_at_identity() -> None:
    m = NeoHooke.from_youngs(1.0, 0.3)
    eye = np.eye(3)[None]
    assert m.energy(eye)[0] == pytest.approx(0.0, abs=1e-15)
    assert np.abs(m.stress(eye)).max() < 1e-15


def test_stress_is_energy_gradient(record) -> None:
    m = NeoHooke.from_youngs(1.0, 0.45)
    F = _random_f()
    eps = 1e-6
    num = np.zeros_like(F)
    for k in range(3):
        for L in range(3):
            d = np.zeros((3, 3))
            d[k, L] = eps
            num[:, k, L] = (m.energy(F + d) - m.energy(F - d)) / (2 * eps)
    # central differences at eps = 1e-6: truncation ~1e-12, round-off ~1e-10
    err = np.abs(num - m.stress(F)).max()
    record("neo-Hooke (seed eq. 5) stress = dPsi/dF", f"{err:.1e}", "central FD, h = 1e-6",
           "1e-7", "FD truncation + round-off")  # fmt: skip
    assert err < 1e-7


def test_tangent_is_stress_gradient(record) -> None:
    m = NeoHooke.from_youngs(1.0, 0.49)
    F = _random_f(seed=1)
    eps = 1e-6
    num = np.zeros((len(F), 3, 3, 3, 3))
    for k in range(3):
        for L in range(3):
            d = np.zeros((3, 3))
            d[k, L] = eps
            num[..., k, L] = (m.stress(F + d) - m.stress(F - d)) / (2 * eps)
    err = np.abs(num - m.tangent(F)).max() / np.abs(num).max()
    record("neo-Hooke consistent tangent = dP/dF", f"{err:.1e}", "central FD, h = 1e-6",
           "1e-6 relative", "FD truncation + round-off")  # fmt: skip
    assert err < 1e-6


@pytest.mark.parametrize(
    ("nu", "s", "szz", "sxx"),
    [
        (0.3, 0.5, -1.37670829, -0.79978521),
        (0.3, 1.2, 0.22868024, 0.08765459),
        (0.49, 0.8, -4.73743038, -4.58642366),
        (0.49, 0.99, -0.17367177, -0.16692646),
    ],
)
def test_uniaxial_strain_cauchy_stress(nu: float, s: float, szz: float, sxx: float) -> None:
    # shared/verification.md table 1(a), given to 8 decimals
    sigma = NeoHooke.from_youngs(1.0, nu).cauchy_stress(np.diag([1.0, 1.0, s])[None])[0]
    assert sigma[2, 2] == pytest.approx(szz, abs=1e-8)
    assert sigma[0, 0] == pytest.approx(sxx, abs=1e-8)


def test_closed_form_inverse_and_determinant() -> None:
    F = _random_f(50, seed=3)
    inv, det = inv3(F)
    assert np.allclose(inv, np.linalg.inv(F), rtol=0, atol=1e-12)
    assert np.allclose(det, np.linalg.det(F), rtol=0, atol=1e-12)
    assert np.allclose(det3(F), det, rtol=0, atol=1e-14)


def test_scaled_multiplies_stress() -> None:
    m = NeoHooke.from_youngs(1.0, 0.4)
    F = _random_f()
    assert np.allclose(m.scaled(7.0).stress(F), 7.0 * m.stress(F), rtol=1e-14, atol=0)


def test_tangent_components_match_full_tangent() -> None:
    m = NeoHooke.from_youngs(1.0, 0.45)
    F = _random_f(seed=4)
    rows, cols = np.array([0, 0, 1, 1, 2]), np.array([0, 1, 0, 1, 2])
    full = m.tangent(F)[:, rows[:, None], cols[:, None], rows[None, :], cols[None, :]]
    assert np.allclose(m.tangent_components(F, rows, cols), full, rtol=0, atol=1e-13)


def test_isochoric_neo_hooke_derivatives_and_small_strain_limit() -> None:
    """The CalculiX/Abaqus law: P and A by central FD; same tangent as eq. (5) at F = I."""
    from confiner.materials import IsochoricNeoHooke

    m = IsochoricNeoHooke.from_youngs(1.0, 0.49)
    F = _random_f(seed=3)
    eps = 1e-6
    num_p = np.zeros_like(F)
    num_a = np.zeros((len(F), 3, 3, 3, 3))
    for k in range(3):
        for L in range(3):
            d = np.zeros((3, 3))
            d[k, L] = eps
            num_p[:, k, L] = (m.energy(F + d) - m.energy(F - d)) / (2 * eps)
            num_a[..., k, L] = (m.stress(F + d) - m.stress(F - d)) / (2 * eps)
    assert np.abs(num_p - m.stress(F)).max() < 1e-7  # measured 7e-10
    assert np.abs(num_a - m.tangent(F)).max() < 1e-6 * np.abs(num_a).max()  # measured 8e-11
    eye = np.eye(3)[None]
    seed_law = NeoHooke.from_youngs(1.0, 0.49)
    np.testing.assert_allclose(m.tangent(eye), seed_law.tangent(eye), atol=1e-12)
