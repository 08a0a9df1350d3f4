r"""An incompressible Newtonian liquid as an incremental potential (the fluid interior).

Within a load step of duration dt from the committed deformation F_n, the
relative deformation is F_rel = F F_n^{-1}, its Green strain
E = (F_rel^T F_rel - I) / 2 = (F_n^{-T} C F_n^{-1} - I) / 2, and the step's
potential per reference volume is

.. math::
    W(F) = J_n \frac{\eta}{\Delta t} |\operatorname{dev} E|^2
         + W_{\text{nH}}(F; \mu_s, K),

the dissipation of the step over the volume at t_n (backward Euler: E ~ D dt)
plus a neo-Hooke law of a tiny shear modulus mu_s (conditioning: it fixes the
rigid-free shear modes of a fluid at rest; it is the only elastic memory of the
reference) and a bulk modulus K that holds J = 1 at the Gauss points (the volume
itself is held by the seed's volume penalty, :mod:`confiner.fem._volume_penalty`).

For small steps, sigma = (1/J) P F^T -> 2 eta dev D + sigma_elastic: the Newtonian
stress (``tests/unit/test_fluid_law.py``). The potential depends on F through C
only (objective), and Newton keeps a symmetric tangent:

    S = 2 k G dev(E) G^T,  G = F_n^{-1},  k = J_n eta / dt,
    C_IJKL = 2 k (B_IK B_JL (sym.) - B_IJ B_KL / 3),  B = G G^T,
    A_iJkL = delta_ik S_JL + F_iI F_kK C_IJKL.

State: F at the last committed step, per Gauss point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from confiner.materials._base import Array, Hyperelastic
from confiner.materials._neo_hooke import NeoHooke
from confiner.materials._tensor import det3, inv3

#: The fluid's Gauss-point bulk modulus K and conditioning shear modulus mu_s, per unit
#: of the surrounding stiffness (:meth:`NewtonianFluid.for_cell`).
FLUID_BULK_FACTOR = 10.0
FLUID_SHEAR_FACTOR = 1e-4


@dataclass(frozen=True)
class ViscousStep:
    """The step's incremental potential of a :class:`NewtonianFluid` (a Hyperelastic law)."""

    elastic: NeoHooke
    previous: Array  # F_n, (..., 3, 3)
    rate: float  # eta / dt

    def _parts(self, F: Array) -> tuple[Array, Array, Array]:
        """k (per point), G = F_n^{-1}, dev E."""
        G, _ = inv3(self.previous)
        k = self.rate * det3(self.previous)
        C = np.einsum("...kI,...kJ->...IJ", F, F)
        E = 0.5 * (np.einsum("...KI,...KL,...LJ->...IJ", G, C, G) - np.eye(3))
        dev = E - np.einsum("...ii->...", E)[..., None, None] * np.eye(3) / 3.0
        return k, G, dev

    def energy(self, F: Array) -> Array:
        """W(F): the step's dissipation plus the elastic part (+inf where J <= 0)."""
        k, _, dev = self._parts(F)
        return self.elastic.energy(F) + k * np.einsum("...ij,...ij->...", dev, dev)

    def stress(self, F: Array) -> Array:
        """P = F S + P_elastic."""
        k, G, dev = self._parts(F)
        S = 2.0 * k[..., None, None] * np.einsum("...IA,...AB,...JB->...IJ", G, dev, G)
        return self.elastic.stress(F) + np.einsum("...iI,...IJ->...iJ", F, S)

    def tangent(self, F: Array) -> Array:
        """dP/dF (closed form, module notes)."""
        k, G, dev = self._parts(F)
        S = 2.0 * k[..., None, None] * np.einsum("...IA,...AB,...JB->...IJ", G, dev, G)
        B = np.einsum("...IA,...JA->...IJ", G, G)
        k4 = k[..., None, None, None, None]
        CC = (
            2.0
            * k4
            * (
                0.5
                * (
                    np.einsum("...IK,...JL->...IJKL", B, B)
                    + np.einsum("...IL,...JK->...IJKL", B, B)
                )
                - np.einsum("...IJ,...KL->...IJKL", B, B) / 3.0
            )
        )
        A = np.einsum("ik,...JL->...iJkL", np.eye(3), S)
        A = A + np.einsum("...iI,...kK,...IJKL->...iJkL", F, F, CC)
        return self.elastic.tangent(F) + A

    def scaled(self, factor: float) -> Hyperelastic:
        """Every modulus (and the viscosity) multiplied by ``factor``."""
        return ViscousStep(self.elastic.scaled(factor), self.previous, factor * self.rate)


@dataclass(frozen=True)
class NewtonianFluid:
    """An incompressible Newtonian liquid of viscosity ``viscosity`` (a StatefulLaw).

    Parameters
    ----------
    viscosity : float
        eta / (E_gel t_s), > 0 (t_s the time scale of the load program, seconds).
    bulk_modulus : float
        K / E_gel: the Gauss-point volumetric stiffness that holds J = 1.
    shear_modulus : float
        mu_s / E_gel: the tiny elastic shear (conditioning), >= 0.

    Examples
    --------
    >>> import numpy as np
    >>> fluid = NewtonianFluid(viscosity=2.0, bulk_modulus=10.0, shear_modulus=0.0)
    >>> state = fluid.initial_state((1,))
    >>> dt, rate = 1e-6, 0.3  # a simple shear at the rate 0.3
    >>> F = np.eye(3) + dt * rate * np.eye(3)[[0]].T @ np.eye(3)[[1]]
    >>> sigma = fluid.incremental(state, dt).stress(F[None])[0] @ F.T / np.linalg.det(F)
    >>> round(float(sigma[0, 1]), 6)  # 2 eta D_xy = eta * rate
    0.6
    """

    viscosity: float
    bulk_modulus: float
    shear_modulus: float = 0.0

    def __post_init__(self) -> None:
        if not self.viscosity > 0.0:
            raise ValueError(f"the viscosity must be > 0, got {self.viscosity!r}")
        if not self.bulk_modulus > 0.0:
            raise ValueError(f"the bulk modulus must be > 0, got {self.bulk_modulus!r}")
        if not self.shear_modulus >= 0.0:
            raise ValueError(f"the shear modulus must be >= 0, got {self.shear_modulus!r}")

    @classmethod
    def for_cell(cls, viscosity: float, stiffness: float) -> NewtonianFluid:
        """The interior of a cell whose stiffest part has the modulus ``stiffness`` (E_gel):
        K = 10 max(1, stiffness), mu_s = 1e-4 max(1, stiffness)."""
        scale = max(1.0, float(stiffness))
        return cls(viscosity, FLUID_BULK_FACTOR * scale, FLUID_SHEAR_FACTOR * scale)

    @property
    def _elastic(self) -> NeoHooke:
        return NeoHooke(mu=self.shear_modulus, lmbda=self.bulk_modulus)

    # A law at rest (an infinitely slow step): the elastic part alone.
    def energy(self, F: Array) -> Array:
        """The elastic part's energy (the fluid at rest)."""
        return self._elastic.energy(F)

    def stress(self, F: Array) -> Array:
        """The elastic part's stress (the fluid at rest)."""
        return self._elastic.stress(F)

    def tangent(self, F: Array) -> Array:
        """The elastic part's tangent (the fluid at rest)."""
        return self._elastic.tangent(F)

    def scaled(self, factor: float) -> Hyperelastic:
        """Every modulus and the viscosity multiplied by ``factor``."""
        return NewtonianFluid(
            self.viscosity * factor, self.bulk_modulus * factor, self.shear_modulus * factor
        )

    def initial_state(self, shape: tuple[int, ...]) -> Array:
        """F_n = I at every point of ``shape``."""
        return np.broadcast_to(np.eye(3), (*shape, 3, 3)).copy()

    def incremental(self, state: Array, dt: float) -> Hyperelastic:
        """The step's potential from the committed F_n (``state``) over ``dt`` (t_s)."""
        return ViscousStep(self._elastic, state, self.viscosity / dt)

    def updated_state(self, F: Array, state: Array, dt: float) -> Array:
        """F at the end of the step."""
        return np.array(F, copy=True)
