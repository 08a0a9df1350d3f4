"""ParaView output: one VTU file per load step and a PVD collection (via meshio).

2D meshes are written as quad9 (VTK cell type 28) in the plane z = 0, 3D meshes as
hexahedron27 (VTK_TRIQUADRATIC_HEXAHEDRON, type 29; confiner's hex27 node order is
VTK's).
"""

from __future__ import annotations

import os
import tempfile
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import NDArray

from confiner._files import write_atomic

if TYPE_CHECKING:
    from confiner.results._result import Result, ResultMesh

Array = NDArray[np.float64]


class FieldSource(Protocol):
    """Something that evaluates nodal fields of a state (a built ``Model`` does)."""

    def node_fields(self, u: Array) -> dict[str, Array]:
        """Nodal fields (name -> array of one value per node) at displacement ``u``."""
        ...


def _point_fields(mesh: ResultMesh, u: Array, fields: FieldSource | None) -> dict[str, Array]:
    n, dim = mesh.points.shape
    disp = u.reshape(n, dim)
    body_id = np.zeros(n)
    for k, cells in enumerate(mesh.regions.values()):
        body_id[np.unique(cells)] = float(k)
    padded = np.zeros((n, 3))
    padded[:, :dim] = disp
    out = {"displacement": padded, "body": body_id}
    if fields is not None:
        out.update(fields.node_fields(u))
    return out


def write_vtu(result: Result, path: str | Path, fields: FieldSource | None = None) -> list[Path]:
    """Write the load history as ``<stem>_NNNN.vtu`` files plus ``<stem>.pvd``.

    Coordinates are (r, z, 0) in D0 (plane strain: (x, y, 0)). Every file has the
    displacement and the region number (``body``: the mesh's regions in order, 0
    the cell); with ``fields`` (the solved ``Model``) also the nodal Cauchy stress
    (E_gel) and the contact pressure. The PVD's time steps are the steps' times in
    seconds (time / t_s x ``load.time_scale_s``), which ParaView animates; a comment
    in the PVD says so. Every file is written to a temporary name and renamed into
    place. The final state is also written to ``<stem>.vtu``. Returns the written paths.
    """
    import meshio

    mesh = result.mesh
    if mesh is None or not result.steps:
        raise ValueError("the result holds no load steps to write")
    path = Path(path)
    stem = path.with_suffix("")
    stem.parent.mkdir(parents=True, exist_ok=True)
    points = np.zeros((mesh.n_points, 3))
    points[:, : mesh.points.shape[1]] = mesh.points
    cells = [(mesh.element, np.concatenate(list(mesh.regions.values())))]
    written = []
    scale = result.config.load.time_scale_s
    collection = ET.Element("VTKFile", type="Collection", version="0.1")
    collection.append(ET.Comment(f" timestep: time in seconds (time / t_s x {scale:g} s) "))
    datasets = ET.SubElement(collection, "Collection")

    def write(file: Path, u: Array) -> None:
        tmp = file.with_name(f".{file.stem}.partial.vtu")
        try:
            meshio.Mesh(points, cells, point_data=_point_fields(mesh, u, fields)).write(tmp)
            os.replace(tmp, file)
        finally:
            tmp.unlink(missing_ok=True)

    for k, rec in enumerate(result.steps):
        file = stem.parent / f"{stem.name}_{k:04d}.vtu"
        write(file, rec.u)
        seconds = f"{rec.time * scale:.9g}"
        ET.SubElement(datasets, "DataSet", timestep=seconds, part="0", file=file.name)
        written.append(file)
    final = stem.with_suffix(".vtu")
    write(final, result.steps[-1].u)
    pvd = stem.with_suffix(".pvd")
    text = ET.tostring(collection, encoding="unicode", xml_declaration=True)
    write_atomic(pvd, text)
    return [*written, final, pvd]


def write_state_vtu(
    mesh: ResultMesh, u: Array, path: str | Path, fields: Mapping[str, Array] | None = None
) -> Path:
    """Write one state of ``mesh`` (2D quad9 or 3D hexahedron27) as a VTU file.

    The file is written to a temporary name and renamed (an existing file is
    replaced whole or not at all).

    Parameters
    ----------
    mesh : ResultMesh
        Reference geometry in D0; ``mesh.element`` is the VTK/meshio cell name.
    u : ndarray, shape (n_points * dim,)
        Displacement in D0 (node-major).
    path : path
        The ``.vtu`` file.
    fields : mapping, optional
        Further nodal fields (name -> one value, or one row, per node).

    Returns
    -------
    pathlib.Path
    """
    import meshio

    points = np.zeros((mesh.n_points, 3))
    points[:, : mesh.points.shape[1]] = mesh.points
    cells = [(mesh.element, np.concatenate(list(mesh.regions.values())))]
    data = _point_fields(mesh, np.asarray(u, dtype=float), None)
    data.update(fields or {})
    path = Path(path)
    with tempfile.TemporaryDirectory() as folder:
        scratch = Path(folder) / "state.vtu"
        meshio.Mesh(points, cells, point_data=data).write(scratch)
        return write_atomic(path, scratch.read_bytes())
