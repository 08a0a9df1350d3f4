"""A confiner model: named bodies and contact pairs on a mesh, and how a Config builds one."""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confiner._errors import ConfigError
from confiner.config import Config
from confiner.contact import (
    ContactSet,
    EdgePlaneContact,
    MortarContact,
    PlaneContact,
    mortar_surface,
)
from confiner.fem import DofMap, Region, SolidBody, kinematics_from_name
from confiner.fem._global_term import GlobalTerm
from confiner.fem._kinematics import Kinematics
from confiner.materials import law_from_settings
from confiner.mesh import MESH_PRESETS, ConfinerMesh, build_confiner_mesh, cell_shape_for
from confiner.model._cortex import (
    cell_stiffness,
    cortex_bodies,
    cortex_parts,
    cortex_terms,
    interior_pressure,
)
from confiner.model._glass import glass_contacts
from confiner.model._global_terms import volume_penalty_terms
from confiner.model._problem import Problem
from confiner.model._unit_cell import lateral_boundary, outer_radius

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class Supports:
    """Dirichlet constraints and the piston of a model.

    Attributes
    ----------
    prescribed : ndarray of bool, shape (n_dofs,)
        DOFs whose displacement is prescribed.
    pattern : ndarray, shape (n_dofs,)
        Prescribed displacement per unit piston travel (zero where fixed).
    loaded_dofs : ndarray of int
        DOFs whose reaction is the piston force.
    """

    prescribed: NDArray[np.bool_]
    pattern: Array
    loaded_dofs: IntArray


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
        ),
        "cell-glass": cell_glass,
        "gel-glass": gel_glass,
    }


@dataclass
class Model:
    """A built model: named bodies and contact pairs on a mesh, and their problem.

    Build one from a configuration with :func:`build_model`, or compose one with
    :meth:`assemble` (``examples/two_region_cell.py``).

    Attributes
    ----------
    config : Config
        Load, solver and contact settings (and, for a built model, everything).
    mesh : ConfinerMesh
    kinematics : Kinematics
    bodies : dict of str to SolidBody
        One body per mesh region, by region name.
    contacts : dict of str to ContactSet
        The contact pairs by name.
    problem : Problem
        What the solver works on.
    interior_pressure : callable or None
        For a cell with an interior (``cell.model = "cortex_shell"``): its pressure
        / E_gel at a displacement, a column of the outputs over time
        (:mod:`confiner.model._history`); None otherwise.
    """

    config: Config
    mesh: ConfinerMesh
    kinematics: Kinematics
    bodies: dict[str, SolidBody]
    contacts: dict[str, ContactSet]
    problem: Problem
    interior_pressure: Callable[[Array], float] | None = None

    @classmethod
    def assemble(
        cls,
        config: Config,
        mesh: ConfinerMesh,
        kinematics: Kinematics,
        bodies: Mapping[str, SolidBody],
        contacts: Mapping[str, ContactSet],
        supports: Supports,
        terms: Sequence[GlobalTerm] = (),
    ) -> Model:
        """Join bodies, contact pairs, supports and global terms into a model.

        Every region of ``mesh`` needs a body of the same name. ``terms`` are
        energies of many DOFs at once (the volume penalty of eq. 32-33).
        """
        missing = set(mesh.regions) - set(bodies)
        if missing:
            raise ValueError(f"regions without a body: {sorted(missing)}")
        problem = Problem(
            mesh.points,
            list(bodies.values()),
            list(contacts.values()),
            supports.prescribed,
            supports.pattern,
            loaded_dofs=supports.loaded_dofs,
            terms=terms,
        )
        return cls(config, mesh, kinematics, dict(bodies), dict(contacts), problem)

    @property
    def cell_bodies(self) -> list[SolidBody]:
        """The bodies that make the cell."""
        return [self.bodies[name] for name in self.mesh.cell_regions]

    @property
    def cell(self) -> SolidBody:
        """The cell's body (a cell of one region)."""
        if self.mesh.cell_regions != ("cell",):
            raise AttributeError(
                f"the cell has the regions {self.mesh.cell_regions}: use cell_bodies"
            )
        return self.bodies["cell"]

    @property
    def gel(self) -> SolidBody:
        """The gel's body."""
        return self.bodies["gel"]

    @property
    def gel_cell(self) -> MortarContact:
        """The gel-cell contact pair."""
        pair = self.contacts["gel-cell"]
        assert isinstance(pair, MortarContact)
        return pair

    @property
    def cell_glass(self) -> EdgePlaneContact | PlaneContact:
        """The cell-glass contact pair."""
        pair = self.contacts["cell-glass"]
        assert isinstance(pair, EdgePlaneContact | PlaneContact)
        return pair

    @property
    def gel_glass(self) -> EdgePlaneContact | PlaneContact:
        """The gel-glass contact pair."""
        pair = self.contacts["gel-glass"]
        assert isinstance(pair, EdgePlaneContact | PlaneContact)
        return pair

    def cell_volume_ratio(self, u: Array) -> float:
        """Current over initial volume of the whole cell."""
        bodies = self.cell_bodies
        return sum(b.volume(u) for b in bodies) / sum(b.reference_volume() for b in bodies)

    def node_fields(self, u: Array) -> dict[str, Array]:
        """Nodal Cauchy stress (E_gel) and contact pressure at ``u``, for VTU output."""
        n = self.mesh.n_points
        sigma = np.zeros((n, 3, 3))
        for body in self.bodies.values():
            part = body.cauchy_stress_at_nodes(u, n)
            nodes = np.unique(body.cells)
            sigma[nodes] = part[nodes]
        x = self.problem.positions(u)
        pressure = np.zeros(n)
        for pair in self.contacts.values():
            nodes, values = pair.nodal_pressure(x)
            pressure[nodes] = np.maximum(pressure[nodes], values)
        if self.kinematics.dim == 3:
            names = {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2), "xy": (0, 1), "xz": (0, 2),
                     "yz": (1, 2)}  # fmt: skip
        else:
            names = {"rr": (0, 0), "zz": (1, 1), "rz": (0, 1), "thth": (2, 2)}
        out = {f"cauchy_stress_{k}": sigma[:, i, j] for k, (i, j) in names.items()}
        out["contact_pressure"] = pressure
        return out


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
        from confiner.model._build3d import build_model_3d

        if length_scale != 1.0:
            raise ValueError("length_scale is a check of the 2D models only")
        return build_model_3d(config)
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
    )
    supports = confiner_supports(mesh, config.geometry.cell_base, lateral_boundary(config))
    terms = [*volume_penalty_terms(config, mesh, kin), *cortex_terms(config, mesh, kin)]
    model = Model.assemble(config, mesh, kin, bodies, contacts, supports, terms)
    if "interior" in bodies:  # a cortex-shell cell: its interior's pressure over time
        model.interior_pressure = functools.partial(
            interior_pressure, model.bodies, model.problem.terms, mesh.points
        )
    return model
