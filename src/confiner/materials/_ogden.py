"""Compressible N-term Ogden law in the style of seed eq. (5), stress-free at F = I."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from confiner.materials._base import Array, CompiledLaw
from confiner.materials._log_volumetric import log_energy, log_stress, log_tangent
from confiner.materials._neo_hooke import LogVolumetric, lame_parameters


def ogden_moduli(
    shear_modulus: float, alpha: Sequence[float], mu_fractions: Sequence[float]
) -> tuple[float, ...]:
    """The mu_p with term p carrying ``mu_fractions[p]`` of the initial shear modulus.

    mu0 = sum_p mu_p alpha_p / 2, so term p's share f_p mu0 = mu_p alpha_p / 2 gives
    mu_p = 2 f_p mu0 / alpha_p (negative for a negative exponent: mu_p alpha_p > 0).
    """
    if len(alpha) != len(mu_fractions) or not alpha:
        raise ValueError("alpha and mu_fractions must be non-empty and of the same length")
    if any(a == 0.0 for a in alpha):
        raise ValueError(f"Ogden exponents must be non-zero, got {list(alpha)}")
    return tuple(2.0 * f * shear_modulus / a for a, f in zip(alpha, mu_fractions, strict=True))


def _powers(c: Array, exponent: float) -> Array:
    return c if exponent == 1.0 else c**exponent


@dataclass(frozen=True)
class Ogden:
    r"""Compressible Ogden law with N terms (seed eq. 34), stress-free at F = I.

    .. math::
        \Psi = \sum_p \frac{\mu_p}{\alpha_p} (\lambda_1^{\alpha_p} + \lambda_2^{\alpha_p}
        + \lambda_3^{\alpha_p} - 3) - \Big(\sum_p \mu_p\Big) \ln J
        + \frac{\lambda}{2} (\ln J)^2

    with :math:`\lambda_i` the principal stretches.

    Parameters
    ----------
    mu : tuple of float
        Term moduli mu_p (in units of the gel's Young's modulus).
    alpha : tuple of float
        Exponents alpha_p (non-zero).
    lmbda : float
        Coefficient of the (ln J)^2 term (same units).

    Notes
    -----
    Principal Kirchhoff stresses :math:`\tau_i = \sum_p \mu_p (\lambda_i^{\alpha_p} - 1)
    + \lambda \ln J`. About F = I the energy is :math:`\mu_0 \sum_i e_i^2 +
    \lambda/2 (\sum_i e_i)^2` (e_i = lambda_i - 1) with :math:`\mu_0 = \sum_p \mu_p
    \alpha_p / 2`: the small-strain Lamé parameters are exactly mu0 and lambda, so
    :meth:`from_youngs` takes the lambda of E and nu unchanged. N = 1, alpha = 2 is
    :class:`NeoHooke`.

    The isochoric-looking sum is :math:`\mathrm{tr}\, g(C)` with
    :math:`g(c) = \sum_p \mu_p / \alpha_p\, c^{\alpha_p/2}`, so
    :math:`S = 2 g'(C) = s(C)`, :math:`s(c) = \sum_p \mu_p c^{\alpha_p/2 - 1}`, and the
    tangent follows from the Daleckii-Krein formula
    :math:`dS = \sum_{ab} s[c_a, c_b]\, (n_a \cdot dC\, n_b)\, n_a \otimes n_b` over the
    eigenpairs (c_a, n_a) of C. The divided difference
    :math:`s[c_a, c_b] = \sum_p \mu_p c_b^{\beta_p - 1}
    \mathrm{expm1}(\beta_p t) / \mathrm{expm1}(t)`, :math:`t = \ln(c_a / c_b)`,
    :math:`\beta_p = \alpha_p / 2 - 1`, is evaluated without cancellation for
    close eigenvalues and takes its limit :math:`s'(c_a)` at equal ones, so
    equal stretches (F = I, equibiaxial states) need no perturbation.
    """

    mu: tuple[float, ...]
    alpha: tuple[float, ...]
    lmbda: float

    def __post_init__(self) -> None:
        if len(self.mu) != len(self.alpha) or not self.mu:
            raise ValueError("Ogden needs as many moduli as exponents, at least one")
        if any(a == 0.0 for a in self.alpha):
            raise ValueError(f"Ogden exponents must be non-zero, got {list(self.alpha)}")

    @classmethod
    def from_youngs(
        cls,
        youngs_modulus: float,
        poisson_ratio: float,
        alpha: Sequence[float] = (2.0,),
        mu_fractions: Sequence[float] = (1.0,),
    ) -> Ogden:
        """The law with small-strain E and nu; term p carries ``mu_fractions[p]`` of mu0
        (mu_p = 2 f_p mu0 / alpha_p, see :func:`ogden_moduli`)."""
        mu0, lmbda = lame_parameters(youngs_modulus, poisson_ratio)
        moduli = ogden_moduli(mu0, alpha, mu_fractions)
        return cls(mu=moduli, alpha=tuple(float(a) for a in alpha), lmbda=lmbda)

    @property
    def shear_modulus(self) -> float:
        """Initial shear modulus mu0 = sum_p mu_p alpha_p / 2."""
        return sum(m * a for m, a in zip(self.mu, self.alpha, strict=True)) / 2.0

    @property
    def _m(self) -> float:
        return float(sum(self.mu))

    def compiled_law(self) -> CompiledLaw | None:
        """The compiled kernels (:mod:`confiner.fem._compiled_laws`); None for a subclass."""
        if type(self) is not Ogden:
            return None
        return CompiledLaw("ogden", (self.lmbda, *self.mu, *self.alpha))

    def scaled(self, factor: float) -> Ogden:
        """The same law with every modulus multiplied by ``factor``."""
        return Ogden(tuple(m * factor for m in self.mu), self.alpha, self.lmbda * factor)

    def split_volumetric(self, keep_pointwise: float = 0.0) -> tuple[Ogden, LogVolumetric]:
        """This law with lambda_k = min(keep_pointwise * mu0, lambda), and
        (lambda - lambda_k)/2 (ln J)^2 (see :meth:`NeoHooke.split_volumetric`)."""
        if keep_pointwise < 0.0:
            raise ValueError(f"keep_pointwise must be >= 0, got {keep_pointwise}")
        kept = min(keep_pointwise * self.shear_modulus, self.lmbda)
        return Ogden(self.mu, self.alpha, kept), LogVolumetric(self.lmbda - kept)

    def _eigen(self, F: Array) -> tuple[Array, Array]:
        """Eigenvalues (..., 3) and eigenvectors (..., 3, 3) (columns) of C = F^T F."""
        C = np.einsum("...kI,...kJ->...IJ", F, F)
        return np.linalg.eigh(C)

    def energy(self, F: Array) -> Array:
        """Strain-energy density, zero at F = I; +inf where J <= 0."""
        C = np.einsum("...kI,...kJ->...IJ", F, F)
        vol, J = log_energy(F, self._m, self.lmbda)
        c = np.linalg.eigvalsh(C)
        c = np.where((J > 0.0)[..., None], c, 1.0)
        psi = vol
        for m, a in zip(self.mu, self.alpha, strict=True):
            psi = psi + m / a * (_powers(c, 0.5 * a).sum(axis=-1) - 3.0)
        return np.where(J > 0.0, psi, np.inf)

    def _s(self, c: Array) -> Array:
        """s(c) = sum_p mu_p c^(alpha_p/2 - 1): the eigenvalues of S_dev."""
        out = np.zeros_like(c)
        for m, a in zip(self.mu, self.alpha, strict=True):
            out += m * _powers(c, 0.5 * a - 1.0)
        return out

    def stress(self, F: Array) -> Array:
        """First Piola-Kirchhoff stress P = F S(C) + (lambda ln J - m) F^-T."""
        c, n = self._eigen(F)
        S = np.einsum("...Ia,...a,...Ja->...IJ", n, self._s(c), n)
        return np.einsum("...iK,...KJ->...iJ", F, S) + log_stress(F, self._m, self.lmbda)

    def _divided_differences(self, c: Array) -> Array:
        """s[c_a, c_b] (..., 3, 3), the limit s'(c_a) on the diagonal and at c_a = c_b."""
        ca = c[..., :, None]
        cb = c[..., None, :]
        t = np.log(ca / cb)
        same = t == 0.0
        denom = np.expm1(np.where(same, 1.0, t))
        out = np.zeros(np.broadcast(ca, cb).shape)
        for m, a in zip(self.mu, self.alpha, strict=True):
            beta = 0.5 * a - 1.0
            ratio = np.where(same, beta, np.expm1(beta * t) / denom)
            out += m * _powers(cb, beta - 1.0) * ratio
        return out

    def tangent(self, F: Array) -> Array:
        """Material tangent dP/dF.

        A_iJkL = d_ik S_LJ + sum_ab s[c_a, c_b] f_a,i n_b,J (n_a,L f_b,k + f_a,k n_b,L)
        (f_a = F n_a) plus the tangent of the ln J terms.
        """
        c, n = self._eigen(F)
        S = np.einsum("...Ia,...a,...Ja->...IJ", n, self._s(c), n)
        D = self._divided_differences(c)
        f = np.einsum("...iK,...Ka->...ia", F, n)  # columns f_a = F n_a
        first = np.einsum("ik,...LJ->...iJkL", np.eye(3), S)
        # sum_ab D_ab f_ai n_bJ n_aL f_bk and sum_ab D_ab f_ai n_bJ f_ak n_bL
        t1 = np.einsum("...ab,...ia,...Jb,...La,...kb->...iJkL", D, f, n, n, f, optimize=True)
        t2 = np.einsum("...ab,...ia,...Jb,...ka,...Lb->...iJkL", D, f, n, f, n, optimize=True)
        return first + t1 + t2 + log_tangent(F, self._m, self.lmbda)
