"""The hexahedron27 element, the 3D kinematics and a 3D body's element integrals."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem import ELEMENTS, HEX27, KINEMATICS, DofMap, Region, SolidBody, ThreeD, _solid3d
from confiner.fem._hex27 import mirror_permutation
from confiner.materials import MooneyRivlin, NeoHooke, Ogden
from confiner.mesh._hex_block import hex_block_cells

LAWS = {
    "neo_hooke": NeoHooke.from_youngs(1.0, 0.3),
    "mooney_rivlin": MooneyRivlin.from_youngs(1.0, 0.45, 0.5),
    "ogden_3_terms": Ogden.from_youngs(1.0, 0.45, (1.3, 5.0, -2.0), (0.4, 0.4, 0.2)),
}


def distorted_cube(
    n: int = 2, amplitude: float = 0.15, seed: int = 0
) -> tuple[np.ndarray, np.ndarray]:
    """Hex27 mesh of [0, 1]^3, n elements per side; every interior node (mid-nodes
    too) moved by up to ``amplitude`` times the element size."""
    s = np.linspace(0.0, 1.0, 2 * n + 1)
    grid = np.stack(np.meshgrid(s, s, s, indexing="ij"), axis=-1)
    rng = np.random.default_rng(seed)
    inner = grid[1:-1, 1:-1, 1:-1]
    inner += rng.uniform(-amplitude / n, amplitude / n, size=inner.shape)
    ids = np.arange(grid.shape[0] ** 3).reshape(grid.shape[:3])
    return grid.reshape(-1, 3), hex_block_cells(ids)


def test_hex27_partition_of_unity_interpolation_and_derivatives() -> None:
    xi = np.random.default_rng(1).uniform(-1, 1, size=(30, 3))
    N, dN = HEX27.shape_functions(xi)
    assert np.allclose(N.sum(axis=1), 1.0, atol=1e-14)
    assert np.allclose(dN.sum(axis=1), 0.0, atol=1e-13)
    # Kronecker property at the nodes.
    N_nodes, _ = HEX27.shape_functions(HEX27.node_coordinates)
    assert np.allclose(N_nodes, np.eye(27), atol=1e-14)
    # Reproduces the triquadratic x^2 y z^2 - y^2 z and its gradient.
    X = HEX27.node_coordinates
    f = X[:, 0] ** 2 * X[:, 1] * X[:, 2] ** 2 - X[:, 1] ** 2 * X[:, 2]
    x, y, z = xi.T
    assert np.allclose(N @ f, x**2 * y * z**2 - y**2 * z, atol=1e-13)
    grad = np.column_stack([2 * x * y * z**2, x**2 * z**2 - 2 * y * z, 2 * x**2 * y * z - y**2])
    assert np.allclose(np.einsum("nad,a->nd", dN, f), grad, atol=1e-12)
    h = 1e-6
    for d in range(3):
        step = np.zeros(3)
        step[d] = h
        fd = (HEX27.shape_functions(xi + step)[0] - HEX27.shape_functions(xi - step)[0]) / 2 / h
        assert np.allclose(fd, dN[:, :, d], atol=1e-8)
    assert ELEMENTS["hexahedron27"] is HEX27 and HEX27.dim == 3
    assert len(HEX27.sample_points(5)) == 125


def test_hex27_quadrature_integrates_quintic_polynomials() -> None:
    points, weights = HEX27.quadrature(3)
    assert weights.sum() == pytest.approx(8.0, rel=1e-14)
    x, y = points[:, 0], points[:, 1]
    # int x^4 y^2 z^0 over [-1, 1]^3 = (2/5)(2/3)(2)
    assert np.sum(weights * x**4 * y**2) == pytest.approx(8.0 / 15.0, rel=1e-13)


def test_hex27_faces_are_outward_quad9_facets() -> None:
    X = HEX27.node_coordinates
    outward = np.array([[-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], [0, 0, -1], [0, 0, 1]])
    _, dN = HEX27.facet_shape_functions(np.array([[0.2, -0.4]]))
    for face, normal in zip(HEX27.facets, outward, strict=True):
        x = X[face]
        assert np.allclose(x @ normal, 1.0)  # all nine nodes on that face
        assert np.allclose(x[-1], normal)  # the face centre last
        t = np.einsum("a,ai->i", dN[0, :, 0], x), np.einsum("a,ai->i", dN[0, :, 1], x)
        assert np.cross(*t) @ normal > 0
    for axis in range(3):
        perm = mirror_permutation(axis)
        flipped = X[perm].copy()
        flipped[:, axis] *= -1
        assert np.array_equal(flipped, X)


def test_region_and_dof_map_in_3d() -> None:
    points, cells = distorted_cube()
    region = Region(points, cells, HEX27, name="cube")
    assert region.dim == 3 and region.n_cells == 8
    assert np.sum(region.det * region.weights) == pytest.approx(1.0, rel=1e-12)
    grad = np.einsum("eqaI,eaj->eqjI", region.dNdX, region.reference)
    assert np.allclose(grad, np.eye(3), atol=1e-12)
    flipped = cells[:, mirror_permutation(0)]
    with pytest.raises(ValueError, match="non-positive reference Jacobian"):
        Region(points, flipped, HEX27)
    body = SolidBody(region, ThreeD(), NeoHooke.from_youngs(1.0, 0.3))
    assert np.array_equal(body.dofs, DofMap(len(points), 3).element_dofs(cells))
    assert not body.compiled  # the compiled kernels are quad9's
    mixed = SolidBody(region, ThreeD(), NeoHooke.from_youngs(1.0, 0.3), formulation="mixed")
    assert mixed.formulation == "mixed"  # Q27/P4-disc (tests/verification/test_mixed_3d.py)
    with pytest.raises(ValueError, match="cannot take"):
        SolidBody(region, KINEMATICS["axisymmetric"](), NeoHooke.from_youngs(1.0, 0.3))


@pytest.mark.parametrize("name", list(LAWS))
def test_3d_forces_and_tangent_against_finite_differences(name: str, record) -> None:
    """Forces = dE/du and tangent = d(forces)/du by central differences, on a distorted
    two-element patch at a finite random deformation (tolerance: FD truncation)."""
    points, cells = distorted_cube(n=2, seed=3)
    cells = cells[:2]
    body = SolidBody(Region(points, cells, HEX27), ThreeD(), LAWS[name])
    rng = np.random.default_rng(4)
    G = np.array([[0.2, 0.1, -0.05], [0.05, -0.15, 0.1], [-0.1, 0.04, 0.25]])
    u = (points @ G.T).ravel() + rng.uniform(-0.01, 0.01, size=3 * len(points))
    dofs = np.unique(body.dofs)
    assert body.min_jacobian(u) > 0.5
    f = body.element_forces(u)
    K = body.element_stiffness(u)
    h = 1e-6
    f_global = np.zeros_like(u)
    np.add.at(f_global, body.dofs, f)
    fd_f, fd_K = [], []
    for k in dofs[::3]:  # a third of the DOFs: enough, and fast
        e = np.zeros_like(u)
        e[k] = h
        fd_f.append((body.energy(u + e) - body.energy(u - e)) / (2 * h))
        df = body.element_forces(u + e) - body.element_forces(u - e)
        col = np.zeros_like(u)
        np.add.at(col, body.dofs, df / (2 * h))
        fd_K.append(col)
    K_global = np.zeros((len(u), len(u)))
    for e_dofs, Ke in zip(body.dofs, K, strict=True):
        K_global[np.ix_(e_dofs, e_dofs)] += Ke
    err_f = np.abs(np.array(fd_f) - f_global[dofs[::3]]).max() / np.abs(f_global).max()
    err_K = np.abs(np.array(fd_K).T - K_global[:, dofs[::3]]).max() / np.abs(K_global).max()
    record(f"3D hex27 body, {name}: forces and tangent vs central differences",
           f"forces {err_f:.1e}, tangent {err_K:.1e}", "dE/du, d2E/du2", "1e-7",
           "FD truncation at h = 1e-6")  # fmt: skip
    assert err_f < 1e-7 and err_K < 1e-7
    assert np.abs(K - np.swapaxes(K, 1, 2)).max() < 1e-12 * np.abs(K).max()


def test_3d_tangent_equals_the_dense_operator_form(monkeypatch: pytest.MonkeyPatch) -> None:
    """The dN/dX contraction (chunked) equals sum_q B^T A B with the dense ThreeD B."""
    points, cells = distorted_cube(n=2, seed=5)
    monkeypatch.setattr(_solid3d, "CHUNK", 3)  # 8 elements in three chunks, the last short
    region = Region(points, cells, HEX27)
    law = LAWS["mooney_rivlin"]
    body = SolidBody(region, ThreeD(), law)
    u = np.random.default_rng(6).uniform(-0.01, 0.01, size=3 * len(points))
    B = ThreeD().operator(region.N, region.dNdX, np.zeros(region.det.shape))
    F = body.deformation_gradient(u)
    Fc = np.einsum("eqcd,ed->eqc", B, u[body.dofs]).reshape(F.shape) + np.eye(3)
    assert np.abs(Fc - F).max() < 1e-14
    A = law.tangent(F).reshape(*F.shape[:2], 9, 9) * body.dV[:, :, None, None]
    B_flat = B.reshape(len(B), -1, B.shape[-1])
    K_dense = np.matmul(np.swapaxes(B_flat, 1, 2), np.matmul(A, B).reshape(B_flat.shape))
    K = body.element_stiffness(u)
    assert np.abs(K - K_dense).max() < 1e-12 * np.abs(K).max()
    P = law.stress(F).reshape(*F.shape[:2], 9) * body.dV[:, :, None]
    assert np.allclose(body.element_forces(u), np.einsum("eqcd,eqc->ed", B, P), atol=1e-14)
