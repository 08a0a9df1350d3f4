"""How a configuration builds a 2D confiner model: mesh, bodies, pairs and supports.

The 3D model is built by :mod:`confiner.model._build3d`; both return a
:class:`~confiner.model._model.Model`.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
from numpy.typing import NDArray

from confiner._errors import ConfigError
from confiner.config import Config
from confiner.contact import (
    ContactSet,
    MortarContact,
    mortar_surface,
)
from confiner.fem import DofMap, Region, SolidBody, kinematics_from_name
from confiner.fem._kinematics import Kinematics
from confiner.materials import law_from_settings
from confiner.mesh import MESH_PRESETS, ConfinerMesh, build_confiner_mesh, cell_shape_for
from confiner.model._build3d import build_model_3d
from confiner.model._cortex import (
    cell_stiffness,
    cortex_bodies,
    cortex_parts,
    cortex_terms,
    interior_pressure,
)
from confiner.model._glass import glass_contacts
from confiner.model._global_terms import volume_penalty_terms
from confiner.model._model import Model, Supports
from confiner.model._unit_cell import lateral_boundary, outer_radius

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def confiner_supports(
    mesh: ConfinerMesh, cell_base: str = "bonded", lateral: str = "free"
) -> Supports:
    """The confiner's supports: symmetry on the axis, the cell on the glass, the piston.

    Parameters
    ----------
    mesh : ConfinerMesh
    cell_base : {"bonded", "sliding"}
        The attached cell's base: fixed on the glass, or free to slide along it
        (held vertically either way). A cell without a base (the resting sphere)
        is held by frictionless contact alone.
    lateral : {"free", "roller"}
        The gel's outer side: free, or a symmetry plane (u_r = 0: the unit cell of
        a culture, or a laterally infinite gel).
    """
    dofs = DofMap(mesh.n_points, 2)
    prescribed = np.zeros(dofs.n_dofs, dtype=bool)
    pattern = np.zeros(dofs.n_dofs)
    r, z = 0, 1
    prescribed[dofs.node_dofs(mesh.cell_axis, r)] = True
    prescribed[dofs.node_dofs(mesh.gel_axis, r)] = True
    prescribed[dofs.node_dofs(mesh.cell_base, z)] = True
    if cell_base == "bonded":
        prescribed[dofs.node_dofs(mesh.cell_base, r)] = True
    # The gel is bonded to the piston slide, which moves down by one unit per unit load.
    prescribed[dofs.node_dofs(mesh.gel_top)] = True
    pattern[dofs.node_dofs(mesh.gel_top, z)] = -1.0
    if lateral == "roller":  # symmetry plane (unit cell) or infinite gel
        prescribed[dofs.node_dofs(mesh.gel_outer, r)] = True
    return Supports(prescribed, pattern, dofs.node_dofs(mesh.gel_top, z))


def confiner_contacts(
    mesh: ConfinerMesh,
    kinematics: Kinematics,
    penalty: float,
    stiffness: float = 1.0,
    length_scale: float = 1.0,
    glass: str = "edges",
    suspended: bool = False,
    master_curve: str = "quartic",
) -> dict[str, ContactSet]:
    """The confiner's three frictionless contact pairs, by name.

    ``"gel-cell"``: the gel bottom (weighted-gap slave) on the convex cell surface
    (the C1 master); ``"cell-glass"`` and ``"gel-glass"``: each surface on the
    rigid glass plane z = 0.

    Parameters
    ----------
    mesh : ConfinerMesh
    kinematics : Kinematics
    penalty : float
        ``contact.penalty``: augmented-Lagrangian penalty per unit stiffness.
    stiffness : float
        The stiffer modulus of the pair / E_gel: contact pressures are set by the
        gel even on a soft cell (a soft-cell penalty let the bulge sink into the glass).
    length_scale : float
        The mesh's length unit in D0 (the gel-cell search radius follows it).
    glass : {"edges", "nodes"}
        ``contact.glass``: the glass holds points along the edges (default), or
        the surface nodes only (confiner <= 0.3, where quadratic edges could dip
        into the glass between their nodes).
    suspended : bool
        The cell is the resting sphere (fewer glass points per edge, see
        :data:`confiner.model._glass.PER_EDGE`).
    master_curve : {"quartic", "consistent"}
        ``contact.master_curve``: the gel-cell master curve's tangent corrections.
    """
    cell_glass, gel_glass = glass_contacts(mesh, kinematics, penalty * stiffness, glass, suspended)
    gel_mortar = mortar_surface(mesh.points, mesh.gel_bottom_edges, kinematics)
    kappa = penalty * stiffness
    return {
        "gel-cell": MortarContact(
            "gel-cell",
            gel_mortar,
            mesh.cell_surface_edges,
            kappa / gel_mortar.size,
            near=0.25 * length_scale,
            consistent=master_curve == "consistent",
        ),
        "cell-glass": cell_glass,
        "gel-glass": gel_glass,
    }


def config_mesh(config: Config, length_scale: float = 1.0) -> ConfinerMesh:
    """The mesh that ``config`` describes (preset, refinement, layout, gel size, cell shape)."""
    spec = MESH_PRESETS[config.mesh.preset]
    if config.mesh.refinement != 1.0:
        spec = spec.refined(config.mesh.refinement)
    spec = dataclasses.replace(spec, gel_layout=config.mesh.gel_layout)
    geometry = config.geometry
    shape, shape_parameters = cell_shape_for(geometry.cell_shape, geometry.cell_height)
    mesh = build_confiner_mesh(
        spec,
        gel_height=config.geometry.gel_height,
        gel_radius=outer_radius(config),
        cell_shape=shape,
        cell_parameters=shape_parameters,
        cell_parts=cortex_parts(config),
    )
    if length_scale != 1.0:
        mesh = dataclasses.replace(mesh, points=mesh.points * length_scale)
    return mesh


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
    if config.model.kinematics == "3d":
        if length_scale != 1.0:
            raise ValueError("length_scale is a check of the 2D models only")
        return build_model_3d(config)
    if config.geometry.neighbour_distance is not None:
        raise ConfigError(
            "geometry.neighbour_distance: a single neighbour needs model.kinematics = '3d' "
            "(the 2D models' neighbours are rings or rows: geometry.cell_spacing); leave it "
            "unset or set model.kinematics = 3d"
        )
    if config.geometry.cell_aspect != 1.0:
        raise ConfigError(
            f"geometry.cell_aspect = {config.geometry.cell_aspect!r}: an elongated cell needs "
            "model.kinematics = '3d' (the 2D models are round or infinitely long); leave "
            "it at 1 or set model.kinematics = 3d"
        )
    mesh = config_mesh(config, length_scale)
    kin = kinematics_from_name(config.model.kinematics)
    e_cell = config.modulus_ratio
    if "cortex" in mesh.regions:  # cell.model = "cortex_shell"
        bodies = cortex_bodies(config, mesh, kin)
    else:
        bodies = {
            "cell": SolidBody(
                Region(mesh.points, mesh.regions["cell"], name="cell"),
                kin,
                law_from_settings(e_cell, config.cell),
                formulation=config.cell.formulation,
            )
        }
    bodies["gel"] = SolidBody(
        Region(mesh.points, mesh.regions["gel"], name="gel"),
        kin,
        law_from_settings(1.0, config.gel),
        formulation=config.gel.formulation,
    )
    stiffness = max(cell_stiffness(config), 1.0)
    contacts = confiner_contacts(
        mesh,
        kin,
        config.contact.penalty,
        stiffness,
        length_scale,
        glass=config.contact.glass,
        suspended=config.geometry.cell_shape == "suspended_sphere",
        master_curve=config.contact.master_curve,
    )
    supports = confiner_supports(mesh, config.geometry.cell_base, lateral_boundary(config))
    terms = [*volume_penalty_terms(config, mesh, kin), *cortex_terms(config, mesh, kin)]
    model = Model.assemble(config, mesh, kin, bodies, contacts, supports, terms)
    if "interior" in bodies:  # a cortex-shell cell: its interior's pressure over time
        model.interior_pressure = functools.partial(
            interior_pressure, model.bodies, model.problem.terms, mesh.points
        )
    return model
