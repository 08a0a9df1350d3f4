"""The enclosed volume (seed eq. 33) and the volume penalty (eq. 32): values against the
bodies' Gauss-point volumes, derivatives against central finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem import Axisymmetric, PlaneStrain, Region, SolidBody
from confiner.fem._enclosed_volume import EnclosedVolume, closed_boundary_edges
from confiner.fem._volume_penalty import VolumePenalty
from confiner.materials import NeoHooke
from confiner.mesh import MESH_PRESETS, build_confiner_mesh
from confiner.model._global_terms import _ordered_edges

KINEMATICS = [Axisymmetric(), PlaneStrain()]
SHAPES = ["attached_hemisphere", "suspended_sphere"]


def _mesh(shape: str):
    return build_confiner_mesh(
        MESH_PRESETS["coarse"], gel_height=4.0, gel_radius=3.0, cell_shape=shape
    )


def _deformed(mesh) -> np.ndarray:
    """A smooth, large deformation with the model's constraints: u_r = 0 on the axis,
    u_z = 0 on the glass base (z = 0) and the same u_z over the whole gel top."""
    r, z = mesh.points[:, 0], mesh.points[:, 1]
    u = np.zeros_like(mesh.points)
    cell = mesh.cell_nodes
    rc, zc = r[cell], z[cell]
    u[cell, 0] = rc * (0.25 + 0.2 * zc + 0.1 * np.sin(3.0 * zc))
    u[cell, 1] = zc * (-0.15 + 0.2 * rc**2 + 0.05 * np.cos(4.0 * rc))
    gel = mesh.gel_nodes
    rg, zg = r[gel], z[gel]
    z0, height = zg.min(), zg.max() - zg.min()
    s = (zg - z0) / height
    u[gel, 0] = rg * (0.05 + 0.1 * (1 - s) * np.exp(-rg))
    u[gel, 1] = -0.2 * s + 0.1 * np.sin(np.pi * s) * np.cos(rg)
    return u.ravel()


@pytest.mark.parametrize("kin", KINEMATICS, ids=lambda k: k.name)
@pytest.mark.parametrize("shape", SHAPES)
def test_boundary_volume_equals_gauss_volume_on_the_cell_mesh(kin, shape, record) -> None:
    """The free-surface integral (axis and base left out) is the body's volume, before and
    after a large deformation that keeps the axis at r = 0 and the base horizontal."""
    mesh = _mesh(shape)
    cell = SolidBody(Region(mesh.points, mesh.cell_cells), kin, NeoHooke.from_youngs(1.0, 0.3))
    gel = SolidBody(Region(mesh.points, mesh.gel_cells), kin, NeoHooke.from_youngs(1.0, 0.3))
    cell_v = EnclosedVolume(mesh.points, mesh.cell_surface_edges, kin)
    gel_edges = np.concatenate([mesh.gel_bottom_edges, _ordered_edges(mesh.gel_outer)])
    gel_v = EnclosedVolume(mesh.points, gel_edges, kin)
    u = _deformed(mesh)
    worst = 0.0
    for body, enclosed in ((cell, cell_v), (gel, gel_v)):
        for state in (np.zeros_like(u), u):
            reference = body.volume(state)
            worst = max(worst, abs(enclosed.volume(state) / reference - 1.0))
    assert abs(cell.volume(u) / cell.reference_volume() - 1.0) > 0.05  # really deformed
    record(
        f"enclosed volume = Gauss-point volume, {shape}, {kin.name} (cell and gel)",
        worst,
        "SolidBody.volume (3x3 Gauss, exact for quad9)",
        "1e-12 relative",
        "both rules exact for the polynomial integrands: round-off",
    )
    assert worst < 1e-12


@pytest.mark.parametrize("kin", KINEMATICS, ids=lambda k: k.name)
def test_closed_boundary_needs_no_condition(kin) -> None:
    """With the whole closed boundary, any displacement (axis and base moved) gives the
    body's volume."""
    mesh = _mesh("attached_hemisphere")
    body = SolidBody(Region(mesh.points, mesh.cell_cells), kin, NeoHooke.from_youngs(1.0, 0.3))
    enclosed = EnclosedVolume(mesh.points, closed_boundary_edges(mesh.cell_cells), kin)
    rng = np.random.default_rng(1)
    u = _deformed(mesh) + 0.01 * rng.standard_normal(2 * mesh.n_points)
    u.reshape(-1, 2)[:, 0] += 0.3  # the axis moves off r = 0
    assert enclosed.volume(u) == pytest.approx(body.volume(u), rel=1e-12)
    # the free surface alone no longer gives it: the condition matters
    surface = EnclosedVolume(mesh.points, mesh.cell_surface_edges, kin)
    assert abs(surface.volume(u) / body.volume(u) - 1.0) > 1e-3


def _surface_setup(kin, shape="attached_hemisphere"):
    mesh = _mesh(shape)
    enclosed = EnclosedVolume(mesh.points, mesh.cell_surface_edges, kin)
    dofs = np.unique(enclosed.dofs)
    return mesh, enclosed, dofs, _deformed(mesh)


def _dense_blocks(dofs: np.ndarray, block_dofs: np.ndarray, blocks: np.ndarray) -> np.ndarray:
    index = np.searchsorted(dofs, block_dofs)
    out = np.zeros((len(dofs), len(dofs)))
    np.add.at(out, (index[:, :, None], index[:, None, :]), blocks)
    return out


def _central(f, u: np.ndarray, dofs: np.ndarray, h: float) -> np.ndarray:
    out = []
    for d in dofs:
        up, um = u.copy(), u.copy()
        up[d] += h
        um[d] -= h
        out.append((f(up) - f(um)) / (2 * h))
    return np.array(out)


@pytest.mark.parametrize("kin", KINEMATICS, ids=lambda k: k.name)
@pytest.mark.parametrize("shape", SHAPES)
def test_volume_gradient_and_hessian_against_finite_differences(kin, shape, record) -> None:
    _, enclosed, dofs, u = _surface_setup(kin, shape)
    g = enclosed.gradient(u)
    g_fd = _central(enclosed.volume, u, dofs, 1e-6)
    H = _dense_blocks(dofs, enclosed.dofs, enclosed.edge_hessians(u))
    H_fd = _central(lambda v: enclosed.gradient(v)[dofs], u, dofs, 1e-6)
    err_g = np.abs(g[dofs] - g_fd).max() / np.abs(g).max()
    err_h = np.abs(H - H_fd).max() / np.abs(H).max()
    # off the surface DOFs the gradient is exactly zero
    assert np.count_nonzero(np.delete(g, dofs)) == 0
    record(
        f"dV/du and d2V/du2 vs central differences, {shape}, {kin.name}",
        f"{err_g:.1e}, {err_h:.1e}",
        "central differences, h = 1e-6",
        "1e-7 relative",
        "h^2 truncation plus round-off / h",
    )
    assert err_g < 1e-7
    assert err_h < 1e-7
    assert np.allclose(H, H.T, rtol=0, atol=1e-14 * np.abs(H).max())


@pytest.mark.parametrize("kin", KINEMATICS, ids=lambda k: k.name)
def test_penalty_derivatives_against_finite_differences(kin, record) -> None:
    _, enclosed, dofs, u = _surface_setup(kin)
    term = VolumePenalty(enclosed, penalty=37.0, modulus=0.3)
    assert term.energy(np.zeros_like(u)) == 0.0
    strain = term.volume_ratio(u) - 1.0
    assert term.energy(u) == pytest.approx(0.5 * 37.0 * 0.3 * term.reference_volume * strain**2)
    g_fd = _central(term.energy, u, dofs, 1e-6)
    hess = term.hessian(u)
    H = _dense_blocks(dofs, hess.dofs, hess.blocks)
    H += (hess.factors[dofs] * hess.weights) @ hess.factors[dofs].T
    H_fd = _central(lambda v: term.gradient(v)[dofs], u, dofs, 1e-6)
    err_g = np.abs(term.gradient(u)[dofs] - g_fd).max() / np.abs(g_fd).max()
    err_h = np.abs(H - H_fd).max() / np.abs(H).max()
    record(
        f"volume penalty gradient and Hessian (rank one + edge blocks) vs FD, {kin.name}",
        f"{err_g:.1e}, {err_h:.1e}",
        "central differences, h = 1e-6",
        "1e-6 relative",
        "h^2 truncation plus round-off / h",
    )
    assert err_g < 1e-6
    assert err_h < 1e-6
    assert hess.weights[0] == pytest.approx(37.0 * 0.3 / term.reference_volume, rel=1e-15)


@pytest.mark.parametrize("kin", KINEMATICS, ids=lambda k: k.name)
def test_convex_penalty_hessian_is_psd(kin) -> None:
    """The projected edge blocks plus the rank-one part: no negative eigenvalue, while
    the exact Hessian has some (V is not convex in the nodal positions)."""
    _, enclosed, dofs, u = _surface_setup(kin)
    term = VolumePenalty(enclosed, penalty=50.0, modulus=1.0)
    eigs = {}
    for convex in (False, True):
        hess = term.hessian(u, convex=convex)
        H = _dense_blocks(dofs, hess.dofs, hess.blocks)
        H += (hess.factors[dofs] * hess.weights) @ hess.factors[dofs].T
        eigs[convex] = np.linalg.eigvalsh(H)
    scale = np.abs(eigs[False]).max()
    assert eigs[False][0] < -1e-3 * scale
    assert eigs[True][0] > -1e-12 * scale


def test_penalty_refuses_bad_input() -> None:
    mesh = _mesh("attached_hemisphere")
    kin = Axisymmetric()
    enclosed = EnclosedVolume(mesh.points, mesh.cell_surface_edges, kin)
    with pytest.raises(ValueError, match="must be >= 0"):
        VolumePenalty(enclosed, -1.0, 1.0)
    reversed_edges = EnclosedVolume(mesh.points, mesh.cell_surface_edges[:, ::-1], kin)
    with pytest.raises(ValueError, match="body on their left"):
        VolumePenalty(reversed_edges, 1.0, 1.0)
