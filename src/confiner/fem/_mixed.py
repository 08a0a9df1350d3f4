"""Mixed treatment of the volumetric energy: a projected dilatation (Q9/P1-disc).

The volumetric part U(J) of the energy is evaluated on J_bar, the L2(dV)
projection of J onto linear polynomials {1, xi, eta} in each element:

    E_vol(u) = sum_e int_e U(J_bar) dV,    J_bar = Pi_e J.

This is the displacement form of the three-field (u, p, theta) Hu-Washizu element
with discontinuous linear pressure and dilatation statically condensed (the
Q9/P3 element of Simo, Taylor and Pister, 1985): the incompressibility
constraint is imposed at 3 points per element instead of 9, which removes the
volumetric locking of fully integrated quad9 as nu -> 1/2. It is an energy of u
alone, so the Newton tangent is its exact Hessian:

    dE   = sum_q dV_q U'(Jb_q) dJb_q
    d2E  = sum_q dV_q U''(Jb_q) dJb_q dJb_q^T + sum_q g_q d2J_q,
    g_q  = sum_p dV_p U'(Jb_p) P_pq,    Jb = P J (P: the projection at the points).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.materials import Volumetric
from confiner.materials._tensor import det3, inv3

Array = NDArray[np.float64]

#: Bulk stiffness the mixed element keeps at every Gauss point, as a multiple of the
#: shear modulus: the lambda of nu = 0.49 (lambda / mu = 2 nu / (1 - 2 nu) = 49); the
#: rest of lambda acts on the projected dilatation. Without it (0, the pure Q9/P1
#: element) the cell's surface elements under the gel fold into a saw tooth once the
#: cell is soft (E_cell/E_gel <= 0.3 at nu = 0.499; docs/model.md): nothing but the
#: shear modulus resists the dilatation modes the projection does not see. With it the
#: element's locking is bounded by that of a nu = 0.49 displacement element at any nu.
MIXED_STABILIZATION = 49.0


def projection_matrices(qp: Array, dV: Array) -> Array:
    """Per-element L2(dV) projection onto {1, xi, eta} ({1, xi, eta, zeta} in 3D) at
    the quadrature points.

    Parameters
    ----------
    qp : ndarray, shape (Q, 2) or (Q, 3)
        Quadrature points in the parent square (cube).
    dV : ndarray, shape (E, Q)
        Volume weights (reference).

    Returns
    -------
    ndarray, shape (E, Q, Q)
        P with (P f)_q = value at point q of the projection of the point values f.
    """
    phi = np.column_stack([np.ones(len(qp)), qp])  # (Q, 1 + dim): 1, xi, eta (, zeta)
    mass = np.einsum("qk,eq,ql->ekl", phi, dV, phi)
    rhs = np.einsum("ql,eq->elq", phi, dV)  # (E, 3, Q)
    coeff = np.linalg.solve(mass, rhs)  # (E, 3, Q)
    return np.einsum("qk,ekp->eqp", phi, coeff)


class ProjectedVolumetric:
    """The volumetric energy on the projected dilatation (see the module docstring).

    Parameters
    ----------
    volumetric : Volumetric
        U(J).
    B : ndarray, shape (E, Q, C, D)
        Map from element displacements to the active components of F.
    components : ndarray, shape (C, 2)
        (i, J) index of each active component.
    P : ndarray, shape (E, Q, Q)
        Projection matrices (:func:`projection_matrices`).
    dV : ndarray, shape (E, Q)
        Volume weights.
    """

    def __init__(
        self,
        volumetric: Volumetric,
        B: Array,
        components: NDArray[np.int64],
        P: Array,
        dV: Array,
    ) -> None:
        self.volumetric = volumetric
        self.B = B
        self.ci, self.cj = components[:, 0], components[:, 1]
        self.P = P
        self.dV = dV

    def _dilatation(self, F: Array) -> tuple[Array, Array, Array, Array]:
        Finv, J = inv3(F)
        dJdF = J[..., None] * Finv[..., self.cj, self.ci]  # dJ/dF_iJ = J Finv_Ji, (E, Q, C)
        dJdu = np.einsum("eqc,eqcd->eqd", dJdF, self.B)
        return J, Finv, dJdu, np.einsum("eqp,ep->eq", self.P, J)

    def projected(self, F: Array) -> Array:
        """J_bar at the quadrature points, shape (E, Q)."""
        return np.einsum("eqp,ep->eq", self.P, det3(F))

    def energy(self, F: Array) -> float:
        """sum dV U(J_bar); +inf if any J_bar <= 0."""
        U, _, _ = self.volumetric.values(self.projected(F))
        return float(np.sum(U * self.dV))

    def element_forces(self, F: Array) -> Array:
        """Element force vectors, shape (E, D)."""
        _, _, dJdu, Jbar = self._dilatation(F)
        _, dU, _ = self.volumetric.values(Jbar)
        g = np.einsum("eq,eqp->ep", self.dV * dU, self.P)
        return np.einsum("ep,epd->ed", g, dJdu)

    def element_stiffness(self, F: Array) -> Array:
        """Element Hessians, shape (E, D, D)."""
        J, Finv, dJdu, Jbar = self._dilatation(F)
        _, dU, d2U = self.volumetric.values(Jbar)
        g = np.einsum("eq,eqp->ep", self.dV * dU, self.P)
        dJbar = np.einsum("eqp,epd->eqd", self.P, dJdu)
        K = np.einsum("eq,eqd,eqf->edf", self.dV * d2U, dJbar, dJbar)
        # d2J/dF_iJ dF_kL = J (Finv_Ji Finv_Lk - Finv_Jk Finv_Li) on the active components.
        ci, cj = self.ci, self.cj
        a = Finv[..., cj, ci]  # (E, Q, C): Finv_Ji
        cross = Finv[..., cj[:, None], ci[None, :]]  # (E, Q, C, C'): Finv_{J, k}
        d2J = J[..., None, None] * (
            a[..., :, None] * a[..., None, :] - cross * np.swapaxes(cross, -1, -2)
        )
        weighted = d2J * g[..., None, None]
        # B^T (weighted) B per point, then the sum over points (pairwise products:
        # a three-operand einsum loops over every index at once, ~40x the work).
        Bt = np.swapaxes(self.B, -1, -2)
        K += np.matmul(np.matmul(Bt, weighted), self.B).sum(axis=1)
        return K

    def pressure(self, F: Array) -> Array:
        """Volumetric stress U'(J_bar) at the quadrature points (Kirchhoff-type / J)."""
        _, dU, _ = self.volumetric.values(self.projected(F))
        return dU


class ProjectedVolumetric3D(ProjectedVolumetric):
    """:class:`ProjectedVolumetric` of a 3D body, on dN/dX instead of a dense B.

    The Q27/P4-disc element (J projected onto {1, xi, eta, zeta} per element). With
    G = dN/dX F^-1 (E, Q, n, 3), dJ/du_ai = J G_ai and
    d2J/du_ai du_bk = J (G_ai G_bk - G_ak G_bi), node-major DOFs 3 a + i as in
    :class:`confiner.fem._solid3d.Gradient3D`.

    Parameters
    ----------
    volumetric : Volumetric
        U(J).
    dNdX : ndarray, shape (E, Q, n, 3)
        Shape-function gradients with respect to the reference coordinates.
    P : ndarray, shape (E, Q, Q)
        Projection matrices (:func:`projection_matrices`).
    dV : ndarray, shape (E, Q)
        Volume weights.
    """

    def __init__(self, volumetric: Volumetric, dNdX: Array, P: Array, dV: Array) -> None:
        self.volumetric = volumetric
        self.dNdX = dNdX
        self.P = P
        self.dV = dV

    def _gradients(self, F: Array) -> tuple[Array, Array, Array]:
        Finv, J = inv3(F)
        G = np.matmul(self.dNdX, Finv)  # (E, Q, n, 3): dN_a/dX_J Finv_Ji
        dJdu = (J[..., None, None] * G).reshape(*J.shape, -1)  # (E, Q, 3 n)
        return J, G, dJdu

    def element_forces(self, F: Array) -> Array:
        """Element force vectors, shape (E, 3 n)."""
        J, _, dJdu = self._gradients(F)
        _, dU, _ = self.volumetric.values(np.einsum("eqp,ep->eq", self.P, J))
        g = np.einsum("eq,eqp->ep", self.dV * dU, self.P)
        return np.einsum("ep,epd->ed", g, dJdu)

    def element_stiffness(self, F: Array) -> Array:
        """Element Hessians, shape (E, 3 n, 3 n)."""
        J, G, dJdu = self._gradients(F)
        _, dU, d2U = self.volumetric.values(np.einsum("eqp,ep->eq", self.P, J))
        g = np.einsum("eq,eqp->ep", self.dV * dU, self.P)
        dJbar = np.einsum("eqp,epd->eqd", self.P, dJdu)
        K = np.matmul(np.swapaxes(dJbar * (self.dV * d2U)[..., None], 1, 2), dJbar)
        n_elem, n_qp, n, _ = G.shape
        # sum_q g_q J_q G_ai G_bk (E, 3n, 3n), then its (i, k)-swapped twin.
        WG = (g * J)[..., None, None] * G
        T1 = np.matmul(np.swapaxes(WG.reshape(n_elem, n_qp, -1), 1, 2), G.reshape(n_elem, n_qp, -1))
        T1 = T1.reshape(n_elem, n, 3, n, 3)
        K += (T1 - T1.transpose(0, 1, 4, 3, 2)).reshape(n_elem, 3 * n, 3 * n)
        return K
