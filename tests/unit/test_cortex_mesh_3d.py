"""The 3D cortex layer (:func:`confiner.mesh._cortex_3d.with_cortex_3d`): its volume,
its conformity with the interior, its boundaries and the configuration that asks for it."""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config
from confiner._errors import ConfigError
from confiner.fem import HEX27, Region
from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d
from confiner.mesh._cortex_3d import CortexThicknessError, with_cortex_3d
from confiner.mesh._ellipsoid import Ellipsoid
from confiner.model import build_model
from tests.conftest import SMALL_3D
from tests.unit.test_mesh_3d import assert_conforming

R = 0.5
SMALL_GEL = {"gel_height": 1.0, "gel_half_width": 1.0}


def _volume(points: np.ndarray, cells: np.ndarray) -> float:
    region = Region(points, cells, HEX27)
    assert region.det.min() > 0.0
    return float(np.sum(region.det * region.weights))


@pytest.mark.parametrize(("core", "shell", "symmetry"), [(2, 2, "quarter"), (4, 3, "half")])
def test_the_cortex_and_the_interior_fill_the_cell_exactly(
    core: int, shell: int, symmetry: str
) -> None:
    """The interior is the cell scaled by s = (R - t) / R, so its volume is s^3 V; the
    layer is x = rho(zeta) g(xi, eta) on each surface face (rho linear along the ray), a
    cone's shell whose Gauss volume is exact: together they are the cell's own mesh
    volume V to round-off (not the sphere's, which the quad9 faces approximate)."""
    t = 0.013
    spec = MeshSpec3D(cell_core=core, cell_shell=shell, gel_size=0.5, rim_split=True)
    plain = build_confiner_mesh_3d(spec, symmetry=symmetry, **SMALL_GEL)
    shell_mesh = build_confiner_mesh_3d(spec, symmetry=symmetry, cortex_thickness=t, **SMALL_GEL)
    assert shell_mesh.cell_regions == ("cortex", "interior")
    whole = _volume(plain.points, plain.regions["cell"])
    interior = _volume(shell_mesh.points, shell_mesh.regions["interior"])
    cortex = _volume(shell_mesh.points, shell_mesh.regions["cortex"])
    s = (R - t) / R
    assert interior == pytest.approx(s**3 * whole, rel=1e-12)
    assert cortex + interior == pytest.approx(whole, rel=1e-12)
    # The layer: two elements through the thickness on every surface face.
    assert len(shell_mesh.regions["cortex"]) == 2 * len(plain.faces["cell_surface"])
    # The free surface, the base's outline and the gel are those of the plain mesh.
    surface = shell_mesh.points[shell_mesh.faces["cell_surface"]]
    assert np.allclose(surface, plain.points[plain.faces["cell_surface"]], atol=1e-15)
    gel = shell_mesh.points[shell_mesh.regions["gel"]]
    assert np.array_equal(gel, plain.points[plain.regions["gel"]])


def test_the_layer_is_bonded_to_the_interior_and_the_cell_conforming() -> None:
    """Every face of the cortex-shell cell is shared by two elements or lies on the free
    surface, the glass or a symmetry plane; the layer's inner faces are the interior's
    surface faces (on the sphere of radius R - t), node for node; its foot is on the
    glass; the layer's nodes are equally spaced along the rays."""
    t = 0.02
    spec = MeshSpec3D(cell_core=2, cell_shell=2, gel_size=0.5, rim_split=True)
    mesh = build_confiner_mesh_3d(spec, cortex_thickness=t, **SMALL_GEL)
    p = mesh.points
    assert_conforming(p, np.concatenate([mesh.regions["cortex"], mesh.regions["interior"]]))
    cortex_nodes = np.unique(mesh.regions["cortex"])
    interior_nodes = np.unique(mesh.regions["interior"])
    shared = np.intersect1d(cortex_nodes, interior_nodes)
    assert np.allclose(np.linalg.norm(p[shared], axis=1), R - t)
    radii = np.linalg.norm(p[cortex_nodes], axis=1)
    levels = R - t + t * np.arange(5) / 4
    assert np.allclose(np.min(np.abs(radii[:, None] - levels), axis=1), 0.0, atol=1e-12)
    foot = np.intersect1d(cortex_nodes, mesh.boundaries["cell_base"])
    assert len(np.unique(np.round(np.linalg.norm(p[foot], axis=1), 12))) == 5
    region = Region(p, mesh.regions["cortex"], HEX27)
    quality = region.sample_det.min(axis=1) / region.sample_det.max(axis=1)
    assert quality.min() > 0.1


@pytest.mark.parametrize(
    ("height", "aspect", "t"), [(0.3, 1.0, 0.05), (0.5, 2.0, 0.013), (0.25, 3.0, 0.05)]
)
def test_the_layer_on_a_cap_and_an_elongated_cell(height: float, aspect: float, t: float) -> None:
    """The cortex on a cap and on the elongated cell (and both): the interior's
    surface nodes lie at the normal depth t below the free surface (the parallel
    surface, by the ellipsoid's closest points to 1e-13 and a brute-force minimisation
    to 1e-9), the layer's nodes equally spaced on the rays from the base's centre, its
    foot on the glass, every element valid, and interior and layer fill the cell's
    own mesh volume to round-off."""
    from tests.unit.test_ellipsoid import brute_force_depth

    spec = MeshSpec3D(cell_core=2, cell_shell=2, gel_size=0.5, rim_split=True)
    shape = {"cell_height": height, "cell_aspect": aspect, **SMALL_GEL}
    plain = build_confiner_mesh_3d(spec, **shape)
    mesh = build_confiner_mesh_3d(spec, cortex_thickness=t, **shape)
    p = mesh.points
    rc = 0.5 * (R * R + height * height) / height
    stretch = np.array([np.sqrt(aspect), 1.0 / np.sqrt(aspect), 1.0])
    surface = Ellipsoid.sphere(rc, height - rc).stretched(stretch)
    cortex_nodes = np.unique(mesh.regions["cortex"])
    inner = np.intersect1d(cortex_nodes, np.unique(mesh.regions["interior"]))
    depth, _ = surface.closest_points(p[inner])
    assert np.allclose(depth, t, atol=1e-13)
    for node in inner[:: max(1, len(inner) // 4)]:
        assert brute_force_depth(surface, p[node]) == pytest.approx(t, abs=1e-9)
    # Each surface node's ray: five equally spaced nodes from the interior to the surface.
    outer = mesh.faces["cell_surface"].ravel()
    directions = p[outer] / np.linalg.norm(p[outer], axis=1, keepdims=True)
    on_ray = np.linalg.norm(np.cross(p[cortex_nodes][:, None], directions[None]), axis=2) < 1e-12
    counts = on_ray.sum(axis=0)
    assert counts.min() == 5
    foot = np.intersect1d(cortex_nodes, mesh.boundaries["cell_base"])
    assert len(foot) > 0 and np.all(p[foot, 2] == 0.0)
    for part in ("cortex", "interior"):
        region = Region(p, mesh.regions[part], HEX27)
        assert region.sample_det.min() > 0.0
    whole = _volume(plain.points, plain.regions["cell"])
    parts = _volume(p, mesh.regions["interior"]) + _volume(p, mesh.regions["cortex"])
    assert parts == pytest.approx(whole, rel=1e-12)
    surface = mesh.points[mesh.faces["cell_surface"]]
    assert np.array_equal(surface, plain.points[plain.faces["cell_surface"]])


@pytest.mark.parametrize("shape", [{"cell_height": 0.5 - 1e-9}, {"cell_aspect": 1.0 + 1e-9}])
def test_the_layer_on_a_nearly_round_cell_is_the_hemispheres(shape: dict[str, float]) -> None:
    """The limits: a cap of height 0.5 - 1e-9 (the rays from the base's centre to a
    sphere centred 1e-9 below it) and an aspect of 1 + 1e-9 (the ellipsoid's Newton
    crossings, not the sphere's closed form) give the hemisphere's layer, the scaling
    by (R - t) / R, to 1e-8 D0 at every node."""
    spec = MeshSpec3D(cell_core=2, cell_shell=2, gel_size=0.5, rim_split=True)
    hemisphere = build_confiner_mesh_3d(spec, cortex_thickness=0.02, **SMALL_GEL)
    near = build_confiner_mesh_3d(spec, cortex_thickness=0.02, **shape, **SMALL_GEL)
    assert np.array_equal(hemisphere.regions["cortex"], near.regions["cortex"])
    assert np.max(np.abs(near.points - hemisphere.points)) < 1e-8
    interior = np.unique(hemisphere.regions["interior"])
    inner_surface = np.intersect1d(interior, np.unique(hemisphere.regions["cortex"]))
    radii = np.linalg.norm(hemisphere.points[inner_surface], axis=1)
    assert np.allclose(radii, R - 0.02, atol=1e-15)


def test_bad_cortex_layers_are_refused() -> None:
    from confiner.mesh._hemisphere import hemisphere_octant_grids
    from confiner.mesh._hex_block import merge_hex_blocks

    points, cells = merge_hex_blocks(hemisphere_octant_grids(R, 1, 1, 0.45))
    with pytest.raises(ValueError, match=r"does not fit this cell: it must be in \(0, 0\.5\)"):
        with_cortex_3d(points, cells, Ellipsoid.sphere(R), R)
    with pytest.raises(ValueError, match="layers must be"):
        with_cortex_3d(points, cells, Ellipsoid.sphere(R), 0.01, layers=1)
    with pytest.raises(ValueError, match="no cell faces on the surface"):
        with_cortex_3d(points, cells, Ellipsoid.sphere(2 * R), 0.01)
    # A cap's room is its height (the base's centre's depth); an elongated cell's is
    # its surface's smallest radius of curvature, (R / sqrt 3)^2 / (R sqrt 3) at aspect 3.
    spec = MeshSpec3D(cell_core=1, cell_shell=1, gel_size=0.5)
    with pytest.raises(ValueError, match=r"must be in \(0, 0\.25\)"):
        build_confiner_mesh_3d(spec, cortex_thickness=0.25, cell_height=0.25, **SMALL_GEL)
    with pytest.raises(CortexThicknessError, match=r"must be in \(0, 0\.0962\)"):
        build_confiner_mesh_3d(spec, cortex_thickness=0.1, cell_aspect=3.0, **SMALL_GEL)


def test_the_3d_cortex_shell_configuration() -> None:
    """``cell.model = cortex_shell`` with ``model.kinematics = 3d`` builds the two cell
    bodies (a fluid interior with its volume penalty, a tension with its surface energy
    and the volume penalty), on the hemisphere, a cap and an elongated cell."""
    small = {**SMALL_3D, "cell.model": "cortex_shell"}
    model = build_model(Config().with_updates(small))
    assert sorted(model.bodies) == ["cortex", "gel", "interior"]
    assert [b.name for b in model.cell_bodies] == ["cortex", "interior"]
    assert model.problem.terms == []
    fluid = build_model(Config().with_updates({**small, "cell.interior": "fluid"}))
    assert [term.name for term in fluid.problem.terms] == ["interior"]
    u = np.zeros(fluid.problem.points.size)
    assert fluid.problem.terms[0].volume_ratio(u) == pytest.approx(1.0, abs=1e-14)
    tension = build_model(Config().with_updates({**small, "cell.cortex_tension": 0.01}))
    assert [term.name for term in tension.problem.terms] == ["cortex tension", "interior"]
    # A cap and an elongated cell take a cortex too; one thicker than the cell's
    # room is a ConfigError naming the key.
    for key, value in (("geometry.cell_height", 0.4), ("geometry.cell_aspect", 1.5)):
        model = build_model(Config().with_updates({**small, key: value}))
        assert sorted(model.bodies) == ["cortex", "gel", "interior"]
    too_thick = {**small, "geometry.cell_aspect": 3.0, "cell.cortex_thickness": 0.1}
    with pytest.raises(ConfigError, match=r"cell\.cortex_thickness = 0\.1: cortex thickness"):
        build_model(Config().with_updates(too_thick))
