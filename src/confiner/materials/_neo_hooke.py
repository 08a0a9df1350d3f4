"""Compressible neo-Hookean material (seed thesis eq. 5)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from confiner.materials._base import Array, CompiledLaw
from confiner.materials._tensor import det3, inv3


def lame_parameters(youngs_modulus: float, poisson_ratio: float) -> tuple[float, float]:
    """Lamé parameters (mu, lambda) from Young's modulus and Poisson's ratio."""
    mu = youngs_modulus / (2.0 * (1.0 + poisson_ratio))
    lmbda = youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio))
    return mu, lmbda


_IDENTITY4 = np.einsum("ik,JL->iJkL", np.eye(3), np.eye(3))


@dataclass(frozen=True)
class NeoHooke:
    r"""Compressible neo-Hooke law of the seed thesis, eq. (5).

    .. math::
        \Psi = \frac{\mu}{2}(I_C - 3) - \mu \ln J + \frac{\lambda}{2} (\ln J)^2

    Parameters
    ----------
    mu : float
        Shear modulus (in units of the gel's Young's modulus inside confiner).
    lmbda : float
        First Lamé parameter (same units).

    Notes
    -----
    First Piola-Kirchhoff stress :math:`P = \mu (F - F^{-T}) + \lambda \ln J F^{-T}`,
    tangent :math:`A_{iJkL} = \mu \delta_{ik}\delta_{JL} + (\mu - \lambda \ln J)
    F^{-1}_{Li} F^{-1}_{Jk} + \lambda F^{-1}_{Ji} F^{-1}_{Lk}`.
    """

    mu: float
    lmbda: float

    @classmethod
    def from_youngs(cls, youngs_modulus: float, poisson_ratio: float) -> NeoHooke:
        """Build from Young's modulus E and Poisson's ratio nu."""
        mu, lmbda = lame_parameters(youngs_modulus, poisson_ratio)
        return cls(mu=mu, lmbda=lmbda)

    def compiled_law(self) -> CompiledLaw | None:
        """The compiled kernels of eq. (5) (:class:`confiner.fem._compiled.CompiledNeoHooke`).

        Only for this exact class: a subclass may change the energy, so it gets the
        numpy path unless it overrides this method.
        """
        if type(self) is not NeoHooke:
            return None
        return CompiledLaw("neo_hooke", (self.mu, self.lmbda))

    def split_volumetric(self, keep_pointwise: float = 0.0) -> tuple[NeoHooke, LogVolumetric]:
        r"""W = [\mu/2 (I_C - 3) - \mu \ln J + \lambda_k/2 (\ln J)^2]
        + (\lambda - \lambda_k)/2 (\ln J)^2: the bracket and U(J).

        The lambda term is the one that stiffens without bound as nu -> 1/2 and is
        mixed-interpolated in ``formulation="mixed"`` (see
        :class:`confiner.fem.SolidBody`); the bracket keeps
        lambda_k = min(keep_pointwise * mu, lambda) of it (0: the bracket is this
        law with lambda = 0).
        """
        if keep_pointwise < 0.0:
            raise ValueError(f"keep_pointwise must be >= 0, got {keep_pointwise}")
        kept = min(keep_pointwise * self.mu, self.lmbda)
        return NeoHooke(mu=self.mu, lmbda=kept), LogVolumetric(self.lmbda - kept)

    def scaled(self, factor: float) -> NeoHooke:
        """The same law with both moduli multiplied by ``factor``."""
        return NeoHooke(mu=self.mu * factor, lmbda=self.lmbda * factor)

    def energy(self, F: Array) -> Array:
        """Strain-energy density, zero in the undeformed state; +inf where J <= 0."""
        J = det3(F)
        with np.errstate(invalid="ignore", divide="ignore"):
            log_j = np.log(J)
        trace_c = np.einsum("...iJ,...iJ->...", F, F)
        psi = 0.5 * self.mu * (trace_c - 3.0) - self.mu * log_j + 0.5 * self.lmbda * log_j**2
        return np.where(J > 0.0, psi, np.inf)

    def stress(self, F: Array) -> Array:
        """First Piola-Kirchhoff stress."""
        F_inv, J = inv3(F)
        F_inv_t = np.swapaxes(F_inv, -1, -2)
        return self.mu * (F - F_inv_t) + (self.lmbda * np.log(J))[..., None, None] * F_inv_t

    def tangent(self, F: Array) -> Array:
        """Material tangent dP/dF."""
        F_inv, J = inv3(F)
        c = (self.mu - self.lmbda * np.log(J))[..., None, None, None, None]
        F_inv_t = np.swapaxes(F_inv, -1, -2)
        # term_geo[iJkL] = F^-T_iL F^-1_Jk ; term_vol[iJkL] = F^-T_iJ F^-T_kL
        term_geo = F_inv_t[..., :, None, None, :] * F_inv[..., None, :, :, None]
        term_vol = F_inv_t[..., :, :, None, None] * F_inv_t[..., None, None, :, :]
        return c * term_geo + self.lmbda * term_vol + self.mu * _IDENTITY4

    def tangent_components(self, F: Array, rows: Array, cols: Array) -> Array:
        """Tangent entries A[(i,J),(k,L)] for the component list (rows[p], cols[p]).

        Same values as ``tangent(F)[..., i, J, k, L]`` but computed only for the
        active components (4 in plane strain, 5 in axisymmetry), shape (..., C, C).
        """
        F_inv, J = inv3(F)
        n = len(rows)
        c = (self.mu - self.lmbda * np.log(J))[..., None]
        i_p, j_p = np.repeat(rows, n), np.repeat(cols, n)
        k_q, l_q = np.tile(rows, n), np.tile(cols, n)
        flat = F_inv.reshape(*F_inv.shape[:-2], 9)
        # Gathers along one contiguous axis (faster than 2-D fancy indexing).
        geo = flat[..., 3 * l_q + i_p] * flat[..., 3 * j_p + k_q]
        g = flat[..., 3 * cols + rows]
        vol = (g[..., :, None] * g[..., None, :]).reshape(*g.shape[:-1], n * n)
        eye = ((i_p == k_q) & (j_p == l_q)).astype(float)
        out = c * geo + self.lmbda * vol + self.mu * eye
        return out.reshape(*out.shape[:-1], n, n)

    def cauchy_stress(self, F: Array) -> Array:
        """Cauchy stress sigma = P F^T / J."""
        return np.einsum("...iJ,...kJ->...ik", self.stress(F), F) / det3(F)[..., None, None]


@dataclass(frozen=True)
class LogVolumetric:
    r"""Volumetric energy :math:`U(J) = \lambda/2 (\ln J)^2` of seed eq. (5)."""

    lmbda: float

    def values(self, J: Array) -> tuple[Array, Array, Array]:
        """U, dU/dJ and d2U/dJ2; U = +inf where J <= 0."""
        valid = J > 0.0
        safe = np.where(valid, J, 1.0)
        log_j = np.log(safe)
        U = np.where(valid, 0.5 * self.lmbda * log_j**2, np.inf)
        dU = self.lmbda * log_j / safe
        d2U = self.lmbda * (1.0 - log_j) / safe**2
        return U, dU, d2U
