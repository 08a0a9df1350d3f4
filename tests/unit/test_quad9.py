"""Quad9 shape functions."""

import numpy as np

from confiner.fem._quad9 import NODE_XI, gauss_legendre_2d, shape_functions


def test_kronecker_property_at_nodes() -> None:
    N, _ = shape_functions(NODE_XI)
    assert np.allclose(N, np.eye(9), atol=1e-14)


def test_partition_of_unity_and_derivatives() -> None:
    pts = np.random.default_rng(0).uniform(-1, 1, size=(20, 2))
    N, dN = shape_functions(pts)
    assert np.allclose(N.sum(axis=1), 1.0, atol=1e-14)
    assert np.allclose(dN.sum(axis=1), 0.0, atol=1e-13)
    # reproduces quadratic fields exactly: f = x^2 y
    f = NODE_XI[:, 0] ** 2 * NODE_XI[:, 1]
    assert np.allclose(N @ f, pts[:, 0] ** 2 * pts[:, 1], atol=1e-14)


def test_gauss_rule_integrates_degree_five() -> None:
    p, w = gauss_legendre_2d(3)
    assert np.isclose(w.sum(), 4.0)
    assert np.isclose(np.sum(w * p[:, 0] ** 4 * p[:, 1] ** 4), (2 / 5) ** 2)
