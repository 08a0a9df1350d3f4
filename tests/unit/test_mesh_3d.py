"""The 3D confiner mesh: the cube-sphere hemisphere, the gel box, the symmetry models."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem import HEX27, Region
from confiner.fem._hex27 import FACE_NODES
from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d

R = 0.5
SMALL_GEL = {"gel_height": 2.0, "gel_half_width": 2.0}


def _face_areas_and_normals(points: np.ndarray, faces: np.ndarray) -> tuple[float, np.ndarray]:
    """Area (3x3 Gauss) of quad9 faces and the unit normal at each face centre."""
    s, w = np.polynomial.legendre.leggauss(3)
    st = np.array([(a, b) for a in s for b in s])
    wt = np.outer(w, w).ravel()
    _, dN = HEX27.facet_shape_functions(st)
    x = points[faces]  # (F, 9, 3)
    t1 = np.einsum("qa,fai->fqi", dN[:, :, 0], x)
    t2 = np.einsum("qa,fai->fqi", dN[:, :, 1], x)
    n = np.cross(t1, t2)
    area = float(np.sum(np.linalg.norm(n, axis=-1) * wt))
    _, dNc = HEX27.facet_shape_functions(np.zeros((1, 2)))
    nc = np.cross(np.einsum("a,fai->fi", dNc[0, :, 0], x), np.einsum("a,fai->fi", dNc[0, :, 1], x))
    return area, nc / np.linalg.norm(nc, axis=1, keepdims=True)


def assert_conforming(
    points: np.ndarray,
    cells: np.ndarray,
    centre_z: float = 0.0,
    planes: tuple[int, ...] = (0, 1, 2),
) -> None:
    """Each face of ``cells`` is shared by two elements or lies on the sphere of radius R
    centred on the axis at height ``centre_z``, or on one of the coordinate ``planes``."""
    faces = np.sort(cells[:, FACE_NODES].reshape(-1, 9), axis=1)
    unique, count = np.unique(faces, axis=0, return_counts=True)
    assert count.max() == 2
    x, y, z = points[unique[count == 1]].transpose(2, 0, 1)
    outer = np.all(np.abs(np.sqrt(x * x + y * y + (z - centre_z) ** 2) - R) < 1e-9, axis=1)
    on_plane = [np.all(np.abs(c) < 1e-12, axis=1) for k, c in enumerate((x, y, z)) if k in planes]
    assert np.all(np.logical_or.reduce([outer, *on_plane]))


@pytest.mark.parametrize("rim_split", [False, True])
def test_hemisphere_volume_converges_at_fourth_order(record, rim_split: bool) -> None:
    """The quarter hemisphere's volume against pi R^3 / 6: the quadratic geometry's
    error falls like h^4 (fitted rate), from 0.17 % at one core element; with the rim
    corner split as well."""
    exact = 2.0 * np.pi / 3.0 * R**3 / 4.0
    errors, sizes = [], []
    for k in (2, 4, 8) if rim_split else (1, 2, 4):
        spec = MeshSpec3D(
            cell_core=k, cell_shell=k, shell_ratio=1.0, gel_size=1.0, rim_split=rim_split
        )
        mesh = build_confiner_mesh_3d(spec, **SMALL_GEL)
        region = Region(mesh.points, mesh.regions["cell"], HEX27)
        errors.append(abs(np.sum(region.det * region.weights) / exact - 1.0))
        sizes.append(1.0 / k)
    rate = np.polyfit(np.log(sizes), np.log(errors), 1)[0]
    record(f"3D hemisphere (quarter) volume vs 2 pi R^3 / 3 / 4{', rim split' * rim_split}",
           f"errors {', '.join(f'{e:.1e}' for e in errors)}, rate {rate:.2f}",
           "h^4 (quadratic geometry)", "rate in [3.7, 4.3], error < 1e-5 at 4 core elements",
           "quadratic faces: surface error h^3, volume error h^4")  # fmt: skip
    assert 3.7 < rate < 4.3
    assert errors[-1] < 1e-5


@pytest.mark.parametrize(
    ("symmetry", "rim_split"),
    [("quarter", False), ("half", False), ("none", False), ("quarter", True), ("none", True)],
)
def test_mesh_is_valid_and_its_boundaries_are_where_they_belong(
    symmetry: str, rim_split: bool
) -> None:
    spec = MeshSpec3D(cell_core=2, cell_shell=2, gel_size=0.5, rim_split=rim_split)
    mesh = build_confiner_mesh_3d(spec, symmetry=symmetry, **SMALL_GEL)
    parts = {"quarter": 4, "half": 2, "none": 1}[symmetry]
    assert mesh.points.shape[1] == 3 and mesh.element == "hexahedron27"
    for name, cells in mesh.regions.items():
        region = Region(mesh.points, cells, HEX27, name=name)  # raises on a bad Jacobian
        assert region.sample_det.min() > 0.0
        quality = region.sample_det.min(axis=1) / region.sample_det.max(axis=1)
        assert quality.min() > 0.1, name
    gel = Region(mesh.points, mesh.regions["gel"], HEX27)
    assert np.sum(gel.det * gel.weights) == pytest.approx(4 * 2 * 2 * 2 / parts, rel=1e-12)
    p, b = mesh.points, mesh.boundaries
    assert np.allclose(np.linalg.norm(p[b["cell_surface"]], axis=1), R)
    assert np.allclose(p[b["cell_base"], 2], 0.0) and np.allclose(p[b["gel_bottom"], 2], R)
    assert set(b["cell_base"]).isdisjoint(b["gel_bottom"])  # separate bodies
    planes = {"quarter": {"x", "y"}, "half": {"y"}, "none": set()}[symmetry]
    assert {k[-1] for k in b if "symmetry" in k} == planes
    # Faces: outward, with the areas of the quarter/half/whole surfaces.
    area, normal = _face_areas_and_normals(p, mesh.faces["cell_surface"])
    centres = p[mesh.faces["cell_surface"][:, -1]]
    assert np.all(np.einsum("fi,fi->f", normal, centres) > 0.0)
    assert area == pytest.approx(2 * np.pi * R**2 / parts, rel=1e-3)
    area, normal = _face_areas_and_normals(p, mesh.faces["cell_base"])
    assert np.allclose(normal, [0, 0, -1]) and area == pytest.approx(np.pi * R**2 / parts, rel=1e-3)
    area, normal = _face_areas_and_normals(p, mesh.faces["gel_bottom"])
    assert np.allclose(normal, [0, 0, -1]) and area == pytest.approx(16.0 / parts, rel=1e-12)
    _, normal = _face_areas_and_normals(p, mesh.faces["gel_top"])
    assert np.allclose(normal, [0, 0, 1])


@pytest.mark.parametrize(("core", "shell"), [(2, 2), (8, 4), (5, 3), (10, 5)])
def test_the_split_rim_is_shared_by_two_elements_and_the_cell_stays_conforming(
    core: int, shell: int
) -> None:
    """With ``rim_split`` every segment of the bonded rim (r = R, z = 0) lies on two
    cell elements, not one, and the cell is still one conforming mesh: each of its
    faces is shared by two elements or lies on its surface, its base or a symmetry
    plane, and the corner's blocks meet the unsplit core and z shell node for node."""
    counts = {}
    for rim_split in (False, True):
        spec = MeshSpec3D(cell_core=core, cell_shell=shell, gel_size=0.5, rim_split=rim_split)
        mesh = build_confiner_mesh_3d(spec, **SMALL_GEL)
        p, cells = mesh.points, mesh.regions["cell"]
        assert_conforming(p, cells)
        # The rim's mid-nodes away from the symmetry planes: each on how many elements?
        r = np.hypot(p[:, 0], p[:, 1])
        rim = np.flatnonzero((np.abs(r - R) < 1e-9) & (np.abs(p[:, 2]) < 1e-12))
        counts[rim_split] = {int(np.sum(np.any(cells == node, axis=1))) for node in rim[1:-1]}
        region = Region(p, cells, HEX27)
        assert np.sum(region.det * region.weights) == pytest.approx(np.pi * R**3 / 6, rel=1e-3)
        quality = region.sample_det.min(axis=1) / region.sample_det.max(axis=1)
        # The unsplit cell's worst element is 0.16 (2 / 2) to 0.43 (10 / 5); the split
        # corner's 0.11 (2 / 2) and 0.35 (8 / 4, 10 / 5) (an odd corner tangled: -0.12)
        assert quality.min() > (0.1 if core == 2 else 0.2)
    assert counts[False] <= {1, 2}  # a mid-node on one element, a corner node on two
    assert 1 in counts[False] and min(counts[True]) == 2  # split: never on one element


def test_the_rim_corner_must_be_even_and_fit_the_shell() -> None:
    from confiner.mesh._hemisphere import hemisphere_octant_grids, rim_corner_blocks

    with pytest.raises(ValueError, match="an even number from 2 to min"):
        hemisphere_octant_grids(R, 8, 4, 0.45, rim_split=3)
    with pytest.raises(ValueError, match="an even number from 2 to min"):
        hemisphere_octant_grids(R, 8, 4, 0.45, rim_split=6)
    with pytest.raises(ValueError, match="same even number"):
        rim_corner_blocks(np.linspace(0, 1, 7), np.linspace(0, 1, 7))
    with pytest.raises(ValueError, match="rim_split needs cell_core and cell_shell >= 2"):
        MeshSpec3D(cell_core=4, cell_shell=1, rim_split=True)
    assert not MeshSpec3D(cell_core=2, cell_shell=2, rim_split=True).refined(0.5).rim_split


def test_half_and_whole_models_are_the_quarter_mirrored() -> None:
    spec = MeshSpec3D(cell_core=2, cell_shell=1, gel_size=0.5)
    quarter, half, whole = (
        build_confiner_mesh_3d(spec, symmetry=s, **SMALL_GEL) for s in ("quarter", "half", "none")
    )
    for name in ("cell", "gel"):
        assert len(half.regions[name]) == 2 * len(quarter.regions[name])
        assert len(whole.regions[name]) == 4 * len(quarter.regions[name])
    # Every node of the whole model has its mirror images in it, and the quarter's
    # nodes are the whole model's nodes with x, y >= 0.
    keys = {tuple(np.round(q, 9)) for q in whole.points}
    for sx, sy in ((-1, 1), (1, -1), (-1, -1)):
        assert all(tuple(np.round(q * [sx, sy, 1], 9)) in keys for q in whole.points[::7])
    first = whole.points[(whole.points[:, 0] > -1e-12) & (whole.points[:, 1] > -1e-12)]
    assert len(first) == len(quarter.points)


def test_bad_symmetry_and_spec_say_what_to_use() -> None:
    with pytest.raises(ValueError, match="symmetry must be one of quarter, half, none"):
        build_confiner_mesh_3d(symmetry="octant")
    with pytest.raises(ValueError, match="core_fraction must be in"):
        MeshSpec3D(core_fraction=0.7)
    with pytest.raises(ValueError, match="gel_half_width must exceed"):
        build_confiner_mesh_3d(gel_half_width=0.4)


def test_the_configuration_describes_the_3d_mesh() -> None:
    from confiner import Config
    from confiner._errors import ConfigError
    from confiner.model import config_mesh_3d

    base = Config().with_updates(
        {"mesh.preset": "coarse", "geometry.gel_height": 2.0, "geometry.gel_radius": 3.0}
    )
    quarter = config_mesh_3d(base)
    half = config_mesh_3d(base.with_updates({"geometry.symmetry": "half"}))
    assert quarter.symmetry == "quarter" and half.symmetry == "half"
    assert len(half.regions["cell"]) == 2 * len(quarter.regions["cell"])
    assert np.isclose(quarter.points[:, 0].max(), 3.0) and np.isclose(
        quarter.points[:, 2].max(), 2.5
    )
    finer = config_mesh_3d(base.with_updates({"mesh.refinement": 2.0}))
    assert len(finer.regions["cell"]) == 8 * len(quarter.regions["cell"])
    with pytest.raises(ConfigError, match=r"geometry\.symmetry = 'octant' is not one of"):
        base.with_updates({"geometry.symmetry": "octant"})
    with pytest.raises(ConfigError, match="no 3D resolution; use one of"):
        config_mesh_3d(base.with_updates({"mesh.preset": "seed"}))
    sphere = config_mesh_3d(base.with_updates({"geometry.cell_shape": "suspended_sphere"}))
    assert np.isclose(sphere.points[sphere.boundaries["gel_bottom"], 2].min(), 1.0)
    assert len(sphere.regions["cell"]) == 64  # twice the coarse hemisphere without its split
    with pytest.raises(ConfigError, match=r"h0 / D0 >= 0\.25"):
        config_mesh_3d(base.with_updates({"geometry.cell_height": 0.2}))
    cap = config_mesh_3d(base.with_updates({"geometry.cell_height": 0.3}))
    assert np.isclose(cap.points[cap.boundaries["cell_surface"], 2].max(), 0.3)
    assert np.isclose(cap.points[cap.boundaries["gel_bottom"], 2].min(), 0.3)
    # A culture's unit cell: the box's half-width is half the spacing.
    unit = config_mesh_3d(
        base.with_updates({"geometry.gel_radius": 50.0, "geometry.cell_spacing": 4.0})
    )
    assert np.isclose(np.abs(unit.points[:, :2]).max(), 2.0)
    assert Config().digest() == "96275f7f5926e7d2"  # the new key at its default


@pytest.mark.parametrize("height", [0.25, 0.3, 0.4])
def test_a_spherical_cap_is_valid_on_its_sphere_and_converges_to_its_volume(
    height: float, record
) -> None:
    """The hemisphere's mesh laid on a cap (geometry.cell_height): valid elements, the
    surface nodes on the cap's sphere, the base on the glass, the gel on the cap's top,
    the surface area 2 pi Rc h / 4 and the volume pi h (3 a^2 + h^2) / 6 / 4 (the
    quadratic geometry's error falling like h^4, as the hemisphere's)."""
    from confiner.mesh._cap import cap_radius, cap_volume

    Rc = cap_radius(height)
    errors = []
    for k in (1, 2, 4):
        spec = MeshSpec3D(cell_core=k, cell_shell=k, shell_ratio=1.0, gel_size=1.0)
        mesh = build_confiner_mesh_3d(spec, cell_height=height, **SMALL_GEL)
        region = Region(mesh.points, mesh.regions["cell"], HEX27)  # raises on a bad Jacobian
        errors.append(abs(np.sum(region.det * region.weights) / (cap_volume(height) / 4) - 1))
        if k == 2:
            quality = region.sample_det.min(axis=1) / region.sample_det.max(axis=1)
            assert quality.min() > 0.1
            p, b = mesh.points, mesh.boundaries
            centre = np.array([0.0, 0.0, height - Rc])
            assert np.allclose(np.linalg.norm(p[b["cell_surface"]] - centre, axis=1), Rc)
            assert np.allclose(p[b["cell_base"], 2], 0.0)
            assert np.allclose(p[b["gel_bottom"], 2], height)
            area, normal = _face_areas_and_normals(p, mesh.faces["cell_surface"])
            assert area == pytest.approx(2 * np.pi * Rc * height / 4, rel=1e-3)
            faces = mesh.faces["cell_surface"]
            assert np.all(np.einsum("fi,fi->f", normal, p[faces[:, -1]] - centre) > 0.0)
            _, normal = _face_areas_and_normals(p, mesh.faces["cell_base"])
            assert np.allclose(normal, [0, 0, -1])
    rate = np.polyfit(np.log([1.0, 0.5, 0.25]), np.log(errors), 1)[0]
    record(f"3D spherical cap h0 = {height} (quarter) volume vs pi h (3 a^2 + h^2) / 24",
           f"errors {', '.join(f'{e:.1e}' for e in errors)}, rate {rate:.2f}",
           "h^4 (quadratic geometry)", "rate in [3.5, 4.5], error < 1e-4 at 4 core elements",
           "the hemisphere's mesh mapped along rays, smoothly near the base's centre")  # fmt: skip
    assert 3.5 < rate < 4.5
    assert errors[-1] < 1e-4


def test_a_graded_cell_is_finer_at_the_pole_and_still_a_hemisphere() -> None:
    """``cell_grading`` > 1 (the 3D Hertz study's mesh): conforming, positive
    Jacobians, the surface on the sphere, the volume as accurate, the pole's elements
    several times smaller than the uniform mesh's."""
    exact = 2.0 * np.pi / 3.0 * R**3 / 4.0
    sizes = {}
    for grading in (1.0, 1.5):
        spec = MeshSpec3D(cell_core=6, cell_shell=3, gel_size=0.5, cell_grading=grading)
        mesh = build_confiner_mesh_3d(spec, **SMALL_GEL)
        region = Region(mesh.points, mesh.regions["cell"], HEX27)  # raises on a bad Jacobian
        assert abs(np.sum(region.det * region.weights) / exact - 1.0) < 1e-4
        surface = mesh.points[mesh.boundaries["cell_surface"]]
        assert np.allclose(np.linalg.norm(surface, axis=1), R)
        near_pole = surface[surface[:, 2] > 0.0]
        radial = np.sort(np.hypot(near_pole[:, 0], near_pole[:, 1]))
        sizes[grading] = radial[radial > 1e-12][0]  # the first node off the axis
    assert sizes[1.5] < 0.4 * sizes[1.0]


def test_the_resting_sphere_is_the_hemisphere_and_its_mirror_image() -> None:
    """``cell_shape = "suspended_sphere"``: the sphere of diameter 1 on the glass at its
    south pole; its volume converges like the hemisphere's (twice it, exactly, on the
    same O-grid); it is one conforming mesh bounded by its surface and the symmetry
    planes; it has no base, only its axis and its equator's node on +x (for the
    supports of a half or whole model); the gel starts at its top, z = 1."""
    errors = []
    for k in (1, 2, 4):
        spec = MeshSpec3D(cell_core=k, cell_shell=k, shell_ratio=1.0, gel_size=1.0)
        hemisphere = build_confiner_mesh_3d(spec, **SMALL_GEL)
        mesh = build_confiner_mesh_3d(spec, cell_shape="suspended_sphere", **SMALL_GEL)
        p, cells = mesh.points, mesh.regions["cell"]
        region = Region(p, cells, HEX27)
        assert region.det.min() > 0.0
        volume = np.sum(region.det * region.weights)
        half = Region(hemisphere.points, hemisphere.regions["cell"], HEX27)
        assert volume == pytest.approx(2 * np.sum(half.det * half.weights), rel=1e-12)
        errors.append(abs(volume / (np.pi * R**3 / 3) - 1.0))
        assert_conforming(p, cells, centre_z=R, planes=(0, 1))
        assert len(mesh.boundaries["cell_base"]) == 0 and len(mesh.faces["cell_base"]) == 0
        axis = mesh.boundaries["cell_axis"]
        assert np.allclose(p[axis, :2], 0.0) and p[axis, 2].min() == 0.0
        assert p[axis, 2].max() == pytest.approx(1.0)
        assert np.allclose(p[mesh.boundaries["cell_equator_x"]], [[R, 0.0, R]])
        assert np.allclose(p[mesh.boundaries["gel_bottom"], 2], 1.0)
    assert errors[0] / errors[1] > 12 and errors[1] / errors[2] > 12
    with pytest.raises(ValueError, match="cell_shape must be one of"):
        build_confiner_mesh_3d(spec, cell_shape="cube", **SMALL_GEL)
