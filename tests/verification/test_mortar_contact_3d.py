"""The 3D gel-cell contact (weighted gaps on master quad9 faces): derivatives and closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.contact._curve import N_CONTROL
from confiner.contact._grid_surface import grid_surface
from confiner.contact._mortar3d import (
    FaceSurface,
    MortarContact3D,
    mortar_surface_3d,
    point_face_gap,
    project_on_faces,
)
from confiner.fem._quad9 import NODE_XI
from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d


def _curved_face(rng: np.random.Generator) -> np.ndarray:
    X = np.zeros((9, 3))
    X[:, :2] = NODE_XI * 0.3 + 0.02 * rng.standard_normal((9, 2))
    X[:, 2] = -0.1 * (X[:, 0] ** 2 + X[:, 1] ** 2) + 0.02 * rng.standard_normal(9)
    return X


def _gap(w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    xi, g = project_on_faces(w[None, :3], w[3:].reshape(1, 9, 3))
    return xi, g


@pytest.mark.parametrize("height", [0.07, 0.01, -0.02])
def test_point_face_gap_derivatives_match_finite_differences(height: float) -> None:
    """grad and Hessian of the signed point-face gap against central differences of the
    projected gap (points outside, near and inside a distorted curved face)."""
    rng = np.random.default_rng(round(100 * height) + 7)
    X = _curved_face(rng)
    p = np.array([0.05, -0.08, height]) + 0.01 * rng.standard_normal(3)
    w = np.concatenate([p, X.ravel()])
    xi, g = _gap(w)
    assert np.all(np.abs(xi) < 1.0)
    g0, grad, hess = point_face_gap(w[None, :3], w[3:].reshape(1, 9, 3), xi)
    assert g0[0] == pytest.approx(g[0], abs=1e-15)
    h = 1e-6
    num_grad = np.zeros(30)
    num_hess = np.zeros((30, 30))
    for i in range(30):
        e = np.zeros(30)
        e[i] = h
        (xp, gp), (xm, gm) = _gap(w + e), _gap(w - e)
        num_grad[i] = (gp[0] - gm[0]) / (2 * h)
        _, grp, _ = point_face_gap((w + e)[None, :3], (w + e)[3:].reshape(1, 9, 3), xp)
        _, grm, _ = point_face_gap((w - e)[None, :3], (w - e)[3:].reshape(1, 9, 3), xm)
        num_hess[i] = (grp[0] - grm[0]) / (2 * h)
    assert np.abs(num_grad - grad[0]).max() <= 1e-8 * np.abs(grad).max()
    assert np.abs(num_hess - hess[0]).max() <= 1e-7 * np.abs(hess).max()
    assert np.abs(hess[0] - hess[0].T).max() <= 1e-14 * np.abs(hess).max()


def test_flat_surfaces_weighted_gap_is_the_offset() -> None:
    """A flat slave grid at a distance d above a flat master grid: every weighted gap is d,
    and the weights add up to the slave's area (linear fields are reproduced exactly)."""

    def grid(n: int, z: float, shift: float) -> tuple[np.ndarray, np.ndarray]:
        s = np.linspace(0.0, 1.0, 2 * n + 1) + shift
        gx, gy = np.meshgrid(s, s, indexing="ij")
        pts = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, z)])
        idx = np.arange(gx.size).reshape(gx.shape)
        faces = []
        for i in range(n):
            for j in range(n):
                b = idx[2 * i : 2 * i + 3, 2 * j : 2 * j + 3]
                faces.append(
                    [
                        b[0, 0],
                        b[2, 0],
                        b[2, 2],
                        b[0, 2],
                        b[1, 0],
                        b[2, 1],
                        b[1, 2],
                        b[0, 1],
                        b[1, 1],
                    ]
                )
        return pts, np.array(faces)

    master_pts, master = grid(4, 0.0, -0.2)
    slave_pts, slave = grid(3, 0.013, 0.1)
    points = np.concatenate([master_pts, slave_pts])
    slave = slave + len(master_pts)
    surface = mortar_surface_3d(points, slave)
    assert surface.weight.sum() == pytest.approx(1.0, rel=1e-13)
    pair = MortarContact3D("flat", surface, FaceSurface(master), np.ones(len(surface)), near=0.5)
    assert np.abs(pair.weighted_gaps(points) - 0.013).max() < 1e-14


def _pressed_scene() -> tuple[MortarContact3D, np.ndarray]:
    mesh = build_confiner_mesh_3d(
        MeshSpec3D(cell_core=1, cell_shell=1, gel_size=0.25, gel_near_radius=0.75),
        gel_height=1.0,
        gel_half_width=1.0,
    )
    surface = mortar_surface_3d(mesh.points, mesh.faces["gel_bottom"])
    pair = MortarContact3D(
        "gel-cell",
        surface,
        FaceSurface(mesh.faces["cell_surface"]),
        np.full(len(surface), 50.0),
        near=0.25,
    )
    x = mesh.points.copy()
    gel = np.arange(len(x)) >= mesh.regions["gel"].min()
    # The gel pressed down by 0.06 D0 and wrinkled a little; the cell's cap flattened a bit.
    rng = np.random.default_rng(3)
    x[gel, 2] -= 0.06 * np.exp(-(x[gel, 0] ** 2 + x[gel, 1] ** 2) / 0.5)
    x += 0.003 * rng.standard_normal(x.shape)
    pair.multiplier = 0.5 * rng.random(len(surface)) * (pair.weighted_gaps(x) < 0.05)
    return pair, x


def _global(blocks, n: int, hessian: bool) -> np.ndarray:
    out = np.zeros((n, n) if hessian else n)
    for block in blocks:
        dofs = block[0]
        if hessian:
            for d, h in zip(dofs, block[2], strict=True):
                np.add.at(out, (d[:, None], d[None, :]), h)
        else:
            for d, g in zip(dofs, block[1], strict=True):
                np.add.at(out, d, g)
    return out


def _check_pair_derivatives(pair: MortarContact3D, x: np.ndarray, n_sample: int) -> None:
    n = x.size
    contrib = pair.contribution(x)
    grad = _global(pair.force_blocks(x), n, hessian=False)
    assert np.allclose(grad, _global(contrib.blocks, n, hessian=False), atol=1e-14)
    hess = _global(contrib.blocks, n, hessian=True)
    active = np.flatnonzero(np.abs(grad) > 1e-6 * np.abs(grad).max())
    assert len(active) > n_sample
    sample = np.random.default_rng(0).choice(active, n_sample, replace=False)
    h = 1e-6
    for i in sample:
        e = np.zeros(n)
        e[i] = h
        xp, xm = x + e.reshape(x.shape), x - e.reshape(x.shape)
        num = (pair.energy(xp) - pair.energy(xm)) / (2 * h)
        assert num == pytest.approx(grad[i], rel=1e-6, abs=1e-9 * np.abs(grad).max())
        dg = (
            _global(pair.force_blocks(xp), n, False) - _global(pair.force_blocks(xm), n, False)
        ) / (2 * h)
        assert np.abs(dg - hess[i]).max() <= 1e-6 * np.abs(hess).max()


def test_contact_gradient_and_hessian_match_finite_differences() -> None:
    """The pair's energy gradient and tangent on a pressed cell-gel scene of the 3D mesh
    (the gel's bottom on the cell's C0 quad9 faces), against central differences."""
    pair, x = _pressed_scene()
    _check_pair_derivatives(pair, x, n_sample=30)


def _quarter_mesh():  # type: ignore[no-untyped-def]
    return build_confiner_mesh_3d(
        MeshSpec3D(cell_core=1, cell_shell=1, gel_size=0.25, gel_near_radius=0.75),
        gel_height=1.0,
        gel_half_width=1.0,
    )


def _wavy(x: np.ndarray, gel: np.ndarray) -> np.ndarray:
    """The gel bottom bent smoothly (symmetric about x = 0 and y = 0) and the cell squeezed."""
    out = x.copy()
    r2 = x[:, 0] ** 2 + x[:, 1] ** 2
    out[gel, 2] -= 0.06 * np.exp(-r2[gel] / 0.5) + 0.01 * np.cos(3 * x[gel, 0]) * np.cos(
        2 * x[gel, 1]
    )
    return out


MASTER_CURVES = pytest.mark.parametrize("consistent", [True, False], ids=["consistent", "quartic"])


@MASTER_CURVES
def test_grid_surface_is_c1_and_meets_the_symmetry_planes_at_right_angles(consistent) -> None:
    """On a bent gel bottom: position and both tangents agree across every shared face
    edge (C1), and the normal has no component across the symmetry planes there."""
    mesh = _quarter_mesh()
    gel = np.arange(mesh.n_points) >= mesh.regions["gel"].min()
    x = _wavy(mesh.points, gel)
    surf = grid_surface(mesh.points, mesh.faces["gel_bottom"], consistent=consistent)
    s = np.linspace(0.0, 1.0, 7)
    worst_c0 = worst_c1 = 0.0
    compared = 0
    faces = np.arange(len(surf))
    centre = x[surf.centres]
    for f in faces:
        for axis, param in ((0, 1), (1, 0)):  # x neighbour: v = 1 -> v = 0; y: u
            d = np.abs(centre[:, axis] - centre[f, axis])
            same = np.abs(centre[:, 1 - axis] - centre[f, 1 - axis]) < 1e-9
            ahead = (centre[:, axis] > centre[f, axis]) & same
            if not ahead.any():
                continue
            g = np.flatnonzero(ahead)[np.argmin(d[ahead])]
            uv_f = np.column_stack([s, s])
            uv_f[:, param] = 1.0
            uv_g = uv_f.copy()
            uv_g[:, param] = 0.0
            jf = surf.jets(np.full(7, f), uv_f)
            jg = surf.jets(np.full(7, g), uv_g)
            Pf, Pg = surf.controls(x, np.full(7, f)), surf.controls(x, np.full(7, g))
            pos_f = np.einsum("ka,kai->ki", jf[0], Pf)
            pos_g = np.einsum("ka,kai->ki", jg[0], Pg)
            t_f = np.einsum("kab,kai->kbi", jf[1], Pf)
            t_g = np.einsum("kab,kai->kbi", jg[1], Pg)
            worst_c0 = max(worst_c0, np.abs(pos_f - pos_g).max())
            # Equal face sizes across the uniform region: the tangents must agree.
            speed_f, speed_g = (np.linalg.norm(t[:, param], axis=1).mean() for t in (t_f, t_g))
            if abs(speed_f - speed_g) < 1e-9:
                worst_c1 = max(worst_c1, np.abs(t_f - t_g).max())
                compared += 1
    assert compared >= 8
    assert worst_c0 < 1e-14
    assert worst_c1 < 1e-13
    # At the symmetry planes the surface's normal lies in the plane.
    on_x = np.flatnonzero(np.abs(x[surf.centres, 0] - x[surf.centres, 0].min()) < 1e-12)
    uv = np.column_stack([np.full(len(on_x), 0.3), np.zeros(len(on_x))])
    _, dN, _, _ = surf.jets(on_x, uv)
    t = np.einsum("kab,kai->kbi", dN, surf.controls(x, on_x))
    normal = np.cross(t[:, 0], t[:, 1])
    assert np.abs(normal[:, 0]).max() < 1e-13 * np.abs(normal).max()
    assert np.all(normal[:, 2] < 0.0)  # outward from the gel: down


@pytest.mark.parametrize(
    ("consistent", "middle"),
    [(True, 2.0 / 3.0), (False, 8.0 / 15.0)],
    ids=["consistent", "quartic"],
)
def test_grid_surface_hands_a_uniform_load_on_as_a_quad9_face(consistent, middle) -> None:
    """Each interior face's 49 weights integrate over (u, v) to the tensor product of one
    line's: 1/6, 2/3, 1/6 on the face's own nodes and 0 on the neighbours' with the
    consistent corrections (a quad9 face's split of a uniform load); with the quartic's
    the mid nodes (the face's own, 0.6, and its neighbours', -1/30 each) take 8/15
    instead of 2/3, the 2D curve's 0.533."""
    mesh = _quarter_mesh()
    surf = grid_surface(mesh.points, mesh.faces["gel_bottom"], consistent=consistent)
    interior = np.flatnonzero((surf.has_prev.min(axis=1) > 0) & (surf.has_next.min(axis=1) > 0))
    assert len(interior) >= 4
    g, gw = np.polynomial.legendre.leggauss(6)  # the weights are of degree 6 per direction
    g, gw = 0.5 * (g + 1.0), 0.5 * gw
    uv = np.array([(a, b) for a in g for b in g])
    wq = np.outer(gw, gw).ravel()
    line = np.zeros(N_CONTROL)
    for f in interior:
        N = surf.jets(np.full(len(uv), f), uv, order=1)[0]
        integral = (wq @ N).reshape(N_CONTROL, N_CONTROL)
        u_line = integral.sum(axis=1)
        np.testing.assert_allclose(integral, np.outer(u_line, u_line), atol=1e-15)
        line = u_line
    assert line[[1, 3, 5]].sum() == pytest.approx(middle, abs=1e-14)
    if consistent:
        np.testing.assert_allclose(line, [0, 0, 1 / 6, 2 / 3, 1 / 6, 0, 0], atol=1e-15)


@MASTER_CURVES
def test_grid_master_contact_derivatives_match_finite_differences(consistent) -> None:
    """The model's pair (the cell's surface on the C1 gel surface, mirrored controls at
    the symmetry planes): energy gradient and tangent against central differences."""
    mesh = _quarter_mesh()
    gel = np.arange(mesh.n_points) >= mesh.regions["gel"].min()
    surface = mortar_surface_3d(mesh.points, mesh.faces["cell_surface"])
    master = grid_surface(mesh.points, mesh.faces["gel_bottom"], consistent=consistent)
    pair = MortarContact3D("gel-cell", surface, master, np.full(len(surface), 50.0), near=0.25)
    rng = np.random.default_rng(5)
    x = _wavy(mesh.points, gel) + 0.002 * rng.standard_normal(mesh.points.shape)
    x[~gel, 2] *= 1.0 - 0.04 * x[~gel, 2]
    pair.multiplier = 0.5 * rng.random(len(surface)) * (pair.weighted_gaps(x) < 0.05)
    _check_pair_derivatives(pair, x, n_sample=30)


def test_convexified_pair_is_the_sum_of_each_points_psd_projection() -> None:
    """The convexified tangent (each point's Hessian projected onto the PSD cone in the
    span of its rank-13 factor, then summed per shared stencil) equals the projection
    of each point's full Hessian, summed over the points; the exact tangent likewise
    equals the sum of the full Hessians, and the grouped blocks lose no point."""
    from confiner.fem._psd import project_psd

    mesh = _quarter_mesh()
    gel = np.arange(mesh.n_points) >= mesh.regions["gel"].min()
    surface = mortar_surface_3d(mesh.points, mesh.faces["cell_surface"])
    master = grid_surface(mesh.points, mesh.faces["gel_bottom"])
    pair = MortarContact3D("gel-cell", surface, master, np.full(len(surface), 50.0), near=0.25)
    rng = np.random.default_rng(5)
    x = _wavy(mesh.points, gel) + 0.002 * rng.standard_normal(mesh.points.shape)
    pair.multiplier = 20.0 * rng.random(len(surface))  # most points pushed
    n = x.size
    pg = pair._point_gaps(x, hessian=True)
    _, _, _, _, a = pair._point_terms(x)
    rows = pair._near_rows(pg, a)
    weight = a[np.flatnonzero(pg.slot >= 0)[rows]]
    full = weight[:, None, None] * pg.hess[rows]
    negative = np.count_nonzero(np.linalg.eigvalsh(full)[:, 0] < -1e-8 * np.abs(full).max())
    assert len(rows) >= 30 and negative >= 10
    dofs = (3 * pg.nodes[rows][:, :, None] + np.arange(3)).reshape(len(rows), -1)
    for convex, blocks in ((False, full), (True, project_psd(full))):
        want = _global([(dofs, weight[:, None] * pg.grad[rows], blocks)], n, hessian=True)
        point_block = pair.contribution(x, convex=convex).blocks[:1]
        assert len(point_block[0][0]) < len(rows)  # points that share a stencil are summed
        got = _global(point_block, n, hessian=True)
        assert np.abs(got - want).max() <= 1e-12 * np.abs(want).max()
