"""The nested 3D gel: levels, hanging nodes and their interpolation, mesh validity."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from confiner.fem import HEX27, Region
from confiner.mesh import MESH_PRESETS_3D, TENSOR_PRESETS_3D, build_confiner_mesh_3d
from confiner.mesh._nested_gel import nested_boxes, nested_gel

BOTTOM, HEIGHT, WIDTH = 0.5, 3.0, 4.0


@pytest.fixture(scope="module")
def gel():  # type: ignore[no-untyped-def]
    return nested_gel(BOTTOM, HEIGHT, WIDTH, 0.125, 0.5, 0.25, layers=2)


def test_levels_double_and_every_box_is_aligned_with_the_next_size() -> None:
    boxes = nested_boxes(WIDTH, HEIGHT, 0.125, 0.5, 0.25, 2, 8.0)
    sizes = [h for h, _, _ in boxes]
    assert sizes == [0.125 * 2**k for k in range(len(boxes))]
    for h, a, d in boxes:
        assert a / (2 * h) == pytest.approx(round(a / (2 * h)), abs=1e-12)
        assert d / (2 * h) == pytest.approx(round(d / (2 * h)), abs=1e-12)
    for (_h0, a0, d0), (h1, a1, d1) in itertools.pairwise(boxes):
        assert a1 - a0 >= 2 * h1 - 1e-12 and d1 - d0 >= 2 * h1 - 1e-12


def test_no_room_for_the_fine_box_is_an_error() -> None:
    with pytest.raises(ValueError, match="leaves no room"):
        nested_boxes(0.6, 3.0, 0.125, 1.0, 0.25, 2, 8.0)


def test_the_elements_fill_the_box_exactly_with_positive_jacobians(gel) -> None:  # type: ignore[no-untyped-def]
    region = Region(gel.points, gel.cells, HEX27)
    volume = float((region.det * region.weights).sum())
    assert volume == pytest.approx(WIDTH**2 * HEIGHT, rel=1e-12)
    assert (gel.cells >= 0).all() and len(np.unique(gel.cells)) == len(gel.points)


def test_hanging_nodes_follow_their_coarse_face_exactly(gel) -> None:  # type: ignore[no-untyped-def]
    """Rows sum to 1, reproduce the coordinates, and reproduce any biquadratic field
    of the face's plane: the fine faces then carry the coarse face's field."""
    h = gel.hanging
    assert len(h) > 0
    assert not np.isin(h.masters[h.weights != 0], h.nodes).any()
    assert np.abs(h.weights.sum(axis=1) - 1.0).max() < 1e-14
    X = gel.points
    assert np.abs(np.einsum("sm,smi->si", h.weights, X[h.masters]) - X[h.nodes]).max() < 1e-14

    def field(p: np.ndarray) -> np.ndarray:  # quadratic in every coordinate pair
        x, y, z = p[..., 0], p[..., 1], p[..., 2]
        return 0.3 * x**2 - 0.7 * x * y + 1.1 * y**2 + 0.4 * y * z - 0.2 * z**2 + x * z + 0.5

    # Each hanging node lies on a plane x, y or z = const of its face: the field is
    # biquadratic there, so the interpolation is exact.
    interp = np.einsum("sm,sm->s", h.weights, field(X[h.masters]))
    assert np.abs(interp - field(X[h.nodes])).max() < 1e-12
    # A hanging node is shared by fine elements only: no coarse element has it.
    coarse = gel.cells[gel.level == gel.level.max()]
    assert not np.isin(h.nodes, coarse).any()


def test_fewer_elements_than_the_tensor_grid_of_the_same_fine_size() -> None:
    common = {"gel_height": 39.0, "gel_half_width": 50.0}
    nested = build_confiner_mesh_3d(MESH_PRESETS_3D["default"], **common)
    tensor_spec = TENSOR_PRESETS_3D["default"].refined(2.0)  # the same 0.0625 at the cell
    assert nested.gel_layout == "transition"
    n_nested = len(nested.regions["gel"])
    gel_size = MESH_PRESETS_3D["default"].gel_size
    assert tensor_spec.gel_size == pytest.approx(gel_size)
    # The tensor grid of that fine size (counted, not built: it has ~50k elements).
    from confiner.mesh._confiner_mesh3d import _gel_grid

    grid = _gel_grid(tensor_spec, 0.5, 39.0, 50.0)
    n_tensor = np.prod([(n - 1) // 2 for n in grid.shape[:3]])
    assert n_nested < n_tensor / 10


@pytest.mark.parametrize("symmetry", ["quarter", "half", "none"])
def test_mirrored_models_keep_their_hanging_nodes(symmetry: str) -> None:
    mesh = build_confiner_mesh_3d(
        MESH_PRESETS_3D["coarse"], symmetry=symmetry, gel_height=3.0, gel_half_width=4.0
    )
    h = mesh.hanging
    assert h is not None and mesh.gel_layout == "transition"
    X = mesh.points
    assert np.abs(np.einsum("sm,smi->si", h.weights, X[h.masters]) - X[h.nodes]).max() < 1e-14
    quarter = build_confiner_mesh_3d(
        MESH_PRESETS_3D["coarse"], symmetry="quarter", gel_height=3.0, gel_half_width=4.0
    )
    assert quarter.hanging is not None
    # Mirroring doubles (quadruples) the hanging nodes, less those on the mirror planes.
    factor = {"quarter": 1, "half": 2, "none": 4}[symmetry]
    assert len(h) <= factor * len(quarter.hanging)
    assert len(h) > (factor - 0.5) * len(quarter.hanging) if factor > 1 else True
    Region(mesh.points, mesh.regions["gel"], HEX27)  # positive Jacobians (raises otherwise)
    # The gel-cell master is the fine box's bottom: one structured grid.
    contact = mesh.faces["gel_contact"]
    assert 0 < len(contact) < len(mesh.faces["gel_bottom"])


def test_a_narrow_gel_box_falls_back_to_the_tensor_grid() -> None:
    mesh = build_confiner_mesh_3d(MESH_PRESETS_3D["coarse"], gel_height=3.0, gel_half_width=0.75)
    assert mesh.gel_layout == "tensor" and mesh.hanging is None
