"""The nested gel's hanging nodes in a solve: patch test and the constrained tangent.

A homogeneous deformation lies in the hex27 space on every level, and the hanging
nodes' interpolation of a coarse face is exact for it, so the nonlinear solve with
the boundary at u = (F0 - I) X must reproduce it at every node, hanging ones
included, to round-off (tolerance 1e-8 as the other patch tests, verification.md
5.1). The reduced gradient and tangent (P^T g, P^T K P) are checked against
central differences in the unknowns.
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem import HEX27, Region, SolidBody, ThreeD
from confiner.fem._enclosed_volume_3d import EnclosedVolume3D, closed_boundary_faces
from confiner.fem._hex27 import FACE_NODES
from confiner.fem._volume_penalty import VolumePenalty
from confiner.materials import NeoHooke
from confiner.mesh._nested_gel import nested_gel
from confiner.model import Problem
from confiner.model._constraints import DofConstraints

from .test_patch_3d import solve_tightly

TOL = 1e-8
BOTTOM, HEIGHT, WIDTH = 0.0, 1.5, 1.5


def _problem(prescribed_nodes, values, penalty: float = 0.0):  # type: ignore[no-untyped-def]
    """The nested gel box (hanging nodes) with the nodes ``prescribed_nodes`` picks held
    at ``values``; with ``penalty`` > 0 the volume penalty on its closed boundary."""
    gel = nested_gel(BOTTOM, HEIGHT, WIDTH, 0.125, 0.25, 0.25, layers=1, growth=1.5)
    n = len(gel.points)
    prescribed = np.zeros(3 * n, dtype=bool)
    prescribed[(3 * prescribed_nodes(gel.points)[:, None] + np.arange(3)).ravel()] = True
    constraints = DofConstraints.from_hanging(gel.hanging, 3, prescribed)
    body = SolidBody(Region(gel.points, gel.cells, HEX27), ThreeD(), NeoHooke(mu=1.0, lmbda=4.0))
    terms = []
    if penalty:
        faces = closed_boundary_faces(gel.cells[:, FACE_NODES].reshape(-1, 9))
        terms.append(VolumePenalty(EnclosedVolume3D(gel.points, faces), penalty, 1.0, "gel"))
    problem = Problem(
        gel.points,
        [body],
        [],
        prescribed,
        values(gel.points),
        loaded_dofs=np.array([], dtype=int),
        terms=terms,
        constraints=constraints,
    )
    return gel, problem, body


def pressed_box(penalty: float = 0.0):  # type: ignore[no-untyped-def]
    """The box with its bottom fixed and its top pressed and sheared, at a finite
    deformation with a random perturbation: (gel, problem, q, rng)."""

    def bottom_top(points: np.ndarray) -> np.ndarray:
        z = points[:, 2]
        return np.flatnonzero((np.abs(z - BOTTOM) < 1e-12) | (np.abs(z - HEIGHT) < 1e-12))

    def values(points: np.ndarray) -> np.ndarray:
        u = np.zeros_like(points)
        top = np.abs(points[:, 2] - HEIGHT) < 1e-12
        u[top] = [0.1, -0.05, -0.2]
        return u.ravel()

    gel, problem, _ = _problem(bottom_top, values, penalty)
    rng = np.random.default_rng(3)
    q = 0.01 * rng.standard_normal(problem.n_free)
    return gel, problem, q, rng


def assert_derivatives_match_central_differences(problem, q, rng) -> None:  # type: ignore[no-untyped-def]
    """The gradient against central differences of the energy, and the tangent's
    products against central differences of the gradient, along 4 random directions."""
    u = problem.displacement(q, 1.0)
    g, _ = problem.gradient(u)
    K = problem.tangent(u)
    eps = 1e-6
    for _k in range(4):
        dq = rng.standard_normal(problem.n_free)
        e_plus = problem.energy(problem.displacement(q + eps * dq, 1.0)).total
        e_minus = problem.energy(problem.displacement(q - eps * dq, 1.0)).total
        assert (e_plus - e_minus) / (2 * eps) == pytest.approx(g @ dq, rel=1e-6)
        g_plus, _ = problem.gradient(problem.displacement(q + eps * dq, 1.0))
        g_minus, _ = problem.gradient(problem.displacement(q - eps * dq, 1.0))
        fd = (g_plus - g_minus) / (2 * eps)
        assert np.abs(K @ dq - fd).max() < 1e-6 * np.abs(fd).max()


def _outer(points: np.ndarray) -> np.ndarray:
    x, y, z = points.T
    on = (
        (np.abs(x) < 1e-12) | (np.abs(y) < 1e-12) | (np.abs(z - BOTTOM) < 1e-12)
        | (np.abs(x - WIDTH) < 1e-12) | (np.abs(y - WIDTH) < 1e-12)
        | (np.abs(z - BOTTOM - HEIGHT) < 1e-12)
    )  # fmt: skip
    return np.flatnonzero(on)


@pytest.mark.parametrize("scale", [1e-4, 1.0], ids=["linear", "finite"])
def test_a_homogeneous_deformation_passes_the_hanging_nodes_exactly(scale: float, record) -> None:
    G = scale * np.array([[0.12, 0.08, -0.05], [0.04, -0.1, 0.09], [-0.06, 0.03, 0.15]])

    def values(points: np.ndarray) -> np.ndarray:
        return (points @ G.T).ravel()

    gel, problem, _body = _problem(_outer, values)
    assert len(problem.constraints) > 0
    hanging_inside = ~np.isin(gel.hanging.nodes, _outer(gel.points))
    assert hanging_inside.sum() > 50  # most hanging nodes are interior unknowns' followers
    u = solve_tightly(problem)
    exact = values(gel.points)
    error = float(np.abs(u - exact).max() / np.abs(exact).max())
    hanging_dofs = (3 * gel.hanging.nodes[:, None] + np.arange(3)).ravel()
    error_hanging = float(np.abs(u - exact)[hanging_dofs].max() / np.abs(exact).max())
    record(
        f"3D nested gel (hanging nodes), homogeneous F, {'finite' if scale == 1 else 'linear'}",
        f"u {error:.1e}, hanging nodes {error_hanging:.1e}",
        "u = (F0 - I) X exactly",
        "1e-8",
        "round-off",
    )
    assert error < TOL and error_hanging < TOL


def test_the_constrained_gradient_and_tangent_match_central_differences() -> None:
    """Bottom fixed, top pressed and sheared; interior (and hanging) nodes free, at a
    finite deformation with a random perturbation."""
    gel, problem, q, rng = pressed_box()
    u = problem.displacement(q, 1.0)
    h = gel.hanging
    x = gel.points + u.reshape(-1, 3)
    # The filled-in hanging nodes follow their masters.
    assert np.abs(np.einsum("sm,smi->si", h.weights, x[h.masters]) - x[h.nodes]).max() < 1e-13
    assert_derivatives_match_central_differences(problem, q, rng)
    K = problem.tangent(u)
    assert abs(K - K.T).max() < 1e-12 * abs(K).max()
