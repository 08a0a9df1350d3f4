"""The viscoelastic law (Prony series on the isochoric part): the incremental potential's
derivatives, its limits, the recurrence, the configuration keys and the registry.

Tolerances: 1e-6 relative for central finite differences of step 1e-6 (truncation
~1e-12 relative, round-off ~1e-10 of the largest entry: measured 1e-10 to 3e-10);
1e-12 for algebraic identities.
"""

import numpy as np
import pytest

from confiner import ConfigError
from confiner.config import Config
from confiner.materials import (
    Hyperelastic,
    MooneyRivlin,
    NeoHooke,
    Ogden,
    StatefulLaw,
    Viscoelastic,
    ViscoelasticStep,
    law_from_settings,
)
from confiner.materials._tensor import det3, inv3
from confiner.materials._viscoelastic import fictitious_stress

from .test_material_laws import _fd_stress, _fd_tangent

NU = 0.45
BASES = {
    "neo_hooke": NeoHooke.from_youngs(1.0, NU),
    "mooney_rivlin": MooneyRivlin.from_youngs(1.0, NU, 0.3),
    "ogden_2_terms": Ogden.from_youngs(1.0, NU, (5.0, -2.0), (0.7, 0.3)),
}


def _gradients(scale: float, n: int = 6, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.eye(3) + scale * rng.normal(size=(n, 3, 3))


def _moderate_stretch(n: int = 6, seed: int = 1) -> np.ndarray:
    """Rotated stretches of 0.7-1.4 with a shear: well beyond small strain."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        q, r = np.linalg.qr(rng.normal(size=(3, 3)))
        q = q * np.sign(np.diag(r))
        q[:, 0] *= np.sign(np.linalg.det(q))  # a rotation, not a reflection
        U = np.diag(rng.uniform(0.7, 1.4, size=3))
        U[0, 1] = 0.2
        out.append(q @ U)
    return np.array(out)


def _history(law: Viscoelastic, n: int = 6) -> np.ndarray:
    """A state after two committed steps through different deformations."""
    state = law.initial_state((n,))
    state = law.updated_state(_gradients(0.15, n, seed=7), state, 0.3)
    return law.updated_state(_moderate_stretch(n, seed=8), state, 0.7)


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.mark.parametrize("name", list(BASES))
@pytest.mark.parametrize("near_identity", [True, False])
def test_the_step_potential_has_the_stress_and_tangent_of_finite_differences(
    name: str, near_identity: bool, record
) -> None:
    law = Viscoelastic(BASES[name], (0.3, 0.5), (0.5, 4.0))
    step = law.incremental(_history(law), 0.4)
    assert np.abs(step.history).max() > 0.01  # a non-trivial history stress (mu = 0.34)
    F = _gradients(0.05, seed=3) if near_identity else _moderate_stretch(seed=4)
    P, A = step.stress(F), step.tangent(F)
    stress_error = _relative(P, _fd_stress(step, F))
    tangent_error = _relative(A, _fd_tangent(step, F))
    where = "near F = I" if near_identity else "moderate stretch"
    record(f"viscoelastic step potential ({name}, {where}): stress vs FD",
           stress_error, "central differences", "1e-6", "FD step 1e-6")  # fmt: skip
    record(f"viscoelastic step potential ({name}, {where}): tangent vs FD",
           tangent_error, "central differences", "1e-6", "FD step 1e-6")  # fmt: skip
    assert stress_error < 1e-6
    assert tangent_error < 1e-6
    # Symmetric: the Hessian of a potential.
    assert np.abs(A - np.transpose(A, (0, 3, 4, 1, 2))).max() < 1e-12 * np.abs(A).max()


def _recurrence_stress(law: Viscoelastic, F: np.ndarray, state_next: np.ndarray) -> np.ndarray:
    """S_{n+1} = S_0 - sum g_i S_iso + J^(-2/3) DEV[sum_i h_i^{n+1}] (the module's Notes),
    written out independently of ViscoelasticStep, as a first Piola-Kirchhoff stress."""
    base = law.base
    J = det3(F)
    F_inv, _ = inv3(F)
    C = np.einsum("...kI,...kJ->...IJ", F, F)
    C_inv = np.einsum("...Ik,...Jk->...IJ", F_inv, F_inv)

    def dev(X: np.ndarray) -> np.ndarray:
        return X - np.einsum("...IJ,...IJ->...", X, C)[..., None, None] / 3.0 * C_inv

    S_bar = fictitious_stress(base, F)
    S_iso = J[..., None, None] ** (-2 / 3) * dev(S_bar)
    S_0 = np.matmul(F_inv, base.stress(F))
    n = len(law.fractions)
    h = state_next.reshape(*state_next.shape[:-1], n + 1, 3, 3)[..., :n, :, :].sum(axis=-3)
    S = S_0 - sum(law.fractions) * S_iso + J[..., None, None] ** (-2 / 3) * dev(h)
    return np.matmul(F, S)


@pytest.mark.parametrize("name", list(BASES))
def test_updated_state_follows_the_recurrence_the_step_potential_is_built_on(name) -> None:
    law = Viscoelastic(BASES[name], (0.3, 0.5), (0.5, 4.0))
    state = _history(law)
    F = _moderate_stretch(seed=5)
    for dt in (0.05, 0.4, 3.0):
        step_stress = law.incremental(state, dt).stress(F)
        expected = _recurrence_stress(law, F, law.updated_state(F, state, dt))
        assert _relative(step_stress, expected) < 1e-12


@pytest.mark.parametrize("name", list(BASES))
def test_the_limits_of_the_step_duration(name) -> None:
    base = BASES[name]
    law = Viscoelastic(base, (0.3, 0.5), (0.5, 4.0))
    F = _moderate_stretch(seed=6)
    fresh = law.initial_state((len(F),))
    # dt -> 0 from the relaxed state: the instantaneous law, the base.
    assert _relative(law.incremental(fresh, 0.0).stress(F), base.stress(F)) < 1e-14
    assert _relative(law.incremental(fresh, 1e-14).stress(F), base.stress(F)) < 1e-12
    # dt = inf, whatever the history: the relaxed law W_0 - (g_1 + g_2) W_0(F_bar).
    relaxed = law.incremental(_history(law), np.inf)
    assert np.all(relaxed.history == 0.0) and relaxed.weight == pytest.approx(-0.8, abs=1e-15)
    assert _relative(relaxed.stress(F), law.relaxed.stress(F)) < 1e-14
    F_bar = F / np.cbrt(det3(F))[:, None, None]
    expected = base.energy(F) - 0.8 * base.energy(F_bar)
    assert np.allclose(law.relaxed.energy(F), expected, rtol=1e-13, atol=0.0)


def test_relaxed_small_strain_moduli_keep_the_bulk_modulus() -> None:
    """Shear g_inf mu and bulk K at small strain: the volume does not relax."""
    base = NeoHooke.from_youngs(1.0, NU)
    law = Viscoelastic(base, (0.6,), (1.0,))
    mu, K = base.mu, base.lmbda + 2 * base.mu / 3
    eps = 1e-7
    shear = law.relaxed.stress(np.eye(3) + np.array([[0, eps, 0], [eps, 0, 0], [0, 0, 0]]))
    assert shear[0, 1] / (2 * eps) == pytest.approx(0.4 * mu, rel=1e-6)
    bulk = law.relaxed.stress((1 + eps) * np.eye(3))
    assert bulk[0, 0] / (3 * eps) == pytest.approx(K, rel=1e-6)


@pytest.mark.parametrize("name", list(BASES))
def test_zero_fractions_are_the_elastic_law(name) -> None:
    base = BASES[name]
    law = Viscoelastic(base, (0.0, 0.0), (0.5, 2.0))
    F = _moderate_stretch(seed=9)
    state = law.updated_state(F, law.initial_state((len(F),)), 0.3)
    step = law.incremental(state, 0.2)
    assert np.array_equal(step.stress(F), base.stress(F))
    assert _relative(step.tangent(F), base.tangent(F)) < 1e-15
    assert np.array_equal(step.energy(F), base.energy(F))


def test_the_law_follows_both_protocols_and_scales() -> None:
    law = Viscoelastic(BASES["neo_hooke"], (0.5,), (1.0,))
    assert isinstance(law, StatefulLaw) and isinstance(law, Hyperelastic)
    assert isinstance(law.incremental(law.initial_state((2, 3)), 0.1), Hyperelastic)
    assert law.initial_state((2, 3)).shape == (2, 3, 18)
    F = _moderate_stretch(2)
    doubled = law.scaled(2.0)
    assert _relative(doubled.stress(F), 2.0 * law.stress(F)) < 1e-14
    state = law.updated_state(F, law.initial_state((2,)), 0.5)
    step, step2 = law.incremental(state, 0.5), doubled.incremental(2.0 * state, 0.5)
    assert _relative(step2.stress(F), 2.0 * step.stress(F)) < 1e-14
    assert _relative(step.scaled(2.0).stress(F), step2.stress(F)) < 1e-14
    assert np.all(step.energy(-F) == np.inf)  # J < 0


@pytest.mark.parametrize(
    ("fractions", "times", "message"),
    [
        ((0.5,), (), "1 Prony fractions"),
        ((0.6, 0.5), (1.0, 2.0), "sum < 1"),
        ((-0.1,), (1.0,), r"each must be in \[0, 1\)"),
        ((0.5,), (0.0,), "must all be > 0"),
        ((0.5,), (np.nan,), "must be finite"),
    ],
)
def test_bad_series_are_refused(fractions, times, message) -> None:
    with pytest.raises(ValueError, match=message):
        Viscoelastic(BASES["neo_hooke"], fractions, times)


def test_the_configuration_builds_the_law() -> None:
    elastic = Config()
    assert elastic.cell.prony_fractions == () and elastic.gel.prony_times == ()
    assert not isinstance(law_from_settings(1.0, elastic.cell), StatefulLaw)
    config = Config().with_updates({
        "cell.material": "ogden", "cell.ogden_alpha": [5.0],
        "cell.prony_fractions": [0.3, 0.2], "cell.prony_times": [0.1, 10],
        "gel.prony_fractions": 0.4, "gel.prony_times": 2.0,
    })  # fmt: skip
    cell = law_from_settings(0.5, config.cell)
    assert isinstance(cell, Viscoelastic) and isinstance(cell.base, Ogden)
    assert cell.fractions == (0.3, 0.2) and cell.times == (0.1, 10.0)
    assert cell.base == law_from_settings(0.5, Config().with_updates({
        "cell.material": "ogden", "cell.ogden_alpha": [5.0]}).cell)  # fmt: skip
    gel = law_from_settings(1.0, config.gel)
    assert isinstance(gel, Viscoelastic) and gel.fractions == (0.4,)
    assert Config.from_dict(config.to_dict()) == config
    # The default digest is unchanged by the new keys at their defaults.
    assert Config().digest() == "96275f7f5926e7d2"
    assert config.digest() != Config().digest()


@pytest.mark.parametrize(
    ("updates", "message"),
    [
        ({"cell.prony_fractions": [0.5]}, "has 1 entries but cell.prony_times has 0"),
        ({"cell.prony_fractions": [0.7, 0.4], "cell.prony_times": [1, 2]}, "sum < 1"),
        ({"gel.prony_fractions": [1.0], "gel.prony_times": [1]}, r"in \(0, 1\)"),
        ({"cell.prony_fractions": [0.5], "cell.prony_times": [0]}, r"in \(0, 1e\+12\]"),
        ({"cell.prony_fractions": ["a"]}, "must be a list of numbers"),
        (
            {"cell.prony_fractions": [0.5], "cell.prony_times": [1], "cell.formulation": "mixed"},
            "needs cell.formulation = 'displacement'",
        ),
        (
            {"gel.prony_fractions": [0.5], "gel.prony_times": [1], "load.mode": "pressure"},
            "with load.mode = 'pressure'",
        ),
    ],
)
def test_bad_prony_keys_give_one_line_errors(updates, message) -> None:
    with pytest.raises(ConfigError, match=message) as info:
        Config().with_updates(updates)
    assert "\n" not in str(info.value)


def test_the_cli_refuses_a_viscoelastic_pressure_load(capsys) -> None:
    from confiner.cli import main

    code = main(["simulate", "--set", "cell.prony_fractions=[0.5]", "--set",
                 "cell.prony_times=[1.0]", "--set", "load.mode=pressure", "--json"])  # fmt: skip
    assert code == 2
    err = capsys.readouterr().err
    assert "load.mode = 'pressure'" in err and "Traceback" not in err


def test_a_step_from_the_api_is_a_hyperelastic_law() -> None:
    step = ViscoelasticStep(BASES["neo_hooke"], -0.2, 0.01 * np.eye(3))
    F = _gradients(0.1)
    assert _relative(step.stress(F), _fd_stress(step, F)) < 1e-6


@pytest.mark.parametrize("name", list(BASES))
def test_the_tangent_on_the_active_components_is_the_full_tangent(name) -> None:
    """What a 2D body asks for (axisymmetric: rr, rz, zr, zz, hoop; plane strain
    without the hoop) equals the full tangent there; a 3D F falls back to it."""
    from confiner.fem import Axisymmetric, PlaneStrain

    law = Viscoelastic(BASES[name], (0.3, 0.5), (0.5, 4.0))
    step = law.incremental(_history(law), 0.4)
    for kinematics in (Axisymmetric(), PlaneStrain()):
        rows, cols = kinematics.components[:, 0], kinematics.components[:, 1]
        rng = np.random.default_rng(11)
        F = np.zeros((6, 3, 3))  # an in-plane block and the out-of-plane stretch
        for n, angle in enumerate(rng.uniform(0.0, 2.0 * np.pi, size=6)):
            c, s = np.cos(angle), np.sin(angle)
            F[n, :2, :2] = np.array([[c, -s], [s, c]]) @ np.array([[1.3, 0.2], [0.0, 0.8]])
        F[:, 2, 2] = 1.1 if kinematics.hoop else 1.0
        full = step.tangent(F)[:, rows[:, None], cols[:, None], rows[None, :], cols[None, :]]
        assert _relative(step.tangent_components(F, rows, cols), full) < 1e-13
    F3 = _moderate_stretch(seed=12)
    full = step.tangent(F3)[:, rows[:, None], cols[:, None], rows[None, :], cols[None, :]]
    assert np.array_equal(step.tangent_components(F3, rows, cols), full)
