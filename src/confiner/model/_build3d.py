"""The 3D confiner model: the cell and the gel box of a configuration, with their contacts.

The 3D counterpart of :func:`confiner.model.build_model`: the same laws, supports and
pairs on the hexahedron27 mesh of :func:`confiner.model.config_mesh_3d`. The quarter
model (default) is held on its symmetry planes x = 0 and y = 0; the gel's top is the
piston; the cell's surface is the weighted-gap slave on the gel's C1 bottom
(:class:`~confiner.contact._mortar3d.MortarContact3D`; the master is the structured
grid of the gel's fine box over the cell, ``faces["gel_contact"]``); the gel's hanging
nodes follow their coarse faces (:class:`~confiner.model._constraints.DofConstraints`);
the cell surface rests on the glass z = 0 at its faces' Bernstein control points
(:class:`~confiner.contact.SampledPlaneContact`,
:func:`~confiner.contact.face_bernstein_samples`), the gel bottom at those of its fine
box's faces and at the nodes of its coarser levels, whose faces meet at hanging nodes
(``contact.glass = "nodes"``: both at their nodes,
:class:`~confiner.contact.PlaneContact3D`).
"""

from __future__ import annotations

import functools
from typing import cast

import numpy as np

from confiner.config import Config
from confiner.contact import ContactSet
from confiner.contact._grid_surface import grid_surface
from confiner.contact._mortar3d import MortarContact3D, mortar_surface_3d
from confiner.contact._plane3d import PlaneContact3D, face_points
from confiner.contact._plane_edges import SampledPlaneContact
from confiner.contact._plane_faces import face_bernstein_samples, is_conforming
from confiner.fem import DofMap, Region, SolidBody, kinematics_from_name
from confiner.fem._element import HEX27
from confiner.materials import law_from_settings
from confiner.mesh import ConfinerMesh, ConfinerMesh3D
from confiner.model._constraints import DofConstraints
from confiner.model._cortex import (
    cell_stiffness,
    cortex_bodies,
    cortex_terms,
    interior_pressure,
    is_cortex_shell,
)
from confiner.model._global_terms import volume_penalty_terms_3d
from confiner.model._mesh3d import config_mesh_3d
from confiner.model._model import Model, Supports
from confiner.model._unit_cell import lateral_boundary

#: The whole model's share of each symmetry model (forces and energies are reported
#: for the whole cell and gel).
SYMMETRY_FACTOR = {"quarter": 4.0, "half": 2.0, "none": 1.0}


def confiner_supports_3d(
    mesh: ConfinerMesh3D, cell_base: str = "bonded", lateral: str = "free"
) -> Supports:
    """Symmetry planes, the cell's base on the glass and the piston on the gel's top.

    Parameters
    ----------
    mesh : ConfinerMesh3D
    cell_base : {"bonded", "sliding"}
        The base fixed on the glass, or free to slide along it (held vertically). The
        suspended sphere has no base: it rests on the glass by contact, its nodes on
        the z axis held sideways and its equator's node on +x along y (the rigid
        motions that no frictionless contact resists).
    lateral : {"free", "roller"}
        The gel box's outer sides: free, or symmetry planes (normal displacement 0).
    """
    dofs = DofMap(mesh.n_points, 3)
    prescribed = np.zeros(dofs.n_dofs, dtype=bool)
    pattern = np.zeros(dofs.n_dofs)
    for axis, name in ((0, "x"), (1, "y")):
        for body in ("cell", "gel"):
            nodes = mesh.boundaries.get(f"{body}_symmetry_{name}")
            if nodes is not None:
                prescribed[dofs.node_dofs(nodes, axis)] = True
    neighbour = mesh.boundaries.get("gel_neighbour_plane")
    if neighbour is not None:  # the mid-plane towards a neighbouring cell
        prescribed[dofs.node_dofs(neighbour, 0)] = True
    on_axis = mesh.boundaries.get("cell_axis")
    if on_axis is not None:  # the suspended sphere, held by contact: its rigid motions
        # sideways and about the axis, which no contact resists (zero reactions by
        # symmetry; the quarter model's symmetry planes hold them already)
        prescribed[dofs.node_dofs(on_axis, 0)] = prescribed[dofs.node_dofs(on_axis, 1)] = True
        prescribed[dofs.node_dofs(mesh.boundaries["cell_equator_x"], 1)] = True
    base = mesh.boundaries["cell_base"]
    prescribed[dofs.node_dofs(base, 2)] = True
    if cell_base == "bonded":
        prescribed[dofs.node_dofs(base)] = True
    top = mesh.boundaries["gel_top"]
    prescribed[dofs.node_dofs(top)] = True
    pattern[dofs.node_dofs(top, 2)] = -1.0
    if lateral == "roller":
        outer = mesh.boundaries["gel_outer"]
        half_width = np.abs(mesh.points[outer, :2]).max()
        for axis in (0, 1):
            side = outer[np.abs(np.abs(mesh.points[outer, axis]) - half_width) < 1e-9]
            prescribed[dofs.node_dofs(side, axis)] = True
    return Supports(prescribed, pattern, dofs.node_dofs(top, 2))


def confiner_contacts_3d(
    mesh: ConfinerMesh3D,
    penalty: float,
    stiffness: float = 1.0,
    master_curve: str = "quartic",
    glass: str = "edges",
) -> dict[str, ContactSet]:
    """The three frictionless pairs of the 3D model, by name (see the module).

    Parameters
    ----------
    mesh : ConfinerMesh3D
    penalty : float
        ``contact.penalty`` per unit stiffness; each point's penalty is
        ``penalty * stiffness`` over its tributary length (the converged answer does
        not depend on it).
    stiffness : float
        The stiffer modulus of the pair / E_gel.
    master_curve : {"quartic", "consistent"}
        ``contact.master_curve``: the gel surface's tangent corrections
        (:func:`confiner.contact._grid_surface.grid_surface`).
    glass : {"edges", "nodes"}
        ``contact.glass``: the glass holds the cell surface and the gel bottom at
        their faces' Bernstein control points
        (:func:`~confiner.contact.face_bernstein_samples`: no point of a face below
        the glass; the nested gel's coarser levels, which meet at hanging nodes, at
        their nodes), or both at their nodes only (the 3D model's glass before the
        control points, docs/3d.md).
    """
    kappa = penalty * stiffness
    slave = mortar_surface_3d(mesh.points, mesh.faces["cell_surface"])
    master = grid_surface(
        mesh.points, mesh.faces["gel_contact"], consistent=master_curve == "consistent"
    )
    cell_faces = mesh.faces["cell_surface"]
    cell_glass: ContactSet
    if glass == "nodes":
        nodal = face_points(mesh.points, cell_faces)
        cell_glass = PlaneContact3D("cell-glass", nodal, kappa / nodal.size)
    else:
        sampled = face_bernstein_samples(mesh.points, cell_faces)
        cell_glass = SampledPlaneContact("cell-glass", sampled, kappa / sampled.size, axis=2, dim=3)
    gel_glass: ContactSet
    bottom = mesh.faces["gel_bottom"]
    if glass == "nodes":
        gel_nodal = face_points(mesh.points, bottom)
        gel_glass = PlaneContact3D("gel-glass", gel_nodal, kappa / gel_nodal.size)
    else:
        # The nested gel's levels meet at hanging nodes: the net covers its fine box
        # (where it lands beside a cap), the coarser levels are held at their nodes.
        net = None if is_conforming(bottom) else mesh.faces["gel_contact"]
        gel_sampled = face_bernstein_samples(mesh.points, bottom, net=net)
        gel_glass = SampledPlaneContact(
            "gel-glass", gel_sampled, kappa / gel_sampled.size, axis=2, dim=3
        )
    return {
        "gel-cell": MortarContact3D("gel-cell", slave, master, kappa / slave.size, near=0.25),
        "cell-glass": cell_glass,
        "gel-glass": gel_glass,
    }


def model_mesh_3d(model: Model) -> ConfinerMesh3D:
    """The 3D mesh of a model built by :func:`build_model_3d`."""
    if not isinstance(model.mesh, ConfinerMesh3D):
        raise TypeError("not a 3D model")
    return model.mesh


def build_model_3d(config: Config) -> Model:
    """Build the 3D confiner model of ``config`` (dimensionless: D0 = 1, E_gel = 1).

    Raises
    ------
    ConfigError
        For a setting the 3D model does not have yet, naming it and what to use.

    Examples
    --------
    >>> from confiner import Config
    >>> model = build_model_3d(Config().with_updates(
    ...     {"model.kinematics": "3d", "mesh.preset": "coarse",
    ...      "geometry.gel_height": 3.0, "geometry.gel_radius": 3.0}))
    >>> model.kinematics.dim, sorted(model.contacts)
    (3, ['cell-glass', 'gel-cell', 'gel-glass'])
    """
    mesh = config_mesh_3d(config)
    kin = kinematics_from_name("3d")
    if is_cortex_shell(config):
        bodies = cortex_bodies(config, mesh, kin, HEX27)
    else:
        bodies = {
            "cell": SolidBody(
                Region(mesh.points, mesh.regions["cell"], HEX27, name="cell"),
                kin,
                law_from_settings(config.modulus_ratio, config.cell),
                formulation=config.cell.formulation,
            )
        }
    bodies["gel"] = SolidBody(
        Region(mesh.points, mesh.regions["gel"], HEX27, name="gel"),
        kin,
        law_from_settings(1.0, config.gel),
        formulation=config.gel.formulation,
    )
    contacts = confiner_contacts_3d(
        mesh,
        config.contact.penalty,
        max(cell_stiffness(config), 1.0),
        config.contact.master_curve,
        config.contact.glass,
    )
    supports = confiner_supports_3d(mesh, config.geometry.cell_base, lateral_boundary(config))
    constraints = (
        None
        if mesh.hanging is None
        else DofConstraints.from_hanging(mesh.hanging, 3, supports.prescribed)
    )
    model = Model.assemble(
        config,
        cast(ConfinerMesh, mesh),
        kin,
        bodies,
        contacts,
        supports,
        [*volume_penalty_terms_3d(config, mesh), *cortex_terms(config, mesh, kin)],
        constraints=constraints,
    )
    model.problem.force_scale = SYMMETRY_FACTOR[mesh.symmetry]
    if "interior" in bodies:  # a cortex-shell cell: its interior's pressure over time
        model.interior_pressure = functools.partial(
            interior_pressure, model.bodies, model.problem.terms, mesh.points
        )
    return model
