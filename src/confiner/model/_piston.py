r"""The pressure load as a dead load on a rigid piston whose travel is an unknown.

The piston (the gel's top, bonded to the slide) moves as one rigid body: every
vertical DOF of the gel top is tied to one unknown w, the piston's vertical
displacement (w = -delta). The vacuum's pressure is a dead force F = P A on it, so
the total potential energy is

    Pi(q, w) = W(q, w) + C(q, w) + F w

(W strain energy, C the augmented-Lagrangian contact term) and its stationarity in
w is the force balance: the gel's reaction on the piston equals F. Newton then
solves for the travel with everything else, at a given force. The load parameter
of :meth:`PistonForceProblem.displacement` is F: the problem keeps it for the
energy and gradient that follow (every caller in the solver evaluates them at the
load of its last ``displacement`` call).

Why (issue 20): the pressure mode used to ramp the travel and search it by regula
falsi on the force. Once the far-field gel rests on the glass the force grows by
the slab's stiffness per unit travel (M A / H, thousands of E_gel D0 on the
default gel) and before that by the cell's alone (~1): the travel hardly moves
with P below the kink and the force jumps above it, and every trial of the search
was a full re-solve and equilibration at a new travel. Under a dead force the
tangent carries the piston's stiffness itself, whatever it is.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.model._global_terms import add_term_gradients
from confiner.model._problem import EnergyParts, Problem

Array = NDArray[np.float64]


class PistonForceProblem(Problem):
    """A :class:`Problem` whose piston travel is free and loaded by a force.

    Parameters
    ----------
    base : Problem
        The displacement-driven problem: its loaded DOFs (the gel top, z) are the
        only ones with a non-zero load pattern, all prescribed.

    Notes
    -----
    The unknowns are the base problem's free DOFs followed by w, the piston's
    vertical displacement / D0 (negative downwards). The load parameter is the
    piston force / (E_gel D0^2) (axisymmetric: total; plane strain: per unit depth
    of the half model; 3D: the whole piston's, of which a quarter or half model
    carries 1 / ``force_scale``).
    """

    def __init__(self, base: Problem) -> None:
        loaded = np.asarray(base.loaded_dofs, dtype=np.int64)
        moved = np.flatnonzero(base.load_pattern)
        if not np.array_equal(np.sort(moved), np.sort(loaded)):
            raise ValueError("the load pattern must move exactly the piston's loaded DOFs")
        super().__init__(
            base.points,
            base.bodies,
            base.contacts,
            base.prescribed,
            np.zeros(base.n_dofs),
            loaded,
            terms=base.terms,
            constraints=base.constraints,
        )
        # The base's free DOFs keep their numbers; the piston's DOFs share the last one.
        tied = self.reduced_index.copy()
        tied[loaded] = len(self.free_dofs)
        self._set_unknowns(tied)
        self.force = 0.0
        # A symmetry model (3D quarter, half) carries this share of the piston's force.
        self.force_scale = base.force_scale
        #: The displacement-driven problem (same bodies, contacts and multipliers).
        self.base = base

    @property
    def n_free(self) -> int:
        """Number of unknowns: the free DOFs and the piston's displacement."""
        return len(self.free_dofs) + 1

    def displacement(self, q: Array, load: float) -> Array:
        """Global displacement vector; ``load`` is the piston force (kept for the energy)."""
        self.force = float(load)
        u = np.zeros(self.n_dofs)
        u[self.free_dofs] = q[:-1]
        u[self.loaded_dofs] = q[-1]
        return self._constrained(u)

    def reduce_columns(self, full: Array) -> Array:
        """Rows of the unknowns of a (n_dofs, k) array: the free DOFs', and the sum of
        the piston DOFs' rows for the piston's displacement (they move as one)."""
        full = self.handed_on(full)
        return np.vstack([full[self.free_dofs], full[self.loaded_dofs].sum(axis=0)])

    def travel(self, q: Array) -> float:
        """Piston travel delta / D0 (positive downwards) of the unknowns ``q``."""
        return float(-q[-1])

    def base_unknowns(self, q: Array) -> Array:
        """The base problem's free DOFs of the unknowns ``q``."""
        return q[:-1].copy()

    def unknowns(self, q_base: Array, travel: float) -> Array:
        """The unknowns of a base state: its free DOFs and the piston at -travel."""
        return np.concatenate([q_base, [-travel]])

    def energy(self, u: Array) -> EnergyParts:
        """Strain energy plus the dead load's potential F w, and the contact energy (of
        the modelled part: a symmetry model carries F / ``force_scale``)."""
        parts = super().energy(u)
        load_potential = self.force / self.force_scale * float(u[self.loaded_dofs[0]])
        return EnergyParts(parts.elastic + load_potential, parts.contact, parts.terms)

    def gradient(self, u: Array) -> tuple[Array, Array]:
        """Gradient in the unknowns (last entry: reaction on the piston + F) and f_int."""
        f_int = self.internal_force(u)
        total = self.handed_on(add_term_gradients(f_int + self.contact_force(u), self.terms, u))
        out = np.empty(self.n_free)
        out[:-1] = total[self.free_dofs]
        out[-1] = float(total[self.loaded_dofs].sum()) + self.force / self.force_scale
        return out, f_int
