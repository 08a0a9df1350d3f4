"""The 3D glass at each quad9 face's Bernstein control points (``face_bernstein_samples``).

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
    face_bernstein_samples,
    face_points,
)
from confiner.contact._plane_faces import is_conforming
from confiner.fem._quad9 import NODE_XI, gauss_legendre_2d, shape_functions
from confiner.model._build3d import build_model_3d
from confiner.model._measure3d import sample_faces
from tests.conftest import SMALL_3D
from tests.unit.test_glass_contact import assert_plane_contact_derivatives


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


def _area(points: np.ndarray, faces: np.ndarray, order: int) -> float:
    st, w = gauss_legendre_2d(order)
    _, dN = shape_functions(st)
    X = points[faces]
    t1 = np.einsum("ga,fai->fgi", dN[:, :, 0], X)
    t2 = np.einsum("ga,fai->fgi", dN[:, :, 1], X)
    return float((np.linalg.norm(np.cross(t1, t2), axis=-1) * w).sum())


def test_face_point_weights_integrate_a_curved_surface() -> None:
    """On the 3D cell's quarter hemisphere the weights sum to the faces' area."""
    model = build_model_3d(Config().with_updates(SMALL_3D))
    points, faces = model.mesh.points, model.mesh.faces["cell_surface"]
    exact = _area(points, faces, 20)  # 12 x 12 Gauss points agree with it to 1e-15
    s = face_bernstein_samples(points, faces)
    assert len(s) == len(np.unique(faces))
    # 4 x 4 Gauss points per face (measured 9.1e-8; the nodal weights' 3 x 3: 1.8e-5).
    assert s.weight.sum() == pytest.approx(exact, rel=1e-6)
    assert face_points(points, faces).weight.sum() == pytest.approx(exact, rel=3e-5)


def test_nodal_contact_misses_the_dip_that_the_control_points_see() -> None:
    rise = 0.02
    # Along x the last faces' nodes run through z = 0, 0, rise (x = 0.5, 0.75, 1).
    points, faces = _patch(2, lambda x: np.where(x > 0.99, rise, 0.0))
    nodal = PlaneContact3D("glass", face_points(points, faces), np.ones(len(points)))
    samples = face_bernstein_samples(points, faces)
    held = SampledPlaneContact("glass", samples, np.ones(len(samples)), axis=2, dim=3)
    assert nodal.gaps(points).min() == 0.0  # every node on the glass or above it
    assert sample_faces(points, faces, per_direction=5)[:, 2].min() == pytest.approx(-rise / 8)
    # The net is conservative: its edge points b1 = 2 * 0 - (0 + rise) / 2.
    assert held.gaps(points).min() == pytest.approx(-rise / 2, rel=1e-12)


def test_face_contact_derivatives_match_finite_differences() -> None:
    rng = np.random.default_rng(5)
    points, faces = _patch(2, lambda x: np.where(x > 0.99, 0.02, 0.0))
    samples = face_bernstein_samples(points, faces)
    contact = SampledPlaneContact("glass", samples, 10.0 / samples.size, axis=2, dim=3)
    contact.multiplier = rng.uniform(0.0, 0.05, len(samples))
    x = points + rng.normal(scale=2e-3, size=points.shape)
    assert_plane_contact_derivatives(contact, x, rng)


@pytest.mark.parametrize(
    ("updates", "kind"),
    [
        ({}, SampledPlaneContact),
        ({"geometry.cell_shape": "suspended_sphere"}, SampledPlaneContact),
        ({"contact.glass": "nodes"}, PlaneContact3D),
    ],
)
def test_the_model_holds_the_cell_at_its_control_points(updates, kind) -> None:
    model = build_model_3d(Config().with_updates({**SMALL_3D, **updates}))
    pair = model.contacts["cell-glass"]
    assert type(pair) is kind
    faces = model.mesh.faces["cell_surface"]
    if isinstance(pair, SampledPlaneContact):
        assert len(pair.surface) == len(np.unique(faces))  # one per surface node
        assert pair.coupled_dofs().tolist() == (3 * np.unique(faces) + 2).tolist()


def test_bernstein_face_points_represent_the_face_exactly() -> None:
    """The control net's values are the biquadratic's Bernstein coefficients."""
    rng = np.random.default_rng(2)
    points = np.column_stack([(NODE_XI + 1.0) / 2.0, rng.normal(size=9)])
    s = face_bernstein_samples(points, np.arange(9)[None, :])
    b = np.einsum("qk,qk->q", s.point_shape, points[s.point_nodes, 2])
    st = rng.uniform(-1.0, 1.0, (50, 2))
    N, _ = shape_functions(st)
    t = 0.5 * (st + 1.0)
    ix = np.rint(NODE_XI[:, 0] + 1.0).astype(int)
    iy = np.rint(NODE_XI[:, 1] + 1.0).astype(int)

    def bern(c: np.ndarray) -> np.ndarray:
        return np.stack([(1 - c) ** 2, 2 * c * (1 - c), c**2], axis=1)

    # The points come in node order, and node a of this face is its local node a.
    basis = bern(t[:, 0])[:, ix] * bern(t[:, 1])[:, iy]
    assert np.abs(basis @ b - N @ points[:, 2]).max() < 1e-14


def test_bernstein_face_points_load_the_nodes_as_the_faces_do() -> None:
    """One point per surface node; equal multipliers give the consistent nodal loads."""
    points, faces = _patch(2)
    s = face_bernstein_samples(points, faces)
    assert len(s) == len(points) and s.weight.sum() == pytest.approx(1.0, rel=1e-13)
    contact = SampledPlaneContact("glass", s, np.ones(len(s)), axis=2, dim=3)
    contact.multiplier = np.full(len(s), 1.0)
    # Each point at its plane's gap 0: pressure 1 everywhere, the reaction of a uniform
    # unit pressure on the faces: the nodes' consistent shares int N_a dA.
    load = np.zeros(3 * len(points))
    for dofs, g in contact.force_blocks(points):
        load += np.bincount(dofs.ravel(), weights=g.ravel(), minlength=len(load))
    consistent = face_points(points, faces).weight
    assert np.allclose(-load[2::3][np.unique(faces)], consistent, atol=1e-14)
    # The output (VTU) reports each control point's pressure at its own node: all of them.
    nodes, pressure = contact.nodal_pressure(points)
    assert sorted(nodes.tolist()) == list(range(len(points))) and np.all(pressure == 1.0)


def test_bernstein_face_points_hold_the_whole_face_above_the_glass() -> None:
    rise = 0.02
    points, faces = _patch(2, lambda x: np.where(x > 0.99, rise, 0.0))
    s = face_bernstein_samples(points, faces)
    contact = SampledPlaneContact("glass", s, np.ones(len(s)), axis=2, dim=3)
    # The dipping faces' edge control points see more than the dip (-rise / 8): the
    # net is conservative, b1 = 2 * 0 - (0 + rise) / 2.
    assert contact.gaps(points).min() == pytest.approx(-rise / 2, rel=1e-12)
    # Faces whose control points are all on or above the glass lie above it everywhere.
    rng = np.random.default_rng(4)
    for _ in range(20):
        b = rng.uniform(0.0, 1.0, 9) * (rng.uniform(size=9) < 0.6)  # some on the glass
        ix = np.rint(NODE_XI[:, 0] + 1.0).astype(int)
        iy = np.rint(NODE_XI[:, 1] + 1.0).astype(int)
        to_b = np.array([[1.0, 0.0, 0.0], [-0.5, 2.0, -0.5], [0.0, 0.0, 1.0]])
        transform = to_b[ix][:, ix] * to_b[iy][:, iy]
        face = np.column_stack([(NODE_XI + 1.0) / 2.0, np.linalg.solve(transform, b)])
        one = face_bernstein_samples(face, np.arange(9)[None, :])
        gaps = SampledPlaneContact("g", one, np.ones(9), axis=2, dim=3).gaps(face)
        assert gaps.min() >= -1e-14
        assert sample_faces(face, np.arange(9)[None, :], per_direction=41)[:, 2].min() >= -1e-14


def test_bernstein_face_points_refuse_hanging_nodes() -> None:
    """A node that is one face's corner and another's edge middle (a hanging node)."""
    points, faces = _patch(1)
    fine_points, fine_faces = _patch(2)
    # A second face whose corner (local node 0) is the first face's edge middle (5).
    mixed = np.vstack([faces, faces[0, [5, 1, 2, 6, 0, 3, 4, 7, 8]]])
    with pytest.raises(ValueError, match="do not conform"):
        face_bernstein_samples(points, mixed)
    assert len(face_bernstein_samples(fine_points, fine_faces)) == len(fine_points)


def test_the_nested_gel_bottom_has_its_net_on_the_fine_box_and_its_nodes_elsewhere() -> None:
    """The transition layout's bottom meets its coarser levels at hanging nodes: its
    fine box (``gel_contact``) carries the control net, every other bottom node is a
    point of its own at the node, each node once, the weights the bottom's area."""
    model = build_model_3d(Config().with_updates(SMALL_3D))
    points, faces = model.mesh.points, model.mesh.faces
    bottom, box = faces["gel_bottom"], faces["gel_contact"]
    assert not is_conforming(bottom) and is_conforming(box)
    pair = model.contacts["gel-glass"]
    assert isinstance(pair, SampledPlaneContact)
    s = pair.surface
    assert sorted(s.node_point.tolist()) == np.unique(bottom).tolist()
    assert pair.coupled_dofs().tolist() == (3 * np.unique(bottom) + 2).tolist()
    # The bottom is flat: 3 x 3 and 4 x 4 Gauss points integrate its faces exactly.
    assert s.weight.sum() == pytest.approx(_area(points, bottom, 4), rel=1e-12)
    net = face_bernstein_samples(points, box)
    assert np.array_equal(s.point_shape[: len(net)], net.point_shape)
    assert np.array_equal(s.point_nodes[: len(net)], net.point_nodes)
    # A node of the box's border adds its share of the coarse faces to its point.
    assert s.weight[: len(net)].sum() > net.weight.sum()
    own = s.point_nodes[len(net) :]
    assert np.all(own == s.node_point[len(net) :, None])
    shape = s.point_shape[len(net) :]
    assert np.all(shape[:, 0] == 1.0) and shape.sum() == len(own)
    assert not np.isin(own[:, 0], np.unique(box)).any()
    assert np.allclose(s.positions(points)[len(net) :], points[own[:, 0]], atol=0.0)


def test_a_dip_of_the_fine_box_is_seen_at_its_control_points() -> None:
    """The nested gel's bottom with one fine face's edge bent down: the control net
    sees the dip between its nodes, which the nodal points (the bottom's glass before)
    do not."""
    model = build_model_3d(Config().with_updates(SMALL_3D))
    points, faces = model.mesh.points.copy(), model.mesh.faces
    points[:, 2] -= points[:, 2][np.unique(faces["gel_bottom"])].min()  # on the glass
    face = faces["gel_contact"][0]
    rise = 0.01
    points[face[[1, 2, 5]], 2] += rise  # nodes along one edge: z = 0, 0, rise
    samples = face_bernstein_samples(points, faces["gel_bottom"], net=faces["gel_contact"])
    nodal = face_points(points, faces["gel_bottom"])
    assert points[nodal.nodes, 2].min() == 0.0
    held = SampledPlaneContact("g", samples, np.ones(len(samples)), axis=2, dim=3)
    assert held.gaps(points).min() < -rise / 4


def test_a_conforming_gel_bottom_is_all_net() -> None:
    """The tensor layout's bottom has no hanging nodes: every face carries the net."""
    model = build_model_3d(Config().with_updates({**SMALL_3D, "mesh.gel_layout": "tensor"}))
    bottom = model.mesh.faces["gel_bottom"]
    assert is_conforming(bottom)
    pair = model.contacts["gel-glass"]
    assert isinstance(pair, SampledPlaneContact)
    whole = face_bernstein_samples(model.mesh.points, bottom)
    assert np.array_equal(pair.surface.point_shape, whole.point_shape)
    nodes = build_model_3d(Config().with_updates({**SMALL_3D, "contact.glass": "nodes"})).contacts[
        "gel-glass"
    ]
    assert type(nodes) is PlaneContact3D


def test_a_net_that_is_not_part_of_the_surface_is_refused() -> None:
    points, faces = _patch(2)
    other = faces[:1] + 100
    with pytest.raises(ValueError, match="faces of the surface"):
        face_bernstein_samples(points, faces, net=other)
