"""3D contact with the glass plane: tributary areas, derivatives, a pressed block.

Cell-glass and gel-glass are the same set (:class:`PlaneContact3D`) on different
surfaces; the checks do not depend on which body the nodes belong to.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from confiner.contact import PlaneContact3D, face_points
from confiner.fem import HEX27, Region, SolidBody, ThreeD
from confiner.materials import NeoHooke
from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d
from confiner.mesh._hex_block import boundary_faces
from confiner.model import Problem
from confiner.solver import NewtonSettings, SteppingSettings, make_linear_solver, ramp

from ..unit.test_hex27 import distorted_cube


def test_tributary_areas_sum_to_the_surface_area() -> None:
    mesh = build_confiner_mesh_3d(
        MeshSpec3D(cell_core=2, cell_shell=2, gel_size=0.5), gel_height=1.0, gel_half_width=2.0
    )
    base = face_points(mesh.points, mesh.faces["cell_base"])
    gel = face_points(mesh.points, mesh.faces["gel_bottom"])
    assert base.weight.sum() == pytest.approx(np.pi * 0.25 / 4, rel=1e-3)  # quarter disc
    assert gel.weight.sum() == pytest.approx(4.0, rel=1e-12)  # the 2 x 2 bottom
    assert np.all(base.weight > 0) and np.all(gel.weight > 0)
    assert set(base.nodes) == set(mesh.boundaries["cell_base"])


def _random_contact() -> tuple[PlaneContact3D, np.ndarray]:
    points, cells = distorted_cube(n=2, seed=9)
    bottom = boundary_faces(cells, np.abs(points[:, 2]) < 1e-12)
    surface = face_points(points, bottom)
    rng = np.random.default_rng(10)
    contact = PlaneContact3D("cell-glass", surface, penalty=rng.uniform(50, 150, len(surface)))
    contact.multiplier = np.where(
        rng.random(len(surface)) < 0.5, rng.uniform(0, 0.02, len(surface)), 0
    )
    x = points + rng.uniform(-0.01, 0.01, size=points.shape)
    return contact, x


def test_plane_contact_derivatives_against_finite_differences(record) -> None:
    contact, x = _random_contact()
    g = contact.gaps(x)
    assert np.any(g < 0) and np.any(g > 0)  # some points penetrate, some are open
    part = contact.contribution(x)
    ((dofs, grad, hess),) = part.blocks
    assert part.energy == pytest.approx(contact.energy(x), rel=1e-14)
    ((fdofs, fgrad),) = contact.force_blocks(x)
    assert np.array_equal(dofs, fdofs) and np.array_equal(grad, fgrad)
    n = x.size
    G = np.bincount(dofs.ravel(), weights=grad.ravel(), minlength=n)
    H = np.zeros((n, n))
    for d, h in zip(dofs, hess, strict=True):
        H[np.ix_(d, d)] += h
    step = 1e-7
    fd_g, fd_h = np.zeros(n), np.zeros((n, n))
    for k in np.unique(contact.coupled_dofs()):
        e = np.zeros(n)
        e[k] = step
        xp, xm = x + e.reshape(x.shape), x - e.reshape(x.shape)
        fd_g[k] = (contact.energy(xp) - contact.energy(xm)) / (2 * step)
        gp = contact.force_blocks(xp)[0]
        gm = contact.force_blocks(xm)[0]
        fd_h[:, k] = (
            np.bincount(gp[0].ravel(), weights=gp[1].ravel(), minlength=n)
            - np.bincount(gm[0].ravel(), weights=gm[1].ravel(), minlength=n)
        ) / (2 * step)
    err_g = np.abs(fd_g - G).max() / np.abs(G).max()
    err_h = np.abs(fd_h - H).max() / np.abs(H).max()
    record("3D glass-plane contact: gradient and Hessian vs central differences",
           f"gradient {err_g:.1e}, Hessian {err_h:.1e}", "d Phi / dx, d2 Phi / dx2", "1e-6",
           "FD truncation, h = 1e-7; no point crosses its kink within h")  # fmt: skip
    assert err_g < 1e-6 and err_h < 1e-6


@pytest.mark.parametrize("s", [0.8])
def test_block_pressed_onto_the_glass_is_uniaxial_stress(s: float, record) -> None:
    """A distorted [0, 1]^3 block resting on the glass (frictionless: the contact is the
    only support in z at the bottom), symmetry planes x = 0 and y = 0, its top pressed
    to height s: the homogeneous uniaxial stress of the closed form, the gaps closed to
    the tolerance, and the contact force sum_a w_a lambda_a = -P_zz."""
    law = NeoHooke.from_youngs(1.0, 0.45)
    mu, lam = law.mu, law.lmbda
    a = brentq(lambda x: mu * (x * x - 1.0) + lam * np.log(x * x * s), 0.5, 2.0, xtol=1e-15)
    pzz = mu * (s - 1.0 / s) + lam * np.log(a * a * s) / s
    points, cells = distorted_cube(n=2, seed=11)
    x, y, z = points.T
    bottom = boundary_faces(cells, np.abs(z) < 1e-12)
    surface = face_points(points, bottom)
    contact = PlaneContact3D("cell-glass", surface, penalty=100.0 / surface.size)
    fixed = np.zeros((len(points), 3), dtype=bool)
    fixed[np.abs(x) < 1e-12, 0] = True
    fixed[np.abs(y) < 1e-12, 1] = True
    top = np.abs(z - 1.0) < 1e-12
    fixed[top, 2] = True
    pattern = np.zeros((len(points), 3))
    pattern[top, 2] = s - 1.0
    body = SolidBody(Region(points, cells, HEX27), ThreeD(), law)
    problem = Problem(
        points, [body], [contact], fixed.ravel(), pattern.ravel(), 3 * np.flatnonzero(top) + 2
    )
    result = ramp(
        problem,
        1.0,
        make_linear_solver("auto"),
        NewtonSettings(residual_rtol=1e-11),
        SteppingSettings(initial_step=0.5, max_step=1.0, gap_tolerance=1e-9),
    )
    assert result.converged, result.reason
    u = problem.displacement(result.q, 1.0)
    exact = np.column_stack([(a - 1.0) * x, (a - 1.0) * y, (s - 1.0) * z]).ravel()
    err = np.abs(u - exact).max()
    xc = problem.positions(u)
    force = float(np.sum(contact.pressure(xc) * surface.weight))
    record(f"3D block pressed onto the glass plane, s = {s}, neo-Hooke nu 0.45",
           f"u {err:.1e}, max gap {np.abs(contact.gaps(xc)).max():.1e}, "
           f"force {abs(force + pzz) / abs(pzz):.1e}",
           f"uniaxial stress: a = {a:.8f}, P_zz = {pzz:.8f}", "1e-7 (gap tolerance 1e-9)",
           "the contact closes the gaps to the Uzawa tolerance")  # fmt: skip
    assert np.abs(contact.gaps(xc)).max() < 1e-8
    assert err < 1e-7
    assert force == pytest.approx(-pzz, rel=1e-6)


def test_sliding_hemisphere_pressed_onto_the_glass(record) -> None:
    """The quarter hemisphere resting on the glass (a sliding base: contact only),
    pressed at its cap (z >= 0.45, u_z = -0.08 D0): the base stays on the glass to the
    gap tolerance, its rim slides outwards, and the glass carries the cap's load."""
    mesh = build_confiner_mesh_3d(
        MeshSpec3D(cell_core=2, cell_shell=1, gel_size=1.0), gel_height=1.0, gel_half_width=1.0
    )
    cells = mesh.regions["cell"]
    nodes, local = np.unique(cells, return_inverse=True)
    points, cells = mesh.points[nodes], local.reshape(cells.shape)
    x, y, z = points.T
    base = boundary_faces(cells, np.abs(z) < 1e-12)
    surface = face_points(points, base)
    contact = PlaneContact3D("cell-glass", surface, penalty=100.0 / surface.size)
    fixed = np.zeros((len(points), 3), dtype=bool)
    fixed[np.abs(x) < 1e-12, 0] = True
    fixed[np.abs(y) < 1e-12, 1] = True
    cap = z >= 0.45
    fixed[cap, 2] = True
    pattern = np.zeros((len(points), 3))
    pattern[cap, 2] = -0.08
    body = SolidBody(Region(points, cells, HEX27), ThreeD(), NeoHooke.from_youngs(1.0, 0.45))
    loaded = 3 * np.flatnonzero(cap) + 2
    problem = Problem(points, [body], [contact], fixed.ravel(), pattern.ravel(), loaded)
    result = ramp(
        problem,
        1.0,
        make_linear_solver("auto"),
        NewtonSettings(),
        SteppingSettings(initial_step=0.5, max_step=1.0, gap_tolerance=1e-9),
    )
    assert result.converged, result.reason
    u = problem.displacement(result.q, 1.0)
    xc = problem.positions(u)
    gaps = contact.gaps(xc)
    glass = float(np.sum(contact.pressure(xc) * surface.weight))
    f = np.zeros_like(u)
    np.add.at(f, body.dofs, body.element_forces(u))
    cap_load = -float(f[loaded].sum())
    rim = surface.nodes[np.abs(np.hypot(x, y)[surface.nodes] - 0.5) < 1e-9]
    slide = float(np.min(np.hypot(*xc[rim, :2].T)) - 0.5)
    record("3D sliding hemisphere pressed onto the glass (quarter, cap u_z = -0.08 D0)",
           f"max |gap| {np.abs(gaps).max():.1e}, glass/cap force {glass / cap_load - 1:.1e}, "
           f"rim slide {slide:.4f} D0", "gaps closed; glass carries the cap's load",
           "gap 1e-8, force 1e-6", "Uzawa to gap_tolerance 1e-9")  # fmt: skip
    assert np.abs(gaps).max() < 1e-8 and body.min_jacobian(u) > 0
    assert glass == pytest.approx(cap_load, rel=1e-6)
    assert slide > 0.005
