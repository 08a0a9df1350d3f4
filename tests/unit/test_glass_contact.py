"""The glass contact along the edges and the sampled-surface validity check.

Node-to-plane contact holds a quadratic edge's nodes on the glass but not the edge
between them: an edge through two nodes on the glass and a third node risen by h
dips h / 8 below it (the soft cell's bulge rolling onto the glass, issue 20).
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner.contact import (
    PlaneContact,
    SampledPlaneContact,
    bernstein_samples,
    edge_samples,
    surface_nodes,
)
from confiner.fem import Axisymmetric, PlaneStrain
from confiner.results import sample_edges
from confiner.results._validity import MAX_PENETRATION, deepest_penetration, sampled_penetrations

# A chain of 4 quadratic edges along z = 0 from r = 0.2 to 1.0 (nodes 0..8).
_R = np.linspace(0.2, 1.0, 9)


def _chain(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    points = np.column_stack([_R, z])
    edges = np.array([[2 * e, 2 * e + 1, 2 * e + 2] for e in range(4)])
    return points, edges


def _dipping_chain(rise: float) -> tuple[np.ndarray, np.ndarray]:
    """Nodes 0..5 on the glass, node 6 (the last edge's mid node) risen by ``rise``...

    ... edge 3 (nodes 6, 7, 8) then runs through z = rise, 2 rise, 4 rise; edge 2
    (nodes 4, 5, 6) through 0, 0, rise: z(s) = rise s (s + 1) / 2, whose minimum is
    -rise / 8 at s = -1/2, between the nodes.
    """
    z = np.zeros(9)
    z[6:] = rise * np.array([1.0, 2.0, 4.0])
    return _chain(z)


@pytest.mark.parametrize("kin", [Axisymmetric(), PlaneStrain()])
def test_sample_weights_integrate_the_surface(kin) -> None:
    points, edges = _chain(np.zeros(9))
    samples = edge_samples(points, edges, kin, per_edge=8)
    # Straight chain along r from 0.2 to 1: area pi (1 - 0.04) (axisymmetric), length 0.8.
    exact = np.pi * (1.0 - 0.2**2) if isinstance(kin, Axisymmetric) else 0.8
    assert samples.weight.sum() == pytest.approx(exact, rel=1e-12)  # 3-point Gauss, exact
    assert samples.size.sum() == pytest.approx(0.8, rel=1e-12)
    assert len(samples) == 4 * 8 + 1
    # Sampled where sample_edges samples (the validity check's points).
    assert np.allclose(samples.positions(points), sample_edges(points, edges, per_edge=8))


def test_nodal_contact_misses_the_dip_that_the_edge_contact_sees() -> None:
    rise = 0.02
    points, edges = _dipping_chain(rise)
    kin = Axisymmetric()
    nodal = PlaneContact("glass", surface_nodes(points, edges, kin), np.ones(9))
    samples = edge_samples(points, edges, kin)
    along = SampledPlaneContact("glass", samples, np.ones(len(samples)))
    assert nodal.gaps(points).min() == 0.0  # every node on or above the glass
    assert along.gaps(points).min() == pytest.approx(-rise / 8, rel=1e-12)  # s = -1/2 sampled


@pytest.mark.parametrize("kin", [Axisymmetric(), PlaneStrain()])
def test_bernstein_points_load_the_nodes_as_the_quadratic_edges_do(kin) -> None:
    # Equal multipliers p on every control point give each node p times its consistent
    # area (the integral of its shape function over the chain), on a curved chain too.
    points, edges = _chain(0.05 * np.sin(3 * _R))
    samples = bernstein_samples(points, edges, kin)
    assert len(samples) == 9  # 5 corners and 4 edge controls: one per node
    nodal = np.zeros(9)
    np.add.at(nodal, samples.point_nodes, samples.weight[:, None] * samples.point_shape)
    fine = edge_samples(points, edges, kin, per_edge=64)  # hats integrate the edges finely
    g = np.linspace(-1, 1, 2001)
    from confiner.fem._quad9 import edge_shape_functions

    N, dN = edge_shape_functions(g)
    consistent = np.zeros(9)
    for e in edges:
        pos, tangent = N @ points[e], dN @ points[e]
        dA = np.linalg.norm(tangent, axis=1) * kin.volume_factor(pos[:, 0])
        consistent[e] += np.trapezoid(N * dA[:, None], g, axis=0)
    assert np.allclose(nodal, consistent, rtol=1e-6)
    assert samples.weight.sum() == pytest.approx(fine.weight.sum(), rel=1e-6)


def test_bernstein_points_hold_the_whole_edge_above_the_glass() -> None:
    # The dipping chain's edge 2 runs through z = 0, 0, rise: its Bernstein control is
    # 2 * 0 - (0 + rise) / 2 = -rise / 2, so the dip between its nodes (-rise / 8) is a
    # violated constraint; with every control >= 0 no point of an edge is below the
    # glass (the convex hull property, checked on random edges).
    rise = 0.02
    points, edges = _dipping_chain(rise)
    contact = SampledPlaneContact(
        "glass", bernstein_samples(points, edges, Axisymmetric()), np.ones(9)
    )
    assert contact.gaps(points).min() == pytest.approx(-rise / 2, rel=1e-12)
    rng = np.random.default_rng(4)
    for _ in range(200):
        z = np.abs(rng.normal(size=3)) * rng.uniform(0, 1, size=3)
        b1 = rng.uniform(0.0, 1.0)
        z[1] = (b1 + 0.5 * (z[0] + z[2])) / 2  # mid node from a control b1 >= 0
        pts = np.column_stack([[0.2, 0.3, 0.4], z])
        dense = sample_edges(pts, np.array([[0, 1, 2]]), per_edge=64)
        assert dense[:, 1].min() >= -1e-15


def test_validity_flags_an_edge_dipping_below_the_glass_between_nodes() -> None:
    """An edge 1.5e-3 D0 below the glass between nodes that all stand on or above it."""
    rise = 8 * 1.5e-3
    points, edges = _dipping_chain(rise)
    cell = sample_edges(points, edges, per_edge=8)
    gel = np.array([[0.0, 0.5], [2.0, 0.5]])
    depths = sampled_penetrations(cell, gel)
    assert np.all(points[:, 1] >= 0.0)
    assert depths["the cell surface below the glass"] == pytest.approx(rise / 8, rel=1e-12)
    assert depths["the cell surface below the glass"] > MAX_PENETRATION
    assert depths["the cell surface inside the gel"] == 0.0


def test_validity_measures_the_cell_inside_the_gel() -> None:
    """A quarter-disc cell (radius 0.5 on the glass) and a flat gel bottom at z = 0.45."""
    t = np.linspace(0.0, 0.5 * np.pi, 200)
    cell = 0.5 * np.column_stack([np.cos(t), np.sin(t)])  # from the base to the top
    gel = np.column_stack([np.linspace(0.0, 3.0, 301), np.full(301, 0.45)])
    depths = sampled_penetrations(cell, gel)
    # The cell's top (on the axis) is 0.05 above the gel bottom.
    assert depths["the cell surface inside the gel"] == pytest.approx(0.05, abs=1e-12)
    assert depths["the cell surface below the glass"] == 0.0
    # Lifted clear of each other: nothing inside.
    clear = sampled_penetrations(cell, gel + np.array([0.0, 0.1]))
    assert clear["the cell surface inside the gel"] == 0.0


def assert_plane_contact_derivatives(
    contact: SampledPlaneContact, x: np.ndarray, rng: np.random.Generator
) -> None:
    """A sampled plane contact's gradient and Hessian blocks against central differences
    of its energy and gradient at ``x`` (points active and open, clear of their kinks);
    the residual path's gradient is the same; the reaction is the pressures' sum."""
    dim = contact.dim
    n_dofs = dim * len(x)

    def grad(xx: np.ndarray, direction: np.ndarray | None = None) -> np.ndarray:
        out = np.zeros(n_dofs)
        for dofs, g, h in contact.contribution(xx).blocks:
            values = g if direction is None else np.einsum("kab,kb->ka", h, direction[dofs])
            out += np.bincount(dofs.ravel(), weights=values.ravel(), minlength=n_dofs)
        return out

    zeta = contact.multiplier - contact.penalty * contact.gaps(x)
    assert np.abs(zeta).min() > 1e-6 and 0 < np.count_nonzero(zeta > 0) < len(zeta)
    d = rng.normal(size=n_dofs)
    h = 1e-7  # the energy is quadratic where the active set holds: FD exact to round-off
    e_plus = contact.energy(x + h * d.reshape(-1, dim))
    e_minus = contact.energy(x - h * d.reshape(-1, dim))
    assert (e_plus - e_minus) / (2 * h) == pytest.approx(grad(x) @ d, rel=1e-7)
    fd = (grad(x + h * d.reshape(-1, dim)) - grad(x - h * d.reshape(-1, dim))) / (2 * h)
    exact = grad(x, d)
    assert np.abs(fd - exact).max() < 1e-6 * np.abs(exact).max()
    fast = np.zeros(n_dofs)
    for dofs, g in contact.force_blocks(x):
        fast += np.bincount(dofs.ravel(), weights=g.ravel(), minlength=n_dofs)
    assert np.array_equal(fast, grad(x))
    # Only the plane's normal is loaded; each point's reaction is its pressure x weight.
    normal = grad(x).reshape(-1, dim)
    assert np.all(np.delete(normal, contact.axis, axis=1) == 0.0)
    reaction = -np.sum(contact.surface.weight * contact.pressure(x))
    assert normal[:, contact.axis].sum() == pytest.approx(reaction)


@pytest.mark.parametrize("kin", [Axisymmetric(), PlaneStrain()])
def test_edge_contact_derivatives_match_finite_differences(kin) -> None:
    """Gradient and Hessian blocks against central differences of the energy and gradient."""
    rng = np.random.default_rng(3)
    points, edges = _dipping_chain(0.02)
    samples = edge_samples(points, edges, kin)
    contact = SampledPlaneContact("glass", samples, 10.0 / samples.size)
    contact.multiplier = rng.uniform(0.0, 0.05, len(samples))
    # Move the nodes about, keeping every point clear of its kink (zeta = 0) by > 1e-6.
    x = points + rng.normal(scale=2e-3, size=points.shape)
    assert_plane_contact_derivatives(contact, x, rng)


def test_reason_names_the_surface_and_the_depth() -> None:
    """Through the check simulate() runs: the nodal glass contact sees no penetration."""
    rise = 8 * 1.5e-3
    points, edges = _dipping_chain(rise)
    gel_pts = np.array([[0.0, 0.5], [1.0, 0.5], [2.0, 0.5]])
    x = np.vstack([points, gel_pts])
    gel_edges = np.array([[9, 10, 11]])
    nodal = PlaneContact("cell-glass", surface_nodes(points, edges, Axisymmetric()), np.ones(9))
    worst = deepest_penetration(x, [nodal], edges, gel_edges)
    assert worst.site == "the cell surface below the glass"
    assert worst.depth == pytest.approx(1.5e-3, rel=1e-12)
    assert "0.0015 D0 exceeds 0.001 D0: the cell surface below the glass" in worst.reason()
