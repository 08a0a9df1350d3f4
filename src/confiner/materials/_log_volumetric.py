"""The volumetric part -m ln J + lambda/2 (ln J)^2 that the laws of eq. (5)'s style share.

Every law here is W(F) = W_dev(F) - m ln J + lambda/2 (ln J)^2, with m the
coefficient that makes F = I stress-free (neo-Hooke: m = mu). These are that
part's first Piola-Kirchhoff stress and tangent, written as in
:class:`~confiner.materials.NeoHooke`.
"""

from __future__ import annotations

import numpy as np

from confiner.materials._base import Array
from confiner.materials._tensor import det3, inv3


def log_energy(F: Array, m: float, lmbda: float) -> tuple[Array, Array]:
    """-m ln J + lambda/2 (ln J)^2 (finite where J > 0) and J itself."""
    J = det3(F)
    with np.errstate(invalid="ignore", divide="ignore"):
        log_j = np.log(np.where(J > 0.0, J, 1.0))
    return -m * log_j + 0.5 * lmbda * log_j**2, J


def log_stress(F: Array, m: float, lmbda: float) -> Array:
    """P_vol = (lambda ln J - m) F^-T."""
    F_inv, J = inv3(F)
    F_inv_t = np.swapaxes(F_inv, -1, -2)
    return (lmbda * np.log(J) - m)[..., None, None] * F_inv_t


def log_tangent(F: Array, m: float, lmbda: float) -> Array:
    """dP_vol/dF = (m - lambda ln J) F^-1_Li F^-1_Jk + lambda F^-1_Ji F^-1_Lk."""
    F_inv, J = inv3(F)
    c = (m - lmbda * np.log(J))[..., None, None, None, None]
    F_inv_t = np.swapaxes(F_inv, -1, -2)
    term_geo = F_inv_t[..., :, None, None, :] * F_inv[..., None, :, :, None]
    term_vol = F_inv_t[..., :, :, None, None] * F_inv_t[..., None, None, :, :]
    return c * term_geo + lmbda * term_vol
