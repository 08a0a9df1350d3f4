"""Mixed (projected-dilatation) formulation: exact derivatives, patch test, no locking."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem import Region, SolidBody, kinematics_from_name
from confiner.fem._mixed import MIXED_STABILIZATION
from confiner.materials import NeoHooke
from tests.verification._lame import inner_force
from tests.verification._patch import distorted_block


def _body(
    kinematics: str, nu: float = 0.499, stabilization: float = MIXED_STABILIZATION
) -> tuple[SolidBody, np.ndarray]:
    points, cells = distorted_block(n=2, seed=4)
    points = points + np.array([0.3, 0.0])  # off the axis
    body = SolidBody(Region(points, cells), kinematics_from_name(kinematics),
                     NeoHooke.from_youngs(1.0, nu), formulation="mixed",
                     mixed_stabilization=stabilization)  # fmt: skip
    rng = np.random.default_rng(7)
    u = 0.05 * rng.standard_normal(2 * len(points))  # a finite, non-homogeneous state
    return body, u


def _assembled(body: SolidBody, u: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    f = np.zeros(n)
    K = np.zeros((n, n))
    np.add.at(f, body.dofs, body.element_forces(u))
    k_el = body.element_stiffness(u)
    for e, d in enumerate(body.dofs):
        K[np.ix_(d, d)] += k_el[e]
    return f, K


@pytest.mark.parametrize("stabilization", [0.0, MIXED_STABILIZATION])
@pytest.mark.parametrize("kinematics", ["axisymmetric", "plane_strain"])
def test_forces_and_tangent_match_finite_differences(kinematics, stabilization, record):
    body, u = _body(kinematics, stabilization=stabilization)
    n = len(u)
    f, K = _assembled(body, u, n)
    h = 1e-6
    f_fd = np.array([(body.energy(u + h * e) - body.energy(u - h * e)) / (2 * h)
                     for e in np.eye(n)])  # fmt: skip
    K_fd = np.column_stack([(_assembled(body, u + h * e, n)[0] - _assembled(body, u - h * e, n)[0])
                            / (2 * h) for e in np.eye(n)])  # fmt: skip
    # Central differences: error ~h^2 |f'''| ~1e-10 relative to the entries' scale.
    err_f = np.max(np.abs(f - f_fd)) / np.max(np.abs(f))
    err_k = np.max(np.abs(K - K_fd)) / np.max(np.abs(K))
    record(f"mixed (Q9/P1, stabilisation {stabilization:g} mu) forces / tangent, {kinematics}, "
           "non-homogeneous state",
           f"{err_f:.1e} / {err_k:.1e}", "central FD of energy / forces", "1e-6 relative",
           "FD truncation")  # fmt: skip
    assert err_f < 1e-6
    assert err_k < 1e-6
    assert np.allclose(K, K.T, atol=1e-10 * np.max(np.abs(K)))


@pytest.mark.parametrize("kinematics", ["axisymmetric", "plane_strain"])
def test_homogeneous_state_equals_displacement_formulation(kinematics):
    """J is constant, so its projection is exact: both formulations coincide."""
    points, cells = distorted_block(n=2, seed=1)
    points = points + np.array([0.3, 0.0])
    F = np.array([[1.1, 0.05], [-0.02, 0.93]])
    u = (points @ F.T) - points
    if kinematics == "axisymmetric":
        u = np.column_stack([0.07 * points[:, 0], -0.04 * points[:, 1]])  # uniform stretches
    u = u.ravel()
    mat, kin = NeoHooke.from_youngs(1.0, 0.499), kinematics_from_name(kinematics)
    plain = SolidBody(Region(points, cells), kin, mat)
    for stabilization in (0.0, MIXED_STABILIZATION):
        mixed = SolidBody(Region(points, cells), kin, mat, formulation="mixed",
                          mixed_stabilization=stabilization)  # fmt: skip
        assert mixed.energy(u) == pytest.approx(plain.energy(u), rel=1e-12)
        np.testing.assert_allclose(mixed.element_forces(u), plain.element_forces(u), atol=1e-12)


def test_stabilised_split_keeps_the_lambda_of_nu_049_pointwise():
    """The default mixed element keeps 49 mu of lambda at the Gauss points, the rest on
    the projected dilatation; at nu <= 0.49 it is the displacement element."""
    mat = NeoHooke.from_youngs(1.0, 0.499)
    pointwise, projected = mat.split_volumetric(MIXED_STABILIZATION)
    assert pointwise.lmbda == pytest.approx(49.0 * mat.mu)
    assert pointwise.lmbda + projected.lmbda == pytest.approx(mat.lmbda)
    soft = NeoHooke.from_youngs(1.0, 0.45)
    assert soft.split_volumetric(MIXED_STABILIZATION)[1].lmbda == 0.0
    assert mat.split_volumetric()[0].lmbda == 0.0  # the pure Q9/P1 split
    with pytest.raises(ValueError, match="keep_pointwise"):
        mat.split_volumetric(-1.0)


@pytest.mark.parametrize("kinematics", ["plane_strain", "axisymmetric"])
def test_lame_no_locking_with_mixed_locking_without(kinematics, record):
    """Thick cylinder / sphere, 4 x 8 elements. Measured (rel. error of the reaction):
    displacement 1e-3 (ps) / 6e-3 (axi) at nu = 0.49, 1e-2 / 6e-2 at 0.499, x10 per
    digit of nu; the pure mixed element (no stabilisation) 3.6e-5 / 2.3e-4 for every nu
    (h^4 convergence)."""
    nus = (0.3, 0.49, 0.499, 0.4999)
    mixed = [inner_force(kinematics, nu, 4, "mixed", mixed_stabilization=0.0) - 1 for nu in nus]
    plain = [inner_force(kinematics, nu, 4) - 1 for nu in (0.49, 0.499, 0.4999)]
    shape = "thick cylinder" if kinematics == "plane_strain" else "thick sphere"
    record(f"Lame {shape} ({kinematics}), 4 x 8 quad9: relative error of the inner reaction",
           "displacement " + ", ".join(f"{e:.1e}" for e in plain) + " at nu 0.49/0.499/0.4999; "
           "mixed " + ", ".join(f"{e:.1e}" for e in mixed) + " at nu 0.3/0.49/0.499/0.4999",
           "closed form", "mixed < 3e-4 at any nu",
           "the displacement element locks like lambda/mu; mixed does not")  # fmt: skip
    assert max(abs(e) for e in mixed) < 3e-4
    assert np.ptp(mixed) < 0.2 * abs(mixed[0])  # independent of nu
    assert plain[2] > 50 * abs(mixed[3])  # the displacement element locks
    assert plain[1] / plain[0] == pytest.approx(10, rel=0.1)  # error ~ lambda / mu


@pytest.mark.parametrize("kinematics", ["plane_strain", "axisymmetric"])
def test_lame_stabilised_mixed_locks_no_more_than_at_nu_049(kinematics, record):
    """The default (stabilised) mixed element keeps the lambda of nu = 0.49 at every
    Gauss point: its error is the displacement element's at nu = 0.49 and stays there
    as nu -> 1/2, where the displacement element's grows x10 per digit."""
    nus = (0.49, 0.499, 0.4999, 0.49999)
    stab = [inner_force(kinematics, nu, 4, "mixed") - 1 for nu in nus]
    plain = [inner_force(kinematics, nu, 4) - 1 for nu in nus]
    shape = "thick cylinder" if kinematics == "plane_strain" else "thick sphere"
    record(f"Lame {shape} ({kinematics}), 4 x 8 quad9, stabilised mixed (49 mu pointwise)",
           "mixed " + ", ".join(f"{e:.1e}" for e in stab) + "; displacement "
           + ", ".join(f"{e:.1e}" for e in plain) + " at nu 0.49/0.499/0.4999/0.49999",
           "closed form; the displacement element at nu = 0.49",
           "<= 1.05 x the nu = 0.49 error at any nu",
           "the pointwise part is the nu = 0.49 lambda, the rest is projected")  # fmt: skip
    assert stab[0] == pytest.approx(plain[0], rel=1e-9)  # nu = 0.49: nothing is projected
    assert max(abs(e) for e in stab) <= 1.05 * abs(plain[0])
    assert abs(plain[3]) > 100 * abs(stab[3])
