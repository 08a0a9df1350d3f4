"""The 3D cortex layer (:func:`confiner.mesh._cortex_3d.with_cortex_3d`): its volume,
its conformity with the interior, its boundaries and the configuration that asks for it."""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config
from confiner._errors import ConfigError
from confiner.fem import HEX27, Region
from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d
from confiner.mesh._cortex_3d import with_cortex_3d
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


def test_bad_cortex_layers_are_refused() -> None:
    from confiner.mesh._hemisphere import hemisphere_octant_grids
    from confiner.mesh._hex_block import merge_hex_blocks

    points, cells = merge_hex_blocks(hemisphere_octant_grids(R, 1, 1, 0.45))
    with pytest.raises(ValueError, match="thickness must be in"):
        with_cortex_3d(points, cells, R, R)
    with pytest.raises(ValueError, match="layers must be"):
        with_cortex_3d(points, cells, R, 0.01, layers=1)
    with pytest.raises(ValueError, match="no cell faces on the sphere"):
        with_cortex_3d(points, cells, 2 * R, 0.01)
    with pytest.raises(ValueError, match="the hemisphere and the sphere only"):
        build_confiner_mesh_3d(
            MeshSpec3D(cell_core=1, cell_shell=1, gel_size=0.5),
            cortex_thickness=0.01, cell_aspect=1.5, **SMALL_GEL,
        )  # fmt: skip


def test_the_3d_cortex_shell_configuration() -> None:
    """``cell.model = cortex_shell`` with ``model.kinematics = 3d`` builds the two cell
    bodies (a fluid interior with its volume penalty, a tension with its surface energy
    and the volume penalty); what 3D does not have (a cortex on a cap or an elongated
    cell) is a ConfigError naming the key."""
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
    for key, value in (
        ("geometry.cell_height", 0.4),
        ("geometry.cell_aspect", 1.5),
    ):
        with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
            build_model(Config().with_updates({**small, key: value}))
