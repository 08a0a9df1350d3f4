"""The convexified element tangent: the material tangent projected at every Gauss point.

``SolidBody.element_stiffness(u, convex=True)`` integrates B^T A+ B with A+ the
nearest positive semi-definite matrix to the Gauss-point tangent
A = d2 psi / dF dF (in the active F components). The numpy path decomposes A
numerically; the compiled kernel uses the analytic twist mode of the neo-Hooke
tangent and falls back to a numerical decomposition at dilated points. Both
must give the same matrices, and those must be PSD, equal to the exact tangent
where A is already PSD, and the projected A must be the nearest PSD matrix.
"""

import numpy as np
import pytest

from confiner.fem import SolidBody
from confiner.fem._compiled import compiled_kernels_available
from confiner.fem._kinematics import Axisymmetric, PlaneStrain
from confiner.materials import NeoHooke
from tests.unit.test_compiled_kernels import _distorted_body

KINEMATICS = [Axisymmetric(), PlaneStrain()]


def _numpy_convex(body: SolidBody, u: np.ndarray) -> np.ndarray:
    kernels, body._compiled = body._compiled, None
    try:
        return body.element_stiffness(u, convex=True)
    finally:
        body._compiled = kernels


def _homogeneous(body: SolidBody, stretch_r: float, stretch_z: float, shear: float) -> np.ndarray:
    """u of x = (stretch_r R, stretch_z Z + shear R): homogeneous in-plane, hoop = stretch_r."""
    points = np.zeros((body.dofs.max() // 2 + 1, 2))
    points[body.cells.ravel()] = body.reference.reshape(-1, 2)
    u = np.zeros(2 * len(points))
    u[0::2] = (stretch_r - 1.0) * points[:, 0]
    u[1::2] = (stretch_z - 1.0) * points[:, 1] + shear * points[:, 0]
    return u


@pytest.mark.parametrize("kinematics", KINEMATICS, ids=lambda k: k.name)
def test_convex_tangent_is_psd_and_only_changes_where_needed(kinematics) -> None:
    body, u = _distorted_body(kinematics)
    K = body.element_stiffness(u)
    K_plus = body.element_stiffness(u, convex=True)
    scale = np.abs(K).max()
    assert np.linalg.eigvalsh(K).min() < -1e-3 * scale  # the state is one that needs it
    assert np.linalg.eigvalsh(K_plus).min() > -1e-13 * scale
    # Stress-free, and a slight equibiaxial stretch: A is PSD at every point (its
    # twist eigenvalue mu - m / (s1 s2) is 0, then positive), nothing changes. (Any
    # compression makes it negative: the rotation mode of a compressed point.)
    for v in (np.zeros_like(u), _homogeneous(body, 1.001, 1.001, 0.0)):
        K_v = body.element_stiffness(v)
        np.testing.assert_allclose(
            body.element_stiffness(v, convex=True), K_v, rtol=0, atol=1e-14 * np.abs(K_v).max()
        )


@pytest.mark.parametrize("kinematics", KINEMATICS, ids=lambda k: k.name)
def test_projected_material_tangent_is_the_nearest_psd_matrix(kinematics) -> None:
    """The numpy path's A+ keeps A's eigenvectors and clips its negative eigenvalues."""
    body, u = _distorted_body(kinematics)
    F = body.deformation_gradient(u)
    A = body._law.tangent_components(F, body._ci, body._cj)
    w, V = np.linalg.eigh(A)
    assert (w[..., 0] < 0).mean() > 0.2  # many indefinite Gauss points
    # Assemble B^T A+ B by hand from the decomposition; compare with the body's.
    A_plus = np.einsum("eqik,eqk,eqjk->eqij", V, np.maximum(w, 0.0), V)
    expected = np.einsum("eqci,eqcd,eqdj,eq->eij", body.B, A_plus, body.B, body.dV)
    np.testing.assert_allclose(
        _numpy_convex(body, u), expected, atol=1e-13 * np.abs(expected).max()
    )


@pytest.mark.skipif(not compiled_kernels_available(), reason="numba not installed")
@pytest.mark.parametrize("kinematics", KINEMATICS, ids=lambda k: k.name)
@pytest.mark.parametrize(
    "state",
    [
        "distorted",
        "compressed",  # twist mode negative: the analytic branch
        "dilated",  # ln J > mu / lambda: flip and stretch modes, the numerical branch
    ],
)
def test_compiled_convex_tangent_matches_numpy(kinematics, state: str) -> None:
    body, u = _distorted_body(kinematics)
    if state == "compressed":
        u = _homogeneous(body, 1.1, 0.7, 0.3)
    elif state == "dilated":
        u = _homogeneous(body, 1.3, 1.25, 0.2)
        F = body.deformation_gradient(u)
        law = body._law
        log_j = np.log(np.linalg.det(F))
        J2 = F[..., 0, 0] * F[..., 1, 1] - F[..., 0, 1] * F[..., 1, 0]
        flip = law.mu + (law.mu - law.lmbda * log_j) / J2
        assert flip.max() < 0.0  # every point takes the numerical branch
    K_compiled = body.element_stiffness(u, convex=True)
    K_numpy = _numpy_convex(body, u)
    scale = np.abs(K_numpy).max()
    np.testing.assert_allclose(K_compiled, K_numpy, atol=1e-13 * scale)
    assert not np.array_equal(K_compiled, body.element_stiffness(u))


def test_mixed_bodies_project_the_element_matrix() -> None:
    """The mixed volumetric term couples Gauss points: its element matrix is projected."""
    body, u = _distorted_body(Axisymmetric(), formulation="mixed")
    K = body.element_stiffness(u)
    K_plus = body.element_stiffness(u, convex=True)
    w, V = np.linalg.eigh(K)
    expected = (V * np.maximum(w, 0.0)[:, None, :]) @ np.swapaxes(V, 1, 2)
    np.testing.assert_allclose(K_plus, expected, atol=1e-12 * np.abs(K).max())


def test_material_twist_eigenvalue_formula() -> None:
    """mu - m / (s1 s2) with the twist mode T R / sqrt(2) is an eigenpair of A (plane)."""
    law = NeoHooke.from_youngs(1.0, 0.49)
    rng = np.random.default_rng(3)
    F = np.eye(3) + 0.3 * rng.standard_normal((3, 3))
    F[:2, 2] = F[2, :2] = 0.0
    F[2, 2] = 1.0
    F[:2, :2] *= np.sign(np.linalg.det(F[:2, :2]))
    rows, cols = np.array([0, 0, 1, 1]), np.array([0, 1, 0, 1])
    A = law.tangent_components(F, rows, cols)
    J2 = np.linalg.det(F[:2, :2])
    m = law.mu - law.lmbda * np.log(J2)
    a, b = F[0, 0] + F[1, 1], F[1, 0] - F[0, 1]
    c, s = a / np.hypot(a, b), b / np.hypot(a, b)
    twist = np.array([-s, -c, c, -s]) / np.sqrt(2.0)
    np.testing.assert_allclose(A @ twist, (law.mu - m / J2) * twist, atol=1e-12)
