"""3D VTU output: hexahedron27 cells in VTK's node order, read back by meshio."""

from __future__ import annotations

import meshio
import numpy as np
from meshio.gmsh.common import _meshio_to_gmsh_order

from confiner.fem import HEX27
from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d
from confiner.results import ResultMesh, write_state_vtu

# Gmsh's documented reference nodes of its 27-node hexahedron (type 12), a second
# source for the order: corners, edges (0-1, 0-3, 0-4, 1-2, 1-5, 2-3, 2-6, 3-7, 4-5,
# 4-7, 5-6, 6-7), faces (z-, y-, x-, x+, y+, z+), centre.
GMSH_HEX27 = np.array(
    [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1],
     [-1, 1, 1], [0, -1, -1], [-1, 0, -1], [-1, -1, 0], [1, 0, -1], [1, -1, 0], [0, 1, -1],
     [1, 1, 0], [-1, 1, 0], [0, -1, 1], [-1, 0, 1], [1, 0, 1], [0, 1, 1], [0, 0, -1],
     [0, -1, 0], [-1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]], dtype=float,
)  # fmt: skip


def test_hex27_node_order_is_vtks() -> None:
    """meshio's VTK-to-gmsh permutation takes confiner's nodes to gmsh's."""
    as_gmsh = _meshio_to_gmsh_order("hexahedron27", np.arange(27)[None])[0]
    assert np.array_equal(HEX27.node_coordinates[as_gmsh], GMSH_HEX27)


def test_3d_state_round_trips_through_a_vtu_file(tmp_path) -> None:
    mesh = build_confiner_mesh_3d(
        MeshSpec3D(cell_core=1, cell_shell=1, gel_size=0.5), gel_height=1.0, gel_half_width=1.0
    )
    result_mesh = ResultMesh(
        points=mesh.points,
        regions=dict(mesh.regions),
        cell_regions=("cell",),
        cell_surface=mesh.boundaries["cell_surface"],
        kinematics="3d",
        element=mesh.element,
    )
    u = 0.01 * np.sin(mesh.points).ravel()
    path = write_state_vtu(result_mesh, u, tmp_path / "state.vtu", {"z": mesh.points[:, 2]})
    back = meshio.read(path)
    assert back.cells[0].type == "hexahedron27"
    cells = np.concatenate(list(mesh.regions.values()))
    assert np.array_equal(back.cells[0].data, cells)
    assert np.allclose(back.points, mesh.points)
    assert np.allclose(back.point_data["displacement"], u.reshape(-1, 3))
    assert np.array_equal(back.point_data["body"][mesh.regions["gel"][0]], np.ones(27))
    assert np.allclose(back.point_data["z"], mesh.points[:, 2])
