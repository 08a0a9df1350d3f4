"""The gel's transition layout: conforming, convex, graded, and the tensor grid as fallback."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from confiner.mesh import MESH_PRESETS, MeshSpec, build_confiner_mesh
from confiner.mesh._transition import TEMPLATE, quads_to_quad9, transition_gel_corners

# (spec, gel_radius, gel_height): default and its verification family, the seed-sized
# and coarse presets, the tests' 10 x 10 slab and slabs too small for every ring.
CASES = [
    (MeshSpec(), 50.0, 39.0),
    (MeshSpec().refined(0.75), 50.0, 39.0),
    (MeshSpec().refined(1.25), 50.0, 39.0),
    (MeshSpec().refined(1.5), 50.0, 39.0),
    (MESH_PRESETS["seed"], 50.0, 39.0),
    (MESH_PRESETS["coarse"], 10.0, 10.0),
    (MeshSpec(), 3.0, 2.0),
    (MeshSpec(), 2.0, 0.7),
]


def _corner_angles(points: np.ndarray, cells: np.ndarray) -> np.ndarray:
    c = points[cells[:, :4]]
    prev, nxt = np.roll(c, 1, axis=1) - c, np.roll(c, -1, axis=1) - c
    cross = nxt[..., 0] * prev[..., 1] - nxt[..., 1] * prev[..., 0]
    return np.degrees(np.arctan2(cross, np.sum(prev * nxt, axis=-1)))


@pytest.mark.parametrize(("spec", "radius", "height"), CASES)
def test_gel_mesh_is_conforming_convex_and_fills_the_slab(spec, radius, height):
    mesh = build_confiner_mesh(spec, gel_radius=radius, gel_height=height)
    p, cells = mesh.points, mesh.gel_cells
    # Every element convex and counter-clockwise: corner angles in (0, 180) degrees.
    angles = _corner_angles(p, cells)
    assert angles.min() > 30.0 and angles.max() < 150.0
    # Straight-sided quad9: mid-edge nodes halfway, centre at the corners' mean.
    c = p[cells[:, :4]]
    assert np.allclose(p[cells[:, 4:8]], 0.5 * (c + np.roll(c, -1, axis=1)), atol=1e-12)
    assert np.allclose(p[cells[:, 8]], c.mean(axis=1), atol=1e-12)
    # Areas sum to the slab's: no gap, no overlap.
    x, y = c[..., 0], c[..., 1]
    area = 0.5 * np.sum(x * np.roll(y, -1, 1) - np.roll(x, -1, 1) * y, axis=1)
    assert area.sum() == pytest.approx(radius * height, rel=1e-12)
    # Conforming: each edge (with its mid node) shared by two elements, or on the boundary.
    sides = ((0, 1), (1, 2), (2, 3), (3, 0))
    keys = np.sort(np.concatenate([cells[:, list(s)] for s in sides]), axis=1)
    uniq, count = np.unique(keys, axis=0, return_counts=True)
    assert count.max() == 2
    bottom = p[mesh.gel_bottom, 1].min()
    ends = p[uniq[count == 1]]
    on_side = (
        (np.abs(ends[..., 0]) < 1e-9)
        | (np.abs(ends[..., 0] - radius) < 1e-9)
        | (np.abs(ends[..., 1] - bottom) < 1e-9)
        | (np.abs(ends[..., 1] - bottom - height) < 1e-9)
    )
    assert on_side.all(axis=1).all()
    # Boundary lists: ordered, alternating corner and mid nodes, on their sides.
    b = p[mesh.gel_bottom]
    assert np.all(np.diff(b[:, 0]) > 0) and np.allclose(b[:, 1], bottom)
    assert len(mesh.gel_bottom) % 2 == 1
    assert p[mesh.gel_top, 1] == pytest.approx(np.full(len(mesh.gel_top), bottom + height))
    assert np.allclose(p[mesh.gel_axis, 0], 0.0) and np.allclose(p[mesh.gel_outer, 0], radius)
    n_boundary_edges = (len(mesh.gel_bottom) + len(mesh.gel_top) + len(mesh.gel_axis)
                        + len(mesh.gel_outer) - 4) // 2  # fmt: skip
    assert n_boundary_edges == np.count_nonzero(count == 1)


def test_fine_region_is_uniform_and_rings_coarsen_by_three():
    spec = MeshSpec()
    mesh = build_confiner_mesh(spec)
    p = mesh.points
    b = p[mesh.gel_bottom[::2], 0]  # corner nodes along the gel bottom
    sizes = np.diff(b)
    fine = b[1:] <= 1.44 + 1e-9
    assert np.allclose(sizes[fine], spec.gel_size)  # 36 elements of 0.04 up to r = 1.44
    assert np.count_nonzero(fine) == 36
    coarser = np.unique(np.round(sizes[~fine] / spec.gel_size, 6))
    assert coarser[:4].tolist() == [3.0, 9.0, 27.0, 81.0]  # one size per ring
    # Several times fewer elements than the tensor grid of the same spec.
    tensor = build_confiner_mesh(dataclasses.replace(spec, gel_layout="tensor"))
    assert len(mesh.gel_cells) < 0.4 * len(tensor.gel_cells)


def test_falls_back_to_the_tensor_grid_where_the_fine_region_does_not_fit():
    spec = MeshSpec()
    thin = build_confiner_mesh(spec, gel_height=0.3, gel_radius=5.0)
    tensor = build_confiner_mesh(dataclasses.replace(spec, gel_layout="tensor"),
                                 gel_height=0.3, gel_radius=5.0)  # fmt: skip
    assert np.array_equal(thin.gel_cells, tensor.gel_cells)
    assert np.array_equal(thin.points, tensor.points)
    assert transition_gel_corners(5.0, 0.3, 0.04, 1.4, 0.5, 6.0, 1.35) is None


def test_template_quads_tile_the_square_and_merge_into_nine_node_elements():
    corners = TEMPLATE[None] * 3.0  # one template of side 3
    quads = corners.reshape(-1, 4, 2)
    points, cells = quads_to_quad9(quads)
    assert cells.shape == (4, 9)
    # 8 corners + 11 edges + 4 centres: shared edges give shared mid nodes.
    assert len(points) == 8 + 11 + 4
    x, y = quads[..., 0], quads[..., 1]
    area = 0.5 * np.sum(x * np.roll(y, -1, 1) - np.roll(x, -1, 1) * y, axis=1)
    assert np.all(area > 0) and area.sum() == pytest.approx(9.0)


def test_invalid_layout_is_rejected():
    with pytest.raises(ValueError, match="gel_layout"):
        MeshSpec(gel_layout="octree")
