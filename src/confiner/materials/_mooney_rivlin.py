"""Compressible Mooney-Rivlin law in the style of seed eq. (5), stress-free at F = I."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from confiner.materials._base import Array, CompiledLaw
from confiner.materials._log_volumetric import log_energy, log_stress, log_tangent
from confiner.materials._neo_hooke import LogVolumetric, lame_parameters

_IDENTITY4 = np.einsum("ik,JL->iJkL", np.eye(3), np.eye(3))

#: Largest C01 / (C10 + C01) accepted (1 would leave no I1 term).
MAX_C01_FRACTION = 0.9


def mooney_rivlin_lambda(youngs_modulus: float, poisson_ratio: float, c01_fraction: float) -> float:
    """The (ln J)^2 coefficient that gives the small-strain E and nu exactly.

    lambda = lambda_Lame - 4 C01 = lambda_Lame - 2 f mu (the I2 term adds 4 C01 to the
    small-strain first Lamé parameter; see :class:`MooneyRivlin`).
    """
    mu, lmbda = lame_parameters(youngs_modulus, poisson_ratio)
    return lmbda - 2.0 * c01_fraction * mu


@dataclass(frozen=True)
class MooneyRivlin:
    r"""Compressible Mooney-Rivlin law, stress-free at F = I (eq. 5 style).

    .. math::
        \Psi = C_{10} (I_1 - 3) + C_{01} (I_2 - 3) - 2 (C_{10} + 2 C_{01}) \ln J
        + \frac{\lambda}{2} (\ln J)^2

    with :math:`I_1 = \mathrm{tr}\,C`, :math:`I_2 = \tfrac12 (I_1^2 - C:C)`,
    :math:`C = F^T F`.

    Parameters
    ----------
    c10, c01 : float
        Moduli of the I1 and I2 terms (in units of the gel's Young's modulus).
    lmbda : float
        Coefficient of the (ln J)^2 term (same units), >= 0.

    Notes
    -----
    About F = I, with E the Green-Lagrange strain, :math:`\Psi \approx 2 (C_{10} + C_{01})
    E:E + (\lambda/2 + 2 C_{01}) (\mathrm{tr} E)^2`: the small-strain shear modulus is
    :math:`\mu_0 = 2 (C_{10} + C_{01})` and the first Lamé parameter
    :math:`\lambda + 4 C_{01}`. :meth:`from_youngs` therefore takes
    :math:`\lambda = \lambda_{Lame} - 4 C_{01}`, so that the small-strain Young's modulus
    and Poisson's ratio are exactly the given ones. C01 = 0 is :class:`NeoHooke`
    (C10 = mu / 2).

    Stress :math:`P = 2 C_{10} F + 2 C_{01} (I_1 F - F C) + (\lambda \ln J - m) F^{-T}`,
    m = 2 (C10 + 2 C01).
    """

    c10: float
    c01: float
    lmbda: float

    @classmethod
    def from_youngs(
        cls, youngs_modulus: float, poisson_ratio: float, c01_fraction: float = 0.0
    ) -> MooneyRivlin:
        """The law with small-strain E and nu, C01 / (C10 + C01) = ``c01_fraction``.

        Raises
        ------
        ValueError
            If the fraction is outside [0, 0.9] or the (ln J)^2 coefficient
            lambda_Lame - 4 C01 would be negative (nu < f / (1 + 2 f)).
        """
        if not 0.0 <= c01_fraction <= MAX_C01_FRACTION:
            raise ValueError(f"c01_fraction must be in [0, {MAX_C01_FRACTION}], got {c01_fraction}")
        mu, _ = lame_parameters(youngs_modulus, poisson_ratio)
        lmbda = mooney_rivlin_lambda(youngs_modulus, poisson_ratio, c01_fraction)
        if lmbda < 0.0:
            raise ValueError(
                f"c01_fraction {c01_fraction} with nu {poisson_ratio} needs a negative (ln J)^2 "
                f"coefficient; use nu >= {c01_fraction / (1.0 + 2.0 * c01_fraction):.4g}"
            )
        return cls(c10=0.5 * (1.0 - c01_fraction) * mu, c01=0.5 * c01_fraction * mu, lmbda=lmbda)

    @property
    def mu(self) -> float:
        """Small-strain shear modulus 2 (C10 + C01)."""
        return 2.0 * (self.c10 + self.c01)

    @property
    def _m(self) -> float:
        return 2.0 * (self.c10 + 2.0 * self.c01)

    def compiled_law(self) -> CompiledLaw | None:
        """The compiled kernels (:mod:`confiner.fem._compiled_laws`); None for a subclass."""
        if type(self) is not MooneyRivlin:
            return None
        return CompiledLaw("mooney_rivlin", (self.c10, self.c01, self.lmbda))

    def scaled(self, factor: float) -> MooneyRivlin:
        """The same law with every modulus multiplied by ``factor``."""
        return MooneyRivlin(self.c10 * factor, self.c01 * factor, self.lmbda * factor)

    def split_volumetric(self, keep_pointwise: float = 0.0) -> tuple[MooneyRivlin, LogVolumetric]:
        """This law with lambda_k = min(keep_pointwise * mu, lambda), and
        (lambda - lambda_k)/2 (ln J)^2 (see :meth:`NeoHooke.split_volumetric`)."""
        if keep_pointwise < 0.0:
            raise ValueError(f"keep_pointwise must be >= 0, got {keep_pointwise}")
        kept = min(keep_pointwise * self.mu, self.lmbda)
        return MooneyRivlin(self.c10, self.c01, kept), LogVolumetric(self.lmbda - kept)

    def energy(self, F: Array) -> Array:
        """Strain-energy density, zero at F = I; +inf where J <= 0."""
        C = np.einsum("...kI,...kJ->...IJ", F, F)
        i1 = np.einsum("...II->...", C)
        i2 = 0.5 * (i1**2 - np.einsum("...IJ,...IJ->...", C, C))
        vol, J = log_energy(F, self._m, self.lmbda)
        psi = self.c10 * (i1 - 3.0) + self.c01 * (i2 - 3.0) + vol
        return np.where(J > 0.0, psi, np.inf)

    def stress(self, F: Array) -> Array:
        """First Piola-Kirchhoff stress."""
        i1 = np.einsum("...iJ,...iJ->...", F, F)[..., None, None]
        FC = np.einsum("...iK,...jK,...jJ->...iJ", F, F, F)
        iso = 2.0 * self.c10 * F + 2.0 * self.c01 * (i1 * F - FC)
        return iso + log_stress(F, self._m, self.lmbda)

    def tangent(self, F: Array) -> Array:
        """Material tangent dP/dF (closed form)."""
        i1 = np.einsum("...iJ,...iJ->...", F, F)[..., None, None, None, None]
        C = np.einsum("...kI,...kJ->...IJ", F, F)
        B = np.einsum("...iK,...jK->...ij", F, F)
        eye = np.eye(3)
        FF = F[..., :, :, None, None] * F[..., None, None, :, :]  # F_iJ F_kL
        cross = np.einsum("...iL,...kJ->...iJkL", F, F)  # F_iL F_kJ
        dC = np.einsum("ik,...LJ->...iJkL", eye, C)  # d_ik C_LJ
        dB = np.einsum("...ik,JL->...iJkL", B, eye)  # B_ik d_JL
        iso = 2.0 * self.c10 * _IDENTITY4 + 2.0 * self.c01 * (
            2.0 * FF + i1 * _IDENTITY4 - dC - cross - dB
        )
        return iso + log_tangent(F, self._m, self.lmbda)
