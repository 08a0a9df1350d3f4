"""Turn a validated Config into a Problem (mesh, bodies, contact, constraints)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confiner.config import Config
from confiner.contact import EdgePlaneContact, MortarContact, PlaneContact, mortar_surface
from confiner.fem import SolidBody, kinematics_from_name
from confiner.fem._kinematics import Kinematics
from confiner.materials import law_from_settings
from confiner.mesh import MESH_PRESETS, ConfinerMesh, build_confiner_mesh
from confiner.model._glass import glass_contacts
from confiner.model._problem import Problem

Array = NDArray[np.float64]


@dataclass
class Model:
    """A built model: the problem plus the pieces results are read from."""

    config: Config
    mesh: ConfinerMesh
    kinematics: Kinematics
    problem: Problem
    cell: SolidBody
    gel: SolidBody
    gel_cell: MortarContact
    cell_glass: EdgePlaneContact | PlaneContact
    gel_glass: EdgePlaneContact | PlaneContact


def build_model(config: Config, length_scale: float = 1.0) -> Model:
    """Build the confiner model of ``config`` (dimensionless: D0 = 1, E_gel = 1).

    Parameters
    ----------
    config : Config
    length_scale : float
        Length unit of the built model in D0 (the mesh is multiplied by it; the
        piston load pattern stays one length unit per unit load). Only for
        checking that the model has no intrinsic length scale: every result is
        the same in D0 units (``tests/verification/test_forward_model.py``).
    """
    spec = MESH_PRESETS[config.mesh.preset]
    if config.mesh.refinement != 1.0:
        spec = spec.refined(config.mesh.refinement)
    spec = dataclasses.replace(spec, gel_layout=config.mesh.gel_layout)
    mesh = build_confiner_mesh(
        spec,
        gel_height=config.geometry.gel_height,
        gel_radius=config.geometry.gel_radius,
        cell_shape=config.geometry.cell_shape,
    )
    if length_scale != 1.0:
        mesh = dataclasses.replace(mesh, points=mesh.points * length_scale)
    kin = kinematics_from_name(config.model.kinematics)
    e_cell = config.modulus_ratio
    cell = SolidBody(
        mesh.points,
        mesh.cell_cells,
        law_from_settings(e_cell, config.cell),
        kin,
        name="cell",
        formulation=config.cell.formulation,
    )
    gel = SolidBody(
        mesh.points,
        mesh.gel_cells,
        law_from_settings(1.0, config.gel),
        kin,
        name="gel",
        formulation=config.gel.formulation,
    )

    n_dofs = 2 * mesh.n_points
    prescribed = np.zeros(n_dofs, dtype=bool)
    pattern = np.zeros(n_dofs)
    prescribed[2 * mesh.cell_axis] = True
    prescribed[2 * mesh.gel_axis] = True
    # Attached cell: the base stays on the glass (bonded: fixed). The suspended sphere
    # has no base; only frictionless contact holds it on the glass.
    prescribed[2 * mesh.cell_base + 1] = True
    if config.geometry.cell_base == "bonded":
        prescribed[2 * mesh.cell_base] = True
    prescribed[2 * mesh.gel_top] = True
    prescribed[2 * mesh.gel_top + 1] = True
    pattern[2 * mesh.gel_top + 1] = -1.0

    # Penalties scale with the stiffer modulus: the contact pressures are set by the
    # gel even on a soft cell (a soft-cell penalty let the bulge sink into the glass).
    kappa = config.contact.penalty
    e_pair = max(e_cell, 1.0)
    # The gel bottom is the (weighted-gap) slave, the convex cell surface the C1 master.
    gel_mortar = mortar_surface(mesh.points, mesh.gel_bottom_edges, kin)
    gel_cell = MortarContact(
        "gel-cell",
        gel_mortar,
        mesh.cell_surface_edges,
        kappa * e_pair / gel_mortar.size,
        near=0.25 * length_scale,
    )
    cell_glass, gel_glass = glass_contacts(mesh, kin, kappa * e_pair, config.geometry.cell_shape)
    problem = Problem(
        mesh.points,
        [cell, gel],
        [gel_cell, cell_glass, gel_glass],
        prescribed,
        pattern,
        loaded_dofs=2 * mesh.gel_top + 1,
    )
    return Model(config, mesh, kin, problem, cell, gel, gel_cell, cell_glass, gel_glass)
