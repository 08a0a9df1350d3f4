"""Thick-walled cylinder (plane strain) and sphere (axisymmetric): Lamé's solutions.

A quarter annulus a <= r <= b with symmetry on both straight edges, the inner
surface pushed out by a radial displacement u0 and the outer surface free. The
linear-elastic reaction on the inner surface is known in closed form; it stays
finite as nu -> 1/2, so an over-stiff (locking) element shows as a too-large force.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl

from confiner.fem import Region, SolidBody, kinematics_from_name
from confiner.fem._mixed import MIXED_STABILIZATION
from confiner.materials import NeoHooke
from confiner.mesh import block_cells, merge_blocks, transfinite_block
from confiner.mesh._block import arc, line

A_IN, B_OUT = 1.0, 2.0


def exact_inner_force(kinematics: str, nu: float, u0: float) -> float:
    """Total outward force on the inner surface of the quarter model (E = 1)."""
    lam, mu = nu / ((1 + nu) * (1 - 2 * nu)), 1 / (2 * (1 + nu))
    a, b = A_IN, B_OUT
    if kinematics == "plane_strain":  # u = A r + B / r, per unit depth
        k = (lam + mu) * b**2 / mu
        coef = u0 / (a + k / a)
        sigma = 2 * (lam + mu) * coef - 2 * mu * k * coef / a**2
        return -sigma * a * np.pi / 2
    k = (3 * lam + 2 * mu) * b**3 / (4 * mu)  # sphere: u = A R + B / R^2
    coef = u0 / (a + k / a**2)
    sigma = (3 * lam + 2 * mu) * coef - 4 * mu * k * coef / a**3
    return -sigma * 2 * np.pi * a**2


def inner_force(
    kinematics: str,
    nu: float,
    n: int,
    formulation: str = "displacement",
    mixed_stabilization: float = MIXED_STABILIZATION,
) -> float:
    """FE / exact inner reaction (linear: tangent at u = 0) on n x 2n quad9 elements."""
    block = transfinite_block(
        line((A_IN, 0), (B_OUT, 0)),
        arc((0, 0), B_OUT, 0, np.pi / 2),
        line((0, A_IN), (0, B_OUT)),
        arc((0, 0), A_IN, 0, np.pi / 2),
        np.linspace(0, 1, n + 1),
        np.linspace(0, 1, 2 * n + 1),
    )
    points, (ids,) = merge_blocks([block])
    cells = block_cells(ids)
    body = SolidBody(Region(points, cells), kinematics_from_name(kinematics),
                     NeoHooke.from_youngs(1.0, nu), formulation=formulation,
                     mixed_stabilization=mixed_stabilization)  # fmt: skip
    n_dofs = 2 * len(points)
    inner, on_x, on_y = ids[0, :], ids[:, 0], ids[:, -1]
    theta = np.arctan2(points[inner, 1], points[inner, 0])
    u0 = 1e-5
    prescribed, u = np.zeros(n_dofs, dtype=bool), np.zeros(n_dofs)
    prescribed[2 * inner] = prescribed[2 * inner + 1] = True
    u[2 * inner], u[2 * inner + 1] = u0 * np.cos(theta), u0 * np.sin(theta)
    prescribed[2 * on_x + 1] = True  # y = 0 symmetry
    prescribed[2 * on_y] = True  # x = 0 symmetry / axis
    k_el = body.element_stiffness(np.zeros(n_dofs))
    dofs = (2 * cells[:, :, None] + np.arange(2)).reshape(len(cells), -1)
    m = dofs.shape[1]
    K = sp.coo_matrix(
        (k_el.ravel(), (np.repeat(dofs, m, 1).ravel(), np.tile(dofs, (1, m)).ravel())),
        shape=(n_dofs, n_dofs),
    ).tocsr()
    free = ~prescribed
    u[free] = spl.spsolve(K[free][:, free].tocsc(), -K[free][:, prescribed] @ u[prescribed])
    f = K @ u
    fr = f[2 * inner] * np.cos(theta) + f[2 * inner + 1] * np.sin(theta)
    return float(fr.sum()) / exact_inner_force(kinematics, nu, u0)
