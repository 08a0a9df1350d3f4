"""The assembled confiner problem: bodies, contact sets, constraints and load."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from confiner.contact import ContactSet
from confiner.contact._terms import kkt_residual
from confiner.fem import ReducedAssembler, SolidBody
from confiner.fem._constrained_matrix import ConstrainedMatrix
from confiner.fem._global_term import GlobalTerm
from confiner.model._constraints import DofConstraints
from confiner.model._global_terms import add_term_gradients, term_tangent
from confiner.solver._low_rank import LowRankTangent

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class ProblemState:
    """Everything a load step changes besides the displacements: the contact
    multipliers, the bodies' material histories and the time."""

    multipliers: tuple[Array, ...]
    materials: tuple[object, ...]
    time: float


@dataclass(frozen=True)
class EnergyParts:
    """Total potential energy split by source."""

    elastic: float
    contact: float
    #: Global terms (the volume penalties); 0 without any.
    terms: float = 0.0

    @property
    def total(self) -> float:
        """Sum of the parts."""
        return self.elastic + self.contact + self.terms


class Problem:
    """Bodies + contact + Dirichlet constraints with one scalar load parameter.

    It is what the solver works on (:class:`confiner.solver.NonlinearProblem`).

    Displacements are ``u = u_load * load + scatter(q)`` where ``q`` are the free
    DOFs and ``u_load`` is the pattern of prescribed displacements per unit load.

    Parameters
    ----------
    points : ndarray, shape (n, dim)
        Reference nodal coordinates.
    bodies : sequence of SolidBody
    contacts : sequence of ContactSet
    prescribed : ndarray of bool, shape (dim n,)
        DOFs with prescribed displacement.
    load_pattern : ndarray, shape (dim n,)
        Prescribed displacement per unit load (zero where fixed).
    loaded_dofs : ndarray of int
        DOFs whose reaction is the piston force (the gel top, z direction).
    terms : sequence of GlobalTerm, optional
        Energy terms coupling many DOFs (volume penalties): added to the energy and
        gradient; with any, :meth:`tangent` returns a
        :class:`~confiner.solver._low_rank.LowRankTangent`.
    constraints : DofConstraints, optional
        DOFs that follow others (the 3D gel's hanging nodes): not unknowns; the
        displacement fills them in, the gradient and tangent are P^T g and P^T K P
        (:mod:`confiner.model._constraints`).
    """

    def __init__(
        self,
        points: Array,
        bodies: Sequence[SolidBody],
        contacts: Sequence[ContactSet],
        prescribed: NDArray[np.bool_],
        load_pattern: Array,
        loaded_dofs: IntArray,
        terms: Sequence[GlobalTerm] = (),
        constraints: DofConstraints | None = None,
    ) -> None:
        self.points = np.asarray(points, dtype=float)
        self.bodies = list(bodies)
        self.contacts = list(contacts)
        self.dim = self.points.shape[1]
        self.n_dofs = self.dim * len(self.points)
        #: Time of the state being solved for (the end of the running step).
        self.time = 0.0
        self.prescribed = np.asarray(prescribed, dtype=bool)
        self.load_pattern = np.where(self.prescribed, load_pattern, 0.0)
        self.loaded_dofs = np.asarray(loaded_dofs, dtype=np.int64)
        self.constraints = constraints if constraints is not None and len(constraints) else None
        reduced = np.full(self.n_dofs, -1, dtype=np.int64)
        free = ~self.prescribed
        if self.constraints is not None:
            free[self.constraints.slaves] = False
        reduced[free] = np.arange(int(free.sum()))
        self.free_dofs = np.flatnonzero(free)
        self.roundoff_floor = 0.0
        #: The whole piston's force over the modelled part's (4 for a 3D quarter model).
        self.force_scale = 1.0
        #: Seconds spent in contact (energies, forces, tangent blocks) and in the bodies'
        #: convexified element tangents, summed over every call (profiling only).
        self.contact_time = 0.0
        self.projection_time = 0.0
        self.terms = list(terms)
        self._set_unknowns(reduced)

    def _set_unknowns(self, reduced: IntArray) -> None:
        """Adopt ``reduced`` (each DOF's unknown, -1 where prescribed or constrained):
        the assembler works on the unknowns followed by the constrained DOFs, and the
        prolongation P maps those onto the unknowns."""
        self.reduced_index = reduced
        extended = reduced.copy()
        self._constrained_matrix: ConstrainedMatrix | None = None
        if self.constraints is not None:
            n_unknowns = int(reduced.max()) + 1
            slaves = self.constraints.slaves
            extended[slaves] = n_unknowns + np.arange(len(slaves))
            self._constrained_matrix = ConstrainedMatrix(
                self.constraints.prolongation(reduced, n_unknowns)
            )
        # The contact couplings join the matrix pattern as they appear (see ReducedAssembler).
        zones = [c.coupled_dofs() for c in self.contacts] + [t.dofs.ravel() for t in self.terms]
        self.assembler = ReducedAssembler(
            extended,
            [b.dofs for b in self.bodies],
            extra_dofs=np.concatenate(zones) if zones else None,
        )

    def _constrained(self, u: Array) -> Array:
        """``u`` with the constrained DOFs filled in from their masters (in place)."""
        if self.constraints is not None:
            self.constraints.apply(u)
        return u

    def handed_on(self, full: Array) -> Array:
        """P^T of a global vector or (n_dofs, k) array: each constrained DOF's entry
        handed on to its masters (their rows are then zero)."""
        return full if self.constraints is None else self.constraints.transpose(full)

    def _reduced_matrix(self, K: sp.csr_matrix) -> sp.csr_matrix:
        """P^T K P: the assembled matrix on the unknowns (its pattern fixed by K's)."""
        if self._constrained_matrix is None:
            return K
        return self._constrained_matrix(K)

    @property
    def n_free(self) -> int:
        """Number of unknowns."""
        return len(self.free_dofs)

    def displacement(self, q: Array, load: float) -> Array:
        """Global displacement vector from free DOFs and load parameter."""
        u = self.load_pattern * load
        u[self.free_dofs] = q
        return self._constrained(u)

    def positions(self, u: Array) -> Array:
        """Current nodal positions, shape (n, dim)."""
        return self.points + u.reshape(-1, self.dim)

    def energy(self, u: Array) -> EnergyParts:
        """Elastic and contact energy."""
        x = self.positions(u)
        elastic = sum(b.energy(u) for b in self.bodies)
        t0 = time.perf_counter()
        contact = sum(c.energy(x) for c in self.contacts)
        self.contact_time += time.perf_counter() - t0
        terms = float(sum(t.energy(u) for t in self.terms))
        return EnergyParts(float(elastic), float(contact), terms)

    def internal_force(self, u: Array) -> Array:
        """Global (all-DOF) elastic internal-force vector.

        Also records ``self.roundoff_floor``: the norm of the sum of the absolute
        element contributions times machine epsilon, the level below which the
        assembled residual is round-off.
        """
        parts = [b.element_forces(u) for b in self.bodies]
        magnitude = self.assembler.full_vector([np.abs(p) for p in parts], self.n_dofs)
        self.roundoff_floor = float(np.finfo(float).eps * np.linalg.norm(magnitude[self.free_dofs]))
        return self.assembler.full_vector(parts, self.n_dofs)

    def contact_force(self, u: Array) -> Array:
        """Global contact force vector (gradient of the contact energy)."""
        t0 = time.perf_counter()
        x = self.positions(u)
        out = np.zeros(self.n_dofs)
        for c in self.contacts:
            for dofs, grad in c.force_blocks(x):
                out += np.bincount(dofs.ravel(), weights=grad.ravel(), minlength=self.n_dofs)
        self.contact_time += time.perf_counter() - t0
        return out

    def gradient(self, u: Array) -> tuple[Array, Array]:
        """Reduced gradient of the total energy and the full elastic force vector."""
        f_int = self.internal_force(u)
        total = add_term_gradients(f_int + self.contact_force(u), self.terms, u)
        return self.handed_on(total)[self.free_dofs], f_int

    def tangent(
        self, u: Array, geometric: bool = True, convex: bool = False
    ) -> sp.csr_matrix | LowRankTangent:
        """Reduced tangent matrix (Hessian of the total energy).

        With ``convex``, a positive semi-definite tangent whose Newton step
        descends even where the exact one is indefinite: the bodies' material
        tangents projected onto the PSD cone at every Gauss point
        (:meth:`~confiner.fem.SolidBody.element_stiffness`) and every contact
        block projected (:func:`confiner.fem._psd.project_psd`). With global terms,
        their local blocks join the sparse matrix and their low-rank parts stay
        apart (:func:`~confiner.model._global_terms.term_tangent`).
        """
        t0 = time.perf_counter()
        x = self.positions(u)
        blocks = [
            (dofs, hess)
            for c in self.contacts
            for dofs, _, hess in c.contribution(x, geometric=geometric, convex=convex).blocks
            if len(dofs)
        ]
        self.contact_time += time.perf_counter() - t0
        if convex:
            t0 = time.perf_counter()
            matrices = [b.element_stiffness(u, convex=True) for b in self.bodies]
            self.projection_time += time.perf_counter() - t0
        else:
            matrices = [b.element_stiffness(u) for b in self.bodies]
        if self.terms:
            return term_tangent(
                self.assembler,
                self.reduce_columns,
                matrices,
                blocks,
                self.terms,
                u,
                convex,
                None if self._constrained_matrix is None else self._reduced_matrix,
            )
        return self._reduced_matrix(self.assembler.matrix(matrices, blocks=blocks))

    def reduce_columns(self, full: Array) -> Array:
        """Rows of the free DOFs of a (n_dofs, k) array (a low-rank factor)."""
        return self.handed_on(full)[self.free_dofs]

    def min_jacobian(self, u: Array) -> float:
        """Smallest volume ratio J over nodes, a 5x5 grid and the Gauss points of every element."""
        return min(b.min_jacobian(u) for b in self.bodies)

    def max_penetration(self, u: Array) -> float:
        """Largest penetration (negative gap) over all contact points, >= 0."""
        x = self.positions(u)
        worst = 0.0
        for c in self.contacts:
            g = c.gaps(x)
            if len(g):
                worst = max(worst, float(-g.min()))
        return worst

    def max_complementarity(self, u: Array) -> float:
        """Largest KKT residual of the contact constraints (D0), >= 0.

        Two-sided: a penetration, and a pressure that holds separated surfaces
        apart, both count (the size of the next Uzawa step, see
        :func:`confiner.contact._terms.kkt_residual`).
        """
        x = self.positions(u)
        worst = 0.0
        for c in self.contacts:
            r = kkt_residual(c.gaps(x), c.penalty, c.multiplier)
            if len(r):
                worst = max(worst, float(r.max()))
        return worst

    def max_point_penetration(self, u: Array) -> float:
        """Largest pointwise penetration (quadrature points of weighted-gap pairs), >= 0."""
        x = self.positions(u)
        worst = 0.0
        for c in self.contacts:
            g = c.point_gaps(x)
            if len(g):
                worst = max(worst, float(-g.min()))
        return worst

    def piston_force(self, f_int: Array) -> float:
        """Compressive force the piston exerts on the gel (positive pushing down)."""
        return float(-self.force_scale * f_int[self.loaded_dofs].sum())

    @property
    def stateful(self) -> bool:
        """Whether some body's material keeps a history."""
        return any(b.stateful for b in self.bodies)

    def snapshot(self) -> ProblemState:
        """The step state (multipliers, material histories, time), for :meth:`restore`."""
        return ProblemState(
            tuple(c.multiplier.copy() for c in self.contacts),
            tuple(b.save_state() for b in self.bodies),
            self.time,
        )

    def restore(self, state: ProblemState) -> None:
        """Go back to a :meth:`snapshot` (a step cut back)."""
        self.set_multipliers(state.multipliers)
        for body, saved in zip(self.bodies, state.materials, strict=True):
            body.restore_state(saved)
        self.time = state.time

    def begin_step(self, u_start: Array, time: float) -> None:
        """Start the step from the accepted state ``u_start`` to ``time``.

        Commits the material histories reached at ``u_start`` and gives every
        body the step's duration (history-dependent laws; others ignore it).
        """
        dt = time - self.time
        for body in self.bodies:
            body.begin_step(u_start, dt)
        self.time = time

    def multipliers(self) -> list[Array]:
        """Copies of the contact multipliers (for step cut-backs)."""
        return [c.multiplier.copy() for c in self.contacts]

    def set_multipliers(self, values: Sequence[Array]) -> None:
        """Restore contact multipliers."""
        for c, v in zip(self.contacts, values, strict=True):
            c.multiplier = v.copy()

    def set_penalties(self, values: Sequence[Array]) -> None:
        """Replace the per-point contact penalties (e.g. softer ones during the load ramp)."""
        for c, v in zip(self.contacts, values, strict=True):
            c.penalty = np.array(v, dtype=float, copy=True)

    def uzawa_multipliers(self, u: Array) -> list[Array]:
        """The Uzawa update <lambda - p g>_+ of every contact set (not applied)."""
        x = self.positions(u)
        return [c.pressure(x) for c in self.contacts]

    def penalties(self) -> list[Array]:
        """Per-point penalties of every contact set (the multiplier shapes)."""
        return [np.broadcast_to(c.penalty, c.multiplier.shape).astype(float) for c in self.contacts]

    def update_multipliers(self, u: Array) -> float:
        """Uzawa update of every contact set; returns the largest multiplier change."""
        x = self.positions(u)
        change = 0.0
        for c in self.contacts:
            old = c.multiplier
            c.update_multipliers(x)
            if len(old):
                change = max(change, float(np.abs(c.multiplier - old).max()))
        return change
