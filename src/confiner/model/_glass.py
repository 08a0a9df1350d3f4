"""The glass under both bodies: the cell surface and the gel bottom along their edges."""

from __future__ import annotations

from confiner.contact import (
    PlaneContact,
    SampledPlaneContact,
    bernstein_samples,
    edge_samples,
    surface_nodes,
)
from confiner.fem._kinematics import Kinematics
from confiner.mesh import ConfinerMesh

#: ``contact.glass``: points along the edges (default), or the nodes only (confiner
#: <= 0.3; the baseline of the comparison in docs/model.md, Contact).
GLASS_POINTS = ("edges", "nodes")

#: Intervals per edge between the cell surface's constrained points: the attached
#: cell's at the validity check's 8 (held to the KKT tolerance there: lowest point
#: -6.5e-10 D0 at E_cell/E_gel = 0.01, converged at 0.005 where 4 failed), the
#: suspended sphere's at 4 (with 8 the Uzawa loop stalled at 8e-6 D0 on the coarse
#: sphere's pole). The gel's bottom is held at its edges' Bernstein control points
#: (:func:`confiner.contact.bernstein_samples`): with 4 intervals its long far-field
#: edges (3.25 D0 on the plane-strain gel) sagged 1.1-1.4e-3 D0 below the glass between
#: the points as the gel landed under a pressure (issue 20). (The 3D cell surface rests
#: on its faces' Bernstein control points, :func:`confiner.contact.face_bernstein_samples`.)
PER_EDGE = {"attached": 8, "suspended_sphere": 4}


def glass_contacts(
    mesh: ConfinerMesh,
    kinematics: Kinematics,
    stiffness: float,
    glass: str = "edges",
    suspended: bool = False,
) -> tuple[SampledPlaneContact | PlaneContact, SampledPlaneContact | PlaneContact]:
    """Cell-glass and gel-glass contact sets against the rigid plane z = 0.

    Parameters
    ----------
    mesh : ConfinerMesh
        The model's mesh (its cell surface and gel bottom edges are the slaves).
    kinematics : Kinematics
        Axisymmetric or plane strain (the weights' measure).
    stiffness : float
        Penalty scale (E_gel): each point's penalty is ``stiffness`` over its
        tributary length (D0).
    glass : {"edges", "nodes"}
        Points along the edges (the cell's, :data:`PER_EDGE`; the gel's Bernstein
        control points), or the surface nodes only.
    suspended : bool
        The cell is the resting sphere (its points per edge, :data:`PER_EDGE`).

    Returns
    -------
    tuple
        ``(cell_glass, gel_glass)``: :class:`~confiner.contact.SampledPlaneContact`
        sets, or :class:`~confiner.contact.PlaneContact` sets of the nodes.
    """
    if glass not in GLASS_POINTS:
        raise ValueError(f"glass must be one of {GLASS_POINTS}, got {glass!r}")
    edges = {"cell-glass": mesh.cell_surface_edges, "gel-glass": mesh.gel_bottom_edges}
    if glass == "nodes":
        nodal = {k: surface_nodes(mesh.points, e, kinematics) for k, e in edges.items()}
        cell, gel = (PlaneContact(k, s, stiffness / s.size) for k, s in nodal.items())
        return cell, gel
    cell_per = PER_EDGE["suspended_sphere" if suspended else "attached"]
    samples = {
        "cell-glass": edge_samples(mesh.points, edges["cell-glass"], kinematics, cell_per),
        "gel-glass": bernstein_samples(mesh.points, edges["gel-glass"], kinematics),
    }
    cell_pts, gel_pts = (SampledPlaneContact(k, s, stiffness / s.size) for k, s in samples.items())
    return cell_pts, gel_pts
