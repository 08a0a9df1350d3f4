"""The glass under both bodies: the cell surface and the gel bottom along their edges."""

from __future__ import annotations

import os

from confiner.contact import EdgePlaneContact, PlaneContact, edge_samples, surface_nodes
from confiner.fem._kinematics import Kinematics
from confiner.mesh import ConfinerMesh

#: Set to "1" for the node-to-plane glass contact of confiner <= 0.3 (the baseline of
#: the comparison in docs/model.md, Contact).
NODAL_GLASS_ENV = "CONFINER_NODAL_GLASS"


def glass_contacts(
    mesh: ConfinerMesh, kinematics: Kinematics, stiffness: float
) -> tuple[EdgePlaneContact | PlaneContact, EdgePlaneContact | PlaneContact]:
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

    Returns
    -------
    tuple
        ``(cell_glass, gel_glass)``: 5 points per edge (ends shared)
        (:class:`~confiner.contact.EdgePlaneContact`), or the nodes only
        (:class:`~confiner.contact.PlaneContact`) when the environment variable
        ``CONFINER_NODAL_GLASS`` is ``"1"``.
    """
    edges = {"cell-glass": mesh.cell_surface_edges, "gel-glass": mesh.gel_bottom_edges}
    if os.environ.get(NODAL_GLASS_ENV) == "1":
        nodal = {k: surface_nodes(mesh.points, e, kinematics) for k, e in edges.items()}
        cell, gel = (PlaneContact(k, s, stiffness / s.size) for k, s in nodal.items())
        return cell, gel
    samples = {k: edge_samples(mesh.points, e, kinematics) for k, e in edges.items()}
    cell_pts, gel_pts = (EdgePlaneContact(k, s, stiffness / s.size) for k, s in samples.items())
    return cell_pts, gel_pts
