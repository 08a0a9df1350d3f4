"""Contact: exact gap derivatives (finite differences) and weighted-gap bookkeeping."""

import numpy as np
import pytest

from confiner.contact import mortar_surface, point_curve_gap, smooth_master_curve
from confiner.contact._curve import _edge_weights, point_curve_distance
from confiner.fem import Axisymmetric, PlaneStrain


def _arc_master(seed: int = 3):
    th = np.linspace(0, np.pi / 2, 9)
    V = 0.5 * np.column_stack([np.cos(th), np.sin(th)])
    V += np.random.default_rng(seed).normal(scale=0.01, size=V.shape)
    V[-1, 0] = 0.0
    edges = np.array([[0, 1, 2], [2, 3, 4], [4, 5, 6], [6, 7, 8]])
    return V, edges


def test_gap_gradient_and_hessian_match_finite_differences() -> None:
    V, edges = _arc_master()
    rng = np.random.default_rng(1)
    P = rng.uniform(0.0, 0.7, size=(40, 2))
    x = np.vstack([V, P])
    slaves = np.arange(len(V), len(x))
    curve = smooth_master_curve(edges)
    res = point_curve_gap(x[slaves], slaves, x, curve)
    eps = 1e-6
    checked = 0
    for k in range(len(slaves)):
        if abs(res.gap[k]) > 0.15:
            continue
        d = rng.normal(size=x.shape)
        plus = point_curve_gap(
            x[slaves[k]][None] + eps * d[slaves[k]], slaves[k : k + 1], x + eps * d, curve
        )
        minus = point_curve_gap(
            x[slaves[k]][None] - eps * d[slaves[k]], slaves[k : k + 1], x - eps * d, curve
        )
        if plus.segment[0] != res.segment[k] or minus.segment[0] != res.segment[k]:
            continue
        dv = d[res.nodes[k]].ravel()
        assert (plus.gap[0] - minus.gap[0]) / (2 * eps) == pytest.approx(res.grad[k] @ dv, abs=1e-8)
        fd_h = (plus.grad[0] - minus.grad[0]) / (2 * eps)
        # the projection is iterated to ~1e-10, so second derivatives agree to ~1e-6
        assert np.abs(fd_h - res.hess[k] @ dv).max() < 1e-5
        checked += 1
    assert checked > 10


def test_gap_is_distance_to_the_curve() -> None:
    V, edges = _arc_master()
    curve = smooth_master_curve(edges)
    P = np.random.default_rng(2).uniform(0.1, 0.6, size=(30, 2))
    x = np.vstack([V, P])
    slaves = np.arange(len(V), len(x))
    res = point_curve_gap(x[slaves], slaves, x, curve)
    xs = np.linspace(0, 1, 4001)
    best = np.full(len(P), np.inf)
    for s in range(curve.n_segments):
        w = _edge_weights(
            xs, np.full_like(xs, curve.has_prev[s]), np.full_like(xs, curve.has_next[s])
        )[0]
        c = w @ np.einsum("kij,kj->ki", curve.maps[s], x[curve.ids[s]])
        best = np.minimum(best, np.linalg.norm(P[:, None] - c[None], axis=2).min(axis=1))
    near = np.abs(res.gap) < 0.1
    # dense sampling resolves the curve to ~1e-7; the projection is exact
    assert np.allclose(np.abs(res.gap[near]), best[near], atol=1e-6)
    inside = np.linalg.norm(P, axis=1) < 0.45
    assert np.all(res.gap[inside & near] < 0)
    # The line-search path (no derivatives) gives the same gaps, ends included (a
    # compiled loop where numba is installed: then to round-off; the compiled gap path
    # of the contact sets is bitwise equal to it, see test_compiled_kernels.py).
    np.testing.assert_allclose(
        point_curve_distance(x[slaves], x, curve), res.gap, rtol=0, atol=1e-15
    )


def test_curve_is_c1_and_reproduces_a_straight_edge_chain() -> None:
    x = np.column_stack([np.linspace(1.0, 0.0, 9), np.full(9, 0.3)])
    edges = np.array([[0, 1, 2], [2, 3, 4], [4, 5, 6], [6, 7, 8]])
    curve = smooth_master_curve(edges)
    p = np.array([[0.37, 0.25], [0.81, 0.4]])
    res = point_curve_gap(p, np.zeros(2, dtype=np.int64), x, curve)
    # body on the left of a chain running toward -x is below: the normal points up
    assert np.allclose(res.gap, p[:, 1] - 0.3, atol=1e-12)


@pytest.mark.parametrize("kin", [Axisymmetric(), PlaneStrain()])
def test_mortar_weights_integrate_the_surface(kin) -> None:
    r = np.linspace(0.0, 3.0, 13)
    pts = np.column_stack([r, np.full_like(r, 0.5)])
    edges = np.column_stack([np.arange(0, 12, 2), np.arange(1, 12, 2), np.arange(2, 13, 2)])
    surf = mortar_surface(pts, edges, kin)
    exact = np.pi * 3.0**2 if kin.name == "axisymmetric" else 3.0
    assert surf.weight.sum() == pytest.approx(exact, rel=1e-12)
    assert np.allclose(surf.node_coef.sum(axis=1), 1.0, atol=1e-12)
