"""The neo-Hooke law of Abaqus and CalculiX (for cross-checks against those codes)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from confiner.materials._base import Array
from confiner.materials._neo_hooke import lame_parameters
from confiner.materials._tensor import det3, inv3

_IDENTITY4 = np.einsum("ik,JL->iJkL", np.eye(3), np.eye(3))


@dataclass(frozen=True)
class IsochoricNeoHooke:
    r"""Neo-Hooke with an isochoric first invariant (``*HYPERELASTIC, NEO HOOKE``).

    .. math::
        \Psi = C_{10} (\bar I_1 - 3) + \frac{1}{D_1} (J - 1)^2,
        \qquad \bar I_1 = J^{-2/3} I_1

    With C10 = mu/2 and D1 = 2/K (K = lambda + 2 mu / 3) it has the same
    small-strain moduli as seed eq. (5); it differs at finite strain, mainly in its
    volumetric term. Used to separate the material-law difference from the rest
    of a CalculiX comparison.
    """

    c10: float
    d1: float

    @classmethod
    def from_youngs(cls, youngs_modulus: float, poisson_ratio: float) -> IsochoricNeoHooke:
        """The law with the small-strain E and nu of :class:`NeoHooke.from_youngs`."""
        mu, lmbda = lame_parameters(youngs_modulus, poisson_ratio)
        return cls(c10=0.5 * mu, d1=2.0 / (lmbda + 2.0 * mu / 3.0))

    def scaled(self, factor: float) -> IsochoricNeoHooke:
        """Every modulus times ``factor``."""
        return IsochoricNeoHooke(self.c10 * factor, self.d1 / factor)

    def energy(self, F: Array) -> Array:
        """Strain-energy density; +inf where J <= 0."""
        J = det3(F)
        safe = np.where(J > 0.0, J, 1.0)
        i1 = np.einsum("...iJ,...iJ->...", F, F)
        psi = self.c10 * (safe ** (-2.0 / 3.0) * i1 - 3.0) + (J - 1.0) ** 2 / self.d1
        return np.where(J > 0.0, psi, np.inf)

    def stress(self, F: Array) -> Array:
        """P = 2 C10 J^(-2/3) (F - I1/3 F^-T) + 2/D1 (J - 1) J F^-T."""
        F_inv, J = inv3(F)
        F_inv_t = np.swapaxes(F_inv, -1, -2)
        i1 = np.einsum("...iJ,...iJ->...", F, F)[..., None, None]
        a = (J ** (-2.0 / 3.0))[..., None, None]
        vol = (2.0 / self.d1 * (J - 1.0) * J)[..., None, None]
        return 2.0 * self.c10 * a * (F - i1 / 3.0 * F_inv_t) + vol * F_inv_t

    def tangent(self, F: Array) -> Array:
        """dP/dF (closed form)."""
        F_inv, J = inv3(F)
        Fi_t = np.swapaxes(F_inv, -1, -2)  # Fi_t[i, J] = F^-1_Ji
        i1 = np.einsum("...iJ,...iJ->...", F, F)[..., None, None, None, None]
        a = (J ** (-2.0 / 3.0))[..., None, None, None, None]
        mu = 2.0 * self.c10
        ab = Fi_t[..., :, :, None, None]  # F^-1_Ji   at [i, J, ., .]
        cd = Fi_t[..., None, None, :, :]  # F^-1_Lk   at [., ., k, L]
        F_ij = F[..., :, :, None, None]
        F_kl = F[..., None, None, :, :]
        # F^-1_Jk F^-1_Li at [i, J, k, L]
        cross = np.einsum("...Jk,...Li->...iJkL", F_inv, F_inv)
        iso = (
            mu
            * a
            * (
                _IDENTITY4
                - 2.0 / 3.0 * cd * F_ij
                - 2.0 / 3.0 * F_kl * ab
                + 2.0 / 9.0 * i1 * cd * ab
                + i1 / 3.0 * cross
            )
        )
        k = 2.0 / self.d1
        Jx = J[..., None, None, None, None]
        vol = k * ((2.0 * Jx - 1.0) * Jx * cd * ab - (Jx**2 - Jx) * cross)
        return iso + vol
