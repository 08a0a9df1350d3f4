"""Homogeneous deformations reproduced exactly on distorted meshes (verification.md 1, 5.1).

Every case solves the full nonlinear FE problem; the exact field lies in the
quad9 space, so the error is round-off: tolerance 1e-8 (verification.md 5.1).
"""

import numpy as np
import pytest

from confiner.fem import Axisymmetric, PlaneStrain
from confiner.mesh._transition import quads_to_quad9, transition_gel_corners

from ._patch import distorted_block, solve_patch

TOL = 1e-8


def _boundary(points: np.ndarray) -> np.ndarray:
    x, y = points[:, 0], points[:, 1]
    return (
        (np.abs(x) < 1e-12)
        | (np.abs(x - 1) < 1e-12)
        | (np.abs(y) < 1e-12)
        | (np.abs(y - 1) < 1e-12)
    )


def _uniaxial_stress(points, cells, kin, nu, s, a, height):
    """Solve uniaxial stress of [0, w] x [0, height]: u_z on top and bottom and u_r on the
    axis prescribed, the side free. Returns u, the body and the max error against
    u = ((a - 1) r, (s - 1) z)."""
    x, y = points[:, 0], points[:, 1]
    top, bottom, axis = np.abs(y - height) < 1e-12, np.abs(y) < 1e-12, np.abs(x) < 1e-12
    prescribed = np.zeros(2 * len(points), dtype=bool)
    prescribed[0::2] = axis
    prescribed[1::2] = top | bottom
    values = np.zeros(2 * len(points))
    values[1::2] = np.where(top, height * (s - 1.0), 0.0)
    u, body = solve_patch(points, cells, kin, nu, prescribed, values)
    exact = np.column_stack([(a - 1.0) * x, (s - 1.0) * y]).ravel()
    return u, body, np.abs(u - exact).max()


@pytest.mark.parametrize("kin", [Axisymmetric(), PlaneStrain()])
@pytest.mark.parametrize(("nu", "s", "szz"), [(0.3, 0.8, -0.33399775), (0.49, 0.5, -23.29812876)])
def test_uniaxial_strain_confined_gel(kin, nu: float, s: float, szz: float, record) -> None:
    """The seed's 1D confined gel (section 2.3.1): u_z = -d z / H is the solution."""
    points, cells = distorted_block()
    exact = np.zeros_like(points)
    exact[:, 1] = (s - 1.0) * points[:, 1]
    bnd = _boundary(points)
    prescribed = np.zeros(2 * len(points), dtype=bool)
    prescribed[0::2] = bnd
    prescribed[1::2] = bnd
    u, body = solve_patch(points, cells, kin, nu, prescribed, exact.ravel())
    err = np.abs(u - exact.ravel()).max()
    sigma = body.material.cauchy_stress(body.deformation_gradient(u))
    err_s = np.abs(sigma[..., 1, 1] - szz).max()
    record(
        f"patch, uniaxial strain (seed 2.3.1 confined gel), {kin.name}, nu {nu}, s {s}",
        f"u {err:.1e}, sigma_zz {err_s:.1e}",
        "u_z = (s - 1) z; sigma_zz of verification.md 1(a)",
        "u 1e-8, sigma 1e-7",
        "round-off; table values carry 8 decimals",
    )
    assert err < TOL
    assert err_s < TOL * 10  # values given to 8 decimals


@pytest.mark.parametrize(
    ("kin", "nu", "s", "a", "pzz"),
    [
        (Axisymmetric(), 0.49, 0.7, 1.1901599026, -0.4441421830),
        (Axisymmetric(), 0.3, 0.5, 1.2107673905, -0.9353520569),
        (PlaneStrain(), 0.49, 0.7, 1.4007920601, -0.70576146),
        (PlaneStrain(), 0.3, 0.7, 1.1507960463, -0.45842392),
    ],
)
def test_uniaxial_stress_with_free_lateral_surface(kin, nu, s, a, pzz, record) -> None:
    """Only u_z on top/bottom and the symmetry axis are prescribed; the side is traction-free."""
    points, cells = distorted_block(seed=1)
    u, body, err = _uniaxial_stress(points, cells, kin, nu, s, a, height=1.0)
    P = body.material.stress(body.deformation_gradient(u))
    err_p = np.abs(P[..., 1, 1] - pzz).max()
    record(
        f"patch, uniaxial stress, free side, {kin.name}, nu {nu}, s {s}",
        f"u {err:.1e}, P_zz {err_p:.1e}",
        "lateral stretch a and P_zz of verification.md 1(b)",
        "u 1e-8, P 1e-7",
        "round-off; table values carry 10 digits",
    )
    if nu == 0.49 and s == 0.7 and kin.name == "axisymmetric":
        # True 3D uniaxial stress (plane strain constrains the third direction: J = 0.981).
        J = float(body.volume(u) / body.reference_volume())
        record(
            "near-incompressibility: nu 0.49 body at 30 % uniaxial compression",
            f"V/V0 {J:.5f}",
            "volume loss < 1 % (verification.md 5.9)",
            "1 %",
            "the material's own bulk modulus, lambda/mu = 49",
        )
        assert 0.99 < J < 1.0
    assert err < 1e-8  # table values carry 10 digits
    assert err_p < 1e-7
    assert np.abs(P[..., 0, 0]).max() < 1e-9


def test_simple_shear_plane_strain(record) -> None:
    points, cells = distorted_block(seed=2)
    gamma = 0.4
    exact = np.column_stack([gamma * points[:, 1], np.zeros(len(points))]).ravel()
    bnd = _boundary(points)
    prescribed = np.repeat(bnd, 2)
    u, body = solve_patch(points, cells, PlaneStrain(), 0.49, prescribed, exact)
    assert np.abs(u - exact).max() < TOL
    sigma = body.material.cauchy_stress(body.deformation_gradient(u))
    mu = body.material.mu
    record(
        "patch, simple shear gamma 0.4, plane strain",
        f"u {np.abs(u - exact).max():.1e}, "
        f"sigma_xy {np.abs(sigma[..., 0, 1] - mu * gamma).max():.1e}",
        "sigma_xy = mu gamma, sigma_xx = mu gamma^2, sigma_yy = 0",
        "1e-8",
        "round-off",
    )
    assert np.abs(sigma[..., 0, 1] - mu * gamma).max() < TOL
    assert np.abs(sigma[..., 0, 0] - mu * gamma**2).max() < TOL
    assert np.abs(sigma[..., 1, 1]).max() < TOL


@pytest.mark.parametrize(
    ("kin", "nu", "s", "a", "pzz"),
    [
        (Axisymmetric(), 0.49, 0.7, 1.1901599026, -0.4441421830),
        (PlaneStrain(), 0.49, 0.7, 1.4007920601, -0.70576146),
    ],
)
def test_uniaxial_stress_on_the_gels_transition_templates(kin, nu, s, a, pzz, record) -> None:
    """The gel's 3:1 transition elements (trapezoids, three fine edges on one coarse)
    reproduce a homogeneous deformation: the layout passes the patch test."""
    corners = transition_gel_corners(1.5, 1.5, 0.1, 0.3, 0.3, 0.9, 1.35)
    points, cells = quads_to_quad9(corners)
    sides = corners - np.roll(corners, -1, axis=1)
    axis_aligned = np.all(np.min(np.abs(sides), axis=-1) < 1e-12, axis=1)
    assert np.count_nonzero(~axis_aligned) == 2 * 3  # Q1, Q3, Q4 of the ring's 2 templates
    u, body, err = _uniaxial_stress(points, cells, kin, nu, s, a, height=1.5)
    err_p = np.abs(body.material.stress(body.deformation_gradient(u))[..., 1, 1] - pzz).max()
    record(
        f"patch, uniaxial stress on the gel's transition layout, {kin.name}, nu {nu}",
        f"u {err:.1e}, P_zz {err_p:.1e}",
        "lateral stretch a and P_zz of verification.md 1(b)",
        "u 1e-8, P 1e-7",
        "round-off; table values carry 10 digits",
    )
    assert err < 1e-8
    assert err_p < 1e-7
