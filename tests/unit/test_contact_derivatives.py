"""Contact: exact gap derivatives (finite differences) and weighted-gap bookkeeping."""

import numpy as np
import pytest

from confiner.contact import mortar_surface, point_curve_gap, smooth_master_curve
from confiner.contact._compiled import (
    AXIS_CORRECTION_A,
    AXIS_CORRECTION_B,
    CORRECTION_A,
    CORRECTION_B,
)
from confiner.contact._curve import _edge_weights, point_curve_distance
from confiner.fem import Axisymmetric, PlaneStrain


def _arc_master(seed: int = 3):
    th = np.linspace(0, np.pi / 2, 9)
    V = 0.5 * np.column_stack([np.cos(th), np.sin(th)])
    V += np.random.default_rng(seed).normal(scale=0.01, size=V.shape)
    V[-1, 0] = 0.0
    edges = np.array([[0, 1, 2], [2, 3, 4], [4, 5, 6], [6, 7, 8]])
    return V, edges


@pytest.mark.parametrize("consistent", [False, True], ids=["quartic", "consistent"])
def test_gap_gradient_and_hessian_match_finite_differences(consistent) -> None:
    V, edges = _arc_master()
    rng = np.random.default_rng(1)
    P = rng.uniform(0.0, 0.7, size=(40, 2))
    x = np.vstack([V, P])
    slaves = np.arange(len(V), len(x))
    curve = smooth_master_curve(edges, consistent=consistent)
    res = point_curve_gap(x[slaves], slaves, x, curve)
    eps = 1e-6
    checked = 0
    for k in range(len(slaves)):
        if abs(res.gap[k]) > 0.15:
            continue
        d = rng.normal(size=x.shape)

        def central(h: float, k: int = k, d=d):
            plus = point_curve_gap(
                x[slaves[k]][None] + h * d[slaves[k]], slaves[k : k + 1], x + h * d, curve
            )
            minus = point_curve_gap(
                x[slaves[k]][None] - h * d[slaves[k]], slaves[k : k + 1], x - h * d, curve
            )
            same = plus.segment[0] == res.segment[k] == minus.segment[0]
            return (
                same,
                (plus.gap[0] - minus.gap[0]) / (2 * h),
                (plus.grad[0] - minus.grad[0]) / (2 * h),
            )

        same, dg, dgrad = central(eps)
        same_half, dg_half, dgrad_half = central(eps / 2)
        if not (same and same_half):
            continue
        # Richardson: the central differences' h^2 error cancels. (It is ~1e-8 at
        # h = 1e-6 near the axis end of the arc, where the corrections' w^2 term
        # makes the gap's third derivative large; measured to fall as h^2.)
        dv = d[res.nodes[k]].ravel()
        assert (4 * dg_half - dg) / 3 == pytest.approx(res.grad[k] @ dv, abs=1e-8)
        fd_h = (4 * dgrad_half - dgrad) / 3
        # the projection is iterated to ~1e-10, so second derivatives agree to ~1e-6
        assert np.abs(fd_h - res.hess[k] @ dv).max() < 1e-5
        checked += 1
    assert checked > 10


@pytest.mark.parametrize("consistent", [False, True], ids=["quartic", "consistent"])
def test_gap_is_distance_to_the_curve(consistent) -> None:
    V, edges = _arc_master()
    curve = smooth_master_curve(edges, consistent=consistent)
    P = np.random.default_rng(2).uniform(0.1, 0.6, size=(30, 2))
    x = np.vstack([V, P])
    slaves = np.arange(len(V), len(x))
    res = point_curve_gap(x[slaves], slaves, x, curve)
    xs = np.linspace(0, 1, 4001)
    best = np.full(len(P), np.inf)
    for s in range(curve.n_segments):
        w = _edge_weights(
            xs,
            np.full_like(xs, curve.has_prev[s]),
            np.full_like(xs, curve.has_next[s]),
            curve.shape_a[s],
            curve.shape_b[s],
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


AXIS = (AXIS_CORRECTION_A, AXIS_CORRECTION_B)


def test_quartic_master_edge_gives_the_corners_too_much_of_a_uniform_load() -> None:
    # contact.master_curve = "quartic" (the default, confiner <= 0.3): corners 0.225 +
    # 0.225 + 2 / 120 = 0.467 of an edge's uniform load along a chain, mid nodes 0.533.
    xi = np.linspace(0.0, 1.0, 4001)
    one = np.ones_like(xi)
    integral = np.trapezoid(_edge_weights(xi, one, one)[0], xi, axis=0)
    assert np.allclose(integral, [1 / 120, -1 / 30, 0.225, 0.6, 0.225, -1 / 30, 1 / 120], atol=1e-7)


def test_master_edge_hands_a_uniform_load_on_as_its_quadratic_edge() -> None:
    # The tangent corrections integrate to zero over the edge, so the weights of
    # (A', M', A, M, B, M'', B'') integrate to the quadratic edge's (0, 0, 1/6, 4/6,
    # 1/6, 0, 0): a uniform pressure loads corners and mid nodes 1:4:1. On the edge
    # ending on the axis (moment = 1) they are also orthogonal to xi, so axisymmetry's
    # 2 pi r (a load growing linearly from the axis) puts nothing on the node on the
    # axis. Before the fix the corrections 2 w (1 - xi) and 2 w xi integrated to
    # +-1/60: corners took 0.467 of an edge's load instead of 1/3.
    xi = np.linspace(0.0, 1.0, 4001)
    one = np.ones_like(xi)
    quadratic_moment = [0, 0, 0, 1 / 3, 1 / 6, 0, 0]
    for moment, shapes in ((0, (CORRECTION_A, CORRECTION_B)), (1, AXIS)):
        w, _, _ = _edge_weights(xi, one, one, *shapes)
        integral = np.trapezoid(w, xi, axis=0)
        assert np.allclose(integral, [0, 0, 1 / 6, 4 / 6, 1 / 6, 0, 0], atol=1e-7)
        first = np.trapezoid(w * xi[:, None], xi, axis=0)
        assert np.allclose(first, quadratic_moment, atol=1e-7) == (moment == 1)
        assert np.allclose(w.sum(axis=1), 1.0, atol=1e-12)  # partition of unity
        # ... while the curve interpolates A, M, B and takes the averaged tangent at A, B.
        ends = _edge_weights(np.array([0.0, 0.5, 1.0]), np.ones(3), np.ones(3), *shapes)
        assert np.allclose(ends[0][:, 2:5], np.eye(3), atol=1e-14)
        assert np.allclose(ends[1][0], [0.5, -2.0, 0.0, 2.0, -0.5, 0.0, 0.0], atol=1e-14)
        assert np.allclose(ends[1][2], [0.0, 0.0, 0.5, -2.0, 0.0, 2.0, -0.5], atol=1e-14)


def test_axis_edge_puts_no_axisymmetric_load_on_the_axis_node() -> None:
    # r = 1 - xi on the edge ending on the axis (B at r = 0): the weight of B, and of the
    # mirrored controls, against r is the quadratic edge's: zero for B.
    xi = np.linspace(0.0, 1.0, 4001)
    one = np.ones_like(xi)
    w, _, _ = _edge_weights(xi, one, one, *AXIS)
    against_r = np.trapezoid(w * (1 - xi)[:, None], xi, axis=0)
    assert np.allclose(against_r, [0, 0, 1 / 6, 1 / 3, 0, 0, 0], atol=1e-7)
    w0, _, _ = _edge_weights(xi, one, one, CORRECTION_A, CORRECTION_B)
    pulled = np.trapezoid(w0[:, 4] * (1 - xi), xi)
    assert pulled == pytest.approx(-1 / 48, abs=1e-7)  # what the zero-mean shapes give


def test_compiled_master_weights_equal_the_reference() -> None:
    from confiner.contact._compiled import QUARTIC_A, QUARTIC_B, _weights_at

    shapes = ((QUARTIC_A, QUARTIC_B), (CORRECTION_A, CORRECTION_B), AXIS)
    for xi in (0.0, 0.13, 0.5, 0.77, 1.0):
        for prev, nxt in ((1.0, 1.0), (0.0, 1.0), (1.0, 0.0)):
            for sa, sb in shapes:
                w, dw, d2w = np.empty(7), np.empty(7), np.empty(7)
                _weights_at(xi, prev, nxt, np.array(sa), np.array(sb), w, dw, d2w)
                ref = _edge_weights(np.array([xi]), np.array([prev]), np.array([nxt]), sa, sb)
                for got, want in zip((w, dw, d2w), ref, strict=True):
                    assert np.allclose(got, want[0], atol=1e-13)
