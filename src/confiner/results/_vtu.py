"""ParaView output: one VTU file per load step and a PVD collection (via meshio)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from confiner.results._result import Result

Array = NDArray[np.float64]


def _point_fields(result: Result, u: Array) -> dict[str, Array]:
    model = result.model
    assert model is not None
    n = model.mesh.n_points
    disp = u.reshape(-1, 2)
    sigma = np.zeros((n, 3, 3))
    for body in (model.cell, model.gel):
        part = body.cauchy_stress_at_nodes(u, n)
        nodes = np.unique(body.cells)
        sigma[nodes] = part[nodes]
    x = model.problem.positions(u)
    pressure = np.zeros(n)
    gc = model.gel_cell
    pressure[gc.surface.nodes] = gc.pressure(x)
    for plane in (model.cell_glass, model.gel_glass):
        nodes, values = plane.nodal_pressure(x)
        pressure[nodes] = np.maximum(pressure[nodes], values)
    body_id = np.zeros(n)
    body_id[np.unique(model.gel.cells)] = 1.0
    return {
        "displacement": np.column_stack([disp, np.zeros(n)]),
        "cauchy_stress_rr": sigma[:, 0, 0],
        "cauchy_stress_zz": sigma[:, 1, 1],
        "cauchy_stress_rz": sigma[:, 0, 1],
        "cauchy_stress_thth": sigma[:, 2, 2],
        "contact_pressure": pressure,
        "body": body_id,
    }


def write_vtu(result: Result, path: str | Path) -> list[Path]:
    """Write the load history as ``<stem>_NNNN.vtu`` files plus ``<stem>.pvd``.

    Coordinates are (r, z, 0) in D0 (plane strain: (x, y, 0)); stresses in E_gel.
    The final state is also written to ``<stem>.vtu``. Returns the written paths.
    """
    import meshio

    if result.model is None or not result.steps:
        raise ValueError("the result holds no load steps to write")
    path = Path(path)
    stem = path.with_suffix("")
    stem.parent.mkdir(parents=True, exist_ok=True)
    model = result.model
    points = np.column_stack([model.mesh.points, np.zeros(model.mesh.n_points)])
    cells = [("quad9", np.concatenate([model.mesh.cell_cells, model.mesh.gel_cells]))]
    written = []
    collection = ET.Element("VTKFile", type="Collection", version="0.1")
    datasets = ET.SubElement(collection, "Collection")
    for k, rec in enumerate(result.steps):
        file = stem.parent / f"{stem.name}_{k:04d}.vtu"
        meshio.Mesh(points, cells, point_data=_point_fields(result, rec.u)).write(file)
        ET.SubElement(datasets, "DataSet", timestep=f"{rec.load:.9g}", part="0", file=file.name)
        written.append(file)
    final = stem.with_suffix(".vtu")
    meshio.Mesh(points, cells, point_data=_point_fields(result, result.steps[-1].u)).write(final)
    pvd = stem.with_suffix(".pvd")
    ET.ElementTree(collection).write(pvd, xml_declaration=True)
    return [*written, final, pvd]
