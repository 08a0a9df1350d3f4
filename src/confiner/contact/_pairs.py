"""Frictionless contact constraints treated by an augmented Lagrangian.

Each contact point i with reference weight w_i, penalty p_i and multiplier
lambda_i >= 0 (a contact pressure) adds the energy

    Phi_i = w_i / (2 p_i) * <lambda_i - p_i g_i>_+^2

to the total potential. For fixed multipliers this is a smooth-enough energy that
Newton minimises; the Uzawa update lambda_i <- <lambda_i - p_i g_i>_+ between
solves drives the gaps to zero, so the converged answer does not depend on p.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from confiner.contact._mortar import MortarContact
from confiner.contact._plane_edges import SampledPlaneContact
from confiner.contact._surface import SurfacePoints
from confiner.contact._terms import ContactContribution, al_terms, stencil_dofs

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass
class PlaneContact:
    """Contact of surface points with the rigid plane ``x[axis] >= level`` (the glass)."""

    name: str
    surface: SurfacePoints
    penalty: Array
    axis: int = 1
    level: float = 0.0
    multiplier: Array = field(init=False)

    def __post_init__(self) -> None:
        self.multiplier = np.zeros(len(self.surface))

    def coupled_dofs(self) -> IntArray:
        """Every DOF this contact can couple (its slave nodes; the plane is rigid)."""
        return stencil_dofs(self.surface.nodes[:, None]).ravel()

    def gaps(self, x: Array) -> Array:
        """Current gaps of all points."""
        return self.surface.positions(x)[:, self.axis] - self.level

    def contribution(
        self, x: Array, geometric: bool = True, convex: bool = False
    ) -> ContactContribution:
        """Energy and derivatives at nodal positions ``x``.

        The Hessian blocks of a plane are PSD already (``convex`` is accepted for
        the common interface).
        """
        g = self.gaps(x)
        energy, d_gap, d2_gap, active = al_terms(
            g, self.surface.weight, self.penalty, self.multiplier
        )
        nodes = self.surface.nodes[active][:, None]
        dg = np.zeros((len(nodes), 2))
        dg[:, self.axis] = 1.0
        grad = d_gap[active, None] * dg
        hess = d2_gap[active, None, None] * dg[:, :, None] * dg[:, None, :]
        return ContactContribution(float(energy.sum()), [(stencil_dofs(nodes), grad, hess)])

    def force_blocks(self, x: Array) -> list[tuple[IntArray, Array]]:
        """Energy gradient only, as (dofs (k, 2), grad (k, 2)) blocks (the residual path)."""
        g = self.gaps(x)
        _, d_gap, _, active = al_terms(g, self.surface.weight, self.penalty, self.multiplier)
        nodes = self.surface.nodes[active][:, None]
        grad = np.zeros((len(nodes), 2))
        grad[:, self.axis] = d_gap[active]
        return [(stencil_dofs(nodes), grad)]

    def energy(self, x: Array) -> float:
        """Augmented-Lagrangian energy only (no derivatives; line-search path)."""
        e, _, _, _ = al_terms(self.gaps(x), self.surface.weight, self.penalty, self.multiplier)
        return float(e.sum())

    def point_gaps(self, x: Array) -> Array:
        """Gaps at the contact points (the nodes)."""
        return self.gaps(x)

    def positions(self, x: Array) -> Array:
        """Current positions of the contact nodes."""
        return self.surface.positions(x)

    def pressure(self, x: Array) -> Array:
        """Contact pressure <lambda - p g>_+ at every point."""
        return np.maximum(self.multiplier - self.penalty * self.gaps(x), 0.0)

    def nodal_pressure(self, x: Array) -> tuple[IntArray, Array]:
        """Pressure at the contact nodes: (node ids, pressure)."""
        return self.surface.nodes, self.pressure(x)

    def update_multipliers(self, x: Array) -> None:
        """Uzawa update of the multipliers."""
        self.multiplier = self.pressure(x)


ContactSet = PlaneContact | MortarContact | SampledPlaneContact
