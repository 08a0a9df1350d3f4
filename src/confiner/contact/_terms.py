"""The terms every contact set shares: augmented-Lagrangian point energies, the KKT
residual, stencil DOFs and the contribution record.

A ground module: the plane (glass) and the weighted-gap (mortar) contact both build
on it, so neither imports the other.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass
class ContactContribution:
    """Energy and its derivatives for one contact set, in global DOF numbering.

    ``blocks`` holds (dofs (k, d), grad (k, d), hess (k, d, d)) triples; blocks of
    different stencil widths are kept apart.
    """

    energy: float
    blocks: list[tuple[IntArray, Array, Array]]


def stencil_dofs(nodes: IntArray, dim: int = 2) -> IntArray:
    """Global DOFs (``dim`` per node) of each row of node stencils, shape (k, dim n)."""
    return (dim * nodes[:, :, None] + np.arange(dim)).reshape(len(nodes), dim * nodes.shape[1])


def al_terms(
    gap: Array, weight: Array, penalty: Array, multiplier: Array
) -> tuple[Array, Array, Array, NDArray[np.bool_]]:
    """Energy and its first/second derivatives w.r.t. the gap, per point."""
    zeta = multiplier - penalty * gap
    # Points just touching (zeta = 0) carry no force but keep their stiffness: a
    # body held only by contact (the suspended sphere) is then not free at the start.
    active = zeta >= 0.0
    zp = np.where(active, zeta, 0.0)
    energy = weight / (2.0 * penalty) * zp**2
    d_gap = -weight * zp
    d2_gap = np.where(active, weight * penalty, 0.0)
    return energy, d_gap, d2_gap, active


def kkt_residual(gap: Array, penalty: Array, multiplier: Array) -> Array:
    """|<lambda - p g>_+ - lambda| / p = |min(g, lambda / p)| per point (D0).

    Zero exactly when gap and multiplier are complementary (g >= 0, lambda >= 0,
    lambda g = 0): |g| where the point carries pressure, the penetration where it
    does not, and lambda / p where a pressure holds open surfaces apart. It is
    the size of the next Uzawa step.
    """
    return np.abs(np.minimum(gap, multiplier / penalty))
