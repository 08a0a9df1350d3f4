"""A built confiner model: named bodies and contact pairs on a mesh, and its supports.

The record that every builder returns (the 2D :func:`confiner.model.build_model` and the
3D :func:`confiner.model._build3d.build_model_3d`) and :meth:`Model.assemble` composes.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confiner.config import Config
from confiner.contact import ContactSet, MortarContact, PlaneContact, SampledPlaneContact
from confiner.fem import SolidBody
from confiner.fem._global_term import GlobalTerm
from confiner.fem._kinematics import Kinematics
from confiner.mesh import ConfinerMesh
from confiner.model._constraints import DofConstraints
from confiner.model._problem import Problem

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
        constraints: DofConstraints | None = None,
    ) -> Model:
        """Join bodies, contact pairs, supports and global terms into a model.

        Every region of ``mesh`` needs a body of the same name. ``terms`` are
        energies of many DOFs at once (the volume penalty of eq. 32-33);
        ``constraints`` DOFs that follow others (the 3D gel's hanging nodes).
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
            constraints=constraints,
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
    def cell_glass(self) -> SampledPlaneContact | PlaneContact:
        """The cell-glass contact pair."""
        pair = self.contacts["cell-glass"]
        assert isinstance(pair, SampledPlaneContact | PlaneContact)
        return pair

    @property
    def gel_glass(self) -> SampledPlaneContact | PlaneContact:
        """The gel-glass contact pair."""
        pair = self.contacts["gel-glass"]
        assert isinstance(pair, SampledPlaneContact | PlaneContact)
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
