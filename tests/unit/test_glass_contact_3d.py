"""The 3D glass at a grid of points on each quad9 face (``face_samples``).

Node-to-plane contact holds a quad9 face's nodes on the glass but not the face
between them: a face whose nodes along s run through z = 0, 0, h dips h / 8 below the
glass at s = -1/2 (2D's dipping edge, tests/unit/test_glass_contact.py, swept along t).
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config
from confiner.contact import (
    PlaneContact3D,
    SampledPlaneContact,
    face_points,
    face_samples,
)
from confiner.fem._quad9 import NODE_XI, gauss_legendre_2d, shape_functions
from confiner.model._build3d import build_model_3d
from confiner.model._measure3d import sample_faces
from tests.conftest import SMALL_3D


def _patch(n: int, z_of_s=None) -> tuple[np.ndarray, np.ndarray]:
    """An n x n patch of quad9 faces on the unit square; z a function of x (or 0)."""
    m = 2 * n + 1
    xs = np.linspace(0.0, 1.0, m)
    grid = np.array([(x, y) for x in xs for y in xs])
    z = np.zeros(len(grid)) if z_of_s is None else z_of_s(grid[:, 0])
    points = np.column_stack([grid, z])
    faces = []
    for i in range(n):
        for j in range(n):
            ix = 2 * i + 1 + NODE_XI[:, 0].astype(int)
            iy = 2 * j + 1 + NODE_XI[:, 1].astype(int)
            faces.append(ix * m + iy)
    return points, np.array(faces, dtype=np.int64)


@pytest.mark.parametrize("per_edge", [2, 4, 8])
def test_face_samples_cover_the_surface_once(per_edge: int) -> None:
    points, faces = _patch(2)
    s = face_samples(points, faces, per_edge)
    # Shared edges and corners once: a (2 per_edge + 1)^2 grid on the 2 x 2 patch.
    assert len(s) == (2 * per_edge + 1) ** 2
    assert s.weight.sum() == pytest.approx(1.0, rel=1e-13)
    assert s.size.min() > 0.0
    # Every mesh node is a point, once; the points are the validity check's samples
    # (every other of its 9 per direction at 4 intervals, all of them at 8).
    assert sorted(s.node_point[s.node_point >= 0].tolist()) == list(range(len(points)))
    check = sample_faces(points, faces, per_direction=per_edge + 1)
    assert np.allclose(
        np.sort(np.unique(check.round(12), axis=0), axis=0),
        np.sort(s.positions(points), axis=0),
    )
    # The interior points' hats are 1 / (2 per_edge)^2 of the square.
    assert s.weight.max() == pytest.approx(1.0 / (2 * per_edge) ** 2, rel=1e-13)


def _area(points: np.ndarray, faces: np.ndarray, order: int) -> float:
    st, w = gauss_legendre_2d(order)
    _, dN = shape_functions(st)
    X = points[faces]
    t1 = np.einsum("ga,fai->fgi", dN[:, :, 0], X)
    t2 = np.einsum("ga,fai->fgi", dN[:, :, 1], X)
    return float((np.linalg.norm(np.cross(t1, t2), axis=-1) * w).sum())


def test_face_sample_weights_integrate_a_curved_surface() -> None:
    """On the 3D cell's quarter hemisphere the weights sum to the faces' area."""
    model = build_model_3d(Config().with_updates(SMALL_3D))
    points, faces = model.mesh.points, model.mesh.faces["cell_surface"]
    exact = _area(points, faces, 20)  # 12 x 12 Gauss points agree with it to 1e-15
    # 3 x 3 Gauss points in each sub-cell: the error falls as the sub-cells shrink
    # (measured 2.6e-7, 4.1e-9, 6.9e-11 at 2, 4 and 8; 3 x 3 on the whole face: 1.8e-5).
    errors = [abs(face_samples(points, faces, m).weight.sum() / exact - 1) for m in (2, 4, 8)]
    assert errors[2] < errors[1] < errors[0] < 1e-6
    assert face_points(points, faces).weight.sum() == pytest.approx(exact, rel=3e-5)


def test_nodal_contact_misses_the_dip_that_the_face_points_see() -> None:
    rise = 0.02
    # Along x the last face's nodes run through z = 0, 0, rise (x = 0.5, 0.75, 1).
    points, faces = _patch(2, lambda x: np.where(x > 0.99, rise, 0.0))
    nodal = PlaneContact3D("glass", face_points(points, faces), np.ones(len(points)))
    samples = face_samples(points, faces, 4)
    sampled = SampledPlaneContact("glass", samples, np.ones(len(samples)), axis=2, dim=3)
    assert nodal.gaps(points).min() == 0.0  # every node on the glass or above it
    assert sampled.gaps(points).min() == pytest.approx(-rise / 8, rel=1e-12)  # s = -1/2


def test_face_contact_derivatives_match_finite_differences() -> None:
    rng = np.random.default_rng(5)
    points, faces = _patch(2, lambda x: np.where(x > 0.99, 0.02, 0.0))
    samples = face_samples(points, faces, 4)
    contact = SampledPlaneContact("glass", samples, 10.0 / samples.size, axis=2, dim=3)
    contact.multiplier = rng.uniform(0.0, 0.05, len(samples))
    x = points + rng.normal(scale=2e-3, size=points.shape)
    n_dofs = 3 * len(points)

    def grad(xx: np.ndarray, direction: np.ndarray | None = None) -> np.ndarray:
        out = np.zeros(n_dofs)
        for dofs, g, h in contact.contribution(xx).blocks:
            values = g if direction is None else np.einsum("kab,kb->ka", h, direction[dofs])
            out += np.bincount(dofs.ravel(), weights=values.ravel(), minlength=n_dofs)
        return out

    zeta = contact.multiplier - contact.penalty * contact.gaps(x)
    assert np.abs(zeta).min() > 1e-6 and 0 < np.count_nonzero(zeta > 0) < len(zeta)
    d = rng.normal(size=n_dofs)
    h = 1e-7  # quadratic where the active set holds: the differences exact to round-off
    e_plus = contact.energy(x + h * d.reshape(-1, 3))
    e_minus = contact.energy(x - h * d.reshape(-1, 3))
    assert (e_plus - e_minus) / (2 * h) == pytest.approx(grad(x) @ d, rel=1e-7)
    fd = (grad(x + h * d.reshape(-1, 3)) - grad(x - h * d.reshape(-1, 3))) / (2 * h)
    exact = grad(x, d)
    assert np.abs(fd - exact).max() < 1e-6 * np.abs(exact).max()
    fast = np.zeros(n_dofs)
    for dofs, g in contact.force_blocks(x):
        fast += np.bincount(dofs.ravel(), weights=g.ravel(), minlength=n_dofs)
    assert np.array_equal(fast, grad(x))
    # Only z is loaded, and the reaction is the pressures times the weights.
    assert np.all(grad(x)[0::3] == 0.0) and np.all(grad(x)[1::3] == 0.0)
    assert grad(x)[2::3].sum() == pytest.approx(-np.sum(samples.weight * contact.pressure(x)))


@pytest.mark.parametrize(
    ("updates", "kind", "per_edge"),
    [
        ({}, SampledPlaneContact, 8),
        ({"geometry.cell_shape": "suspended_sphere"}, SampledPlaneContact, 4),
        ({"contact.glass": "nodes"}, PlaneContact3D, None),
    ],
)
def test_the_model_holds_the_cell_at_its_shapes_points(updates, kind, per_edge) -> None:
    model = build_model_3d(Config().with_updates({**SMALL_3D, **updates}))
    pair = model.contacts["cell-glass"]
    assert type(pair) is kind
    faces = model.mesh.faces["cell_surface"]
    if per_edge is not None:
        assert isinstance(pair, SampledPlaneContact)
        assert len(pair.surface) == len(face_samples(model.mesh.points, faces, per_edge))
        assert pair.coupled_dofs().tolist() == (3 * np.unique(faces) + 2).tolist()
