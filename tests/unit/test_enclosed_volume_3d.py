"""The 3D enclosed volume (seed eq. 33 on quad9 faces): values against the bodies'
Gauss-point volumes, derivatives against central finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config
from confiner.fem import HEX27, Region, SolidBody, ThreeD
from confiner.fem._enclosed_volume_3d import EnclosedVolume3D, closed_boundary_faces
from confiner.fem._hex27 import FACE_NODES
from confiner.materials import NeoHooke
from confiner.model._build3d import build_model_3d

from .test_hex27 import distorted_cube


def _cube():  # type: ignore[no-untyped-def]
    points, cells = distorted_cube(n=2, seed=3)
    faces = closed_boundary_faces(cells[:, FACE_NODES].reshape(-1, 9))
    body = SolidBody(Region(points, cells, HEX27), ThreeD(), NeoHooke.from_youngs(1.0, 0.3))
    return points, faces, body


def test_the_closed_boundary_is_the_outside() -> None:
    points, faces, _ = _cube()
    assert faces.shape == (24, 9)  # 2 x 2 faces on each of the six sides
    assert np.all(np.any(np.isclose(points[faces], 0) | np.isclose(points[faces], 1), axis=2))


@pytest.mark.parametrize("component", [0, 1, 2])
def test_volume_equals_the_gauss_point_volume_at_a_large_deformation(component: int) -> None:
    """Any coordinate's field gives the same V; the 3 x 3 rule is exact, so V equals the
    hex27 body's Gauss-point volume to round-off (the cube's interior is distorted)."""
    points, faces, body = _cube()
    volume = EnclosedVolume3D(points, faces, component)
    assert volume.volume(np.zeros(points.size)) == pytest.approx(1.0, abs=1e-14)
    u = 0.05 * np.random.default_rng(0).standard_normal(points.size)
    assert abs(body.volume(u) - 1.0) > 0.01
    assert volume.volume(u) == pytest.approx(body.volume(u), abs=1e-13)


@pytest.mark.parametrize("component", [0, 2])
def test_gradient_and_hessian_match_central_differences(component: int) -> None:
    points, faces, _ = _cube()
    volume = EnclosedVolume3D(points, faces, component)
    rng = np.random.default_rng(1)
    u = 0.05 * rng.standard_normal(points.size)
    g = volume.gradient(u)
    H = np.zeros((points.size, points.size))
    for dofs, block in zip(volume.dofs, volume.face_hessians(u), strict=True):
        H[np.ix_(dofs, dofs)] += block
    assert np.abs(H - H.T).max() == 0.0
    h = 1e-6
    for _ in range(6):
        d = rng.standard_normal(points.size)
        fd = (volume.volume(u + h * d) - volume.volume(u - h * d)) / (2 * h)
        assert fd == pytest.approx(g @ d, rel=1e-8)
        fd_g = (volume.gradient(u + h * d) - volume.gradient(u - h * d)) / (2 * h)
        assert np.abs(H @ d - fd_g).max() < 1e-8 * np.abs(fd_g).max()


def test_component_is_checked() -> None:
    points, faces, _ = _cube()
    with pytest.raises(ValueError, match="component"):
        EnclosedVolume3D(points, faces, 3)


@pytest.mark.parametrize("symmetry", ["quarter", "half"])
def test_the_models_volumes_leave_out_only_what_adds_nothing(symmetry: str) -> None:
    """The 3D model's cell volume (its free surface only) and gel volume (bottom, top,
    outer sides) equal the bodies' Gauss-point volumes at a random admissible state:
    the glass base, the symmetry planes and the hanging nodes as the model holds them."""
    config = Config().with_updates(
        {
            "model.kinematics": "3d",
            "mesh.preset": "coarse",
            "mesh.refinement": 0.5,
            "geometry.gel_height": 2.0,
            "geometry.gel_radius": 2.0,
            "geometry.symmetry": symmetry,
            "cell.volume_penalty": 10.0,
            "gel.volume_penalty": 1.0,
        }
    )
    model = build_model_3d(config)
    problem = model.problem
    assert problem.constraints is not None  # the nested gel's hanging nodes
    q = 0.02 * np.random.default_rng(2).standard_normal(problem.n_free)
    u = problem.displacement(q, 0.1)
    for term in problem.terms:
        body = model.bodies[term.name]
        assert term.reference_volume == pytest.approx(body.reference_volume(), rel=1e-13)
        assert term.volume.volume(u) == pytest.approx(body.volume(u), rel=1e-12)
        assert abs(body.volume(u) / body.reference_volume() - 1.0) > 1e-3
