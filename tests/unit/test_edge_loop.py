"""The edge-loop set-up the edge integrals share (the enclosed volume, the surface
tension), and the PSD projection of their Hessian blocks."""

from __future__ import annotations

import numpy as np

from confiner.fem import Axisymmetric, PlaneStrain
from confiner.fem._edge_loop import EdgeLoop, affine_factor, edge_basis
from confiner.fem._global_term import TermHessian, psd_blocks

POINTS = np.array([[0, 0], [0.5, 0], [1, 0], [1, 0.5], [1, 1]], dtype=float)
EDGES = np.array([[0, 1, 2], [2, 3, 4]])


def test_the_basis_interpolates_its_nodes_and_sums_to_one() -> None:
    values, derivs = edge_basis(np.array([-1.0, 0.0, 1.0, 0.3]))
    np.testing.assert_allclose(values[:3], np.eye(3), atol=1e-15)  # Lagrange at the nodes
    np.testing.assert_allclose(values.sum(axis=1), 1.0, rtol=1e-15)
    np.testing.assert_allclose(derivs.sum(axis=1), 0.0, atol=1e-15)


def test_the_measure_factor_of_each_kinematics() -> None:
    np.testing.assert_allclose(affine_factor(Axisymmetric()), (0.0, 2 * np.pi), rtol=1e-15)
    assert affine_factor(PlaneStrain()) == (1.0, 0.0)


def test_positions_and_assembly_over_the_edges_dofs() -> None:
    loop = EdgeLoop(POINTS, EDGES, PlaneStrain(), order=3)
    assert loop.dofs.tolist() == [[0, 1, 2, 3, 4, 5], [4, 5, 6, 7, 8, 9]]
    u = np.arange(10, dtype=float)
    np.testing.assert_array_equal(
        loop.positions(u)[1], POINTS[[2, 3, 4]] + [[4, 5], [6, 7], [8, 9]]
    )
    total = loop.assemble(np.ones((2, 6)))
    assert total.tolist() == [1, 1, 1, 1, 2, 2, 1, 1, 1, 1]  # node 2 is on both edges


def test_psd_blocks_drop_the_negative_eigenvalues_only() -> None:
    rng = np.random.default_rng(0)
    Q = np.linalg.qr(rng.standard_normal((4, 4)))[0]
    block = Q @ np.diag([-2.0, -0.5, 1.0, 3.0]) @ Q.T
    out = psd_blocks(block[None])
    np.testing.assert_allclose(np.linalg.eigvalsh(out[0]), [0, 0, 1, 3], atol=1e-14)
    np.testing.assert_allclose(out[0], Q[:, 2:] @ np.diag([1.0, 3.0]) @ Q[:, 2:].T, atol=1e-14)
    hessian = TermHessian.of_blocks(np.zeros((1, 4), np.int64), out, 12)
    assert hessian.factors.shape == (12, 0) and hessian.weights.shape == (0,)
