"""Element integrals of a three-dimensional body from its shape-function gradients.

In 2D the body maps nodal displacements to the active F components with a dense
operator B (4 or 5 rows). In 3D all nine components are active and B would hold
27 x 9 x 81 mostly-zero numbers per element (157 kB); the same products are
written here on dN/dX (E, Q, n, 3) alone:

    F_iJ   = delta_iJ + sum_a u_ai dN_a/dX_J
    f_ai   = sum_q dV_q P_iJ dN_a/dX_J
    K_aibk = sum_q dV_q dN_a/dX_J A_iJkL dN_b/dX_L

(node-major DOFs 3 a + i). The tangent is contracted block by block (i, k),
element chunks bounding the temporaries.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._element import Element
from confiner.materials._tensor import det3

Array = NDArray[np.float64]

#: Elements per chunk of the tangent contraction.
CHUNK = 256


class Gradient3D:
    """F, element forces and element tangents of 3D elements.

    Parameters
    ----------
    dNdX : ndarray, shape (E, Q, n, 3)
        Shape-function gradients with respect to the reference coordinates.
    """

    def __init__(self, dNdX: Array) -> None:
        self.dNdX = np.ascontiguousarray(dNdX)
        n_elem, n_qp, n_nodes, _ = dNdX.shape
        self.n_nodes = n_nodes
        # (E, n, Q*3): rows a, columns (q, J), for the forces.
        self._by_node = np.ascontiguousarray(self.dNdX.transpose(0, 2, 1, 3)).reshape(
            n_elem, n_nodes, n_qp * 3
        )
        # (E, Q, 3, n): dN_b/dX_L with L before b, for the tangent.
        self._transposed = np.ascontiguousarray(self.dNdX.transpose(0, 1, 3, 2))

    def deformation_gradient(self, ue: Array) -> Array:
        """F at the quadrature points, shape (E, Q, 3, 3), from element DOFs (E, 3 n)."""
        U = ue.reshape(len(ue), self.n_nodes, 3)
        F = np.matmul(np.swapaxes(U, 1, 2)[:, None], self.dNdX)  # (E, Q, 3, 3)
        F += np.eye(3)
        return F

    def forces(self, P: Array) -> Array:
        """Element force vectors (E, 3 n) from the stress times dV, P (E, Q, 3, 3)."""
        n_elem = len(P)
        Pt = np.swapaxes(P, 2, 3).reshape(n_elem, -1, 3)  # rows (q, J), columns i
        return np.matmul(self._by_node, Pt).reshape(n_elem, -1)

    def stiffness(self, A: Array) -> Array:
        """Element tangents (E, 3 n, 3 n) from the material tangent times dV.

        Parameters
        ----------
        A : ndarray, shape (E, Q, 9, 9)
            A[(i, J), (k, L)] with components in row-major order (3 i + J).

        Notes
        -----
        One 3 x 3 block (i, k) of node pairs at a time: W = A_i.k. dN/dX^T per
        Gauss point, then K_ik = sum_(q, J) dN_a/dX_J W_Jb, one batched product of
        (n, 3 Q) by (3 Q, n) per element (2-4x faster than contracting the whole
        tangent at once, whose (E, n, 9, 3 Q) temporary must be transposed).
        """
        n_elem, n_qp = A.shape[:2]
        n = self.n_nodes
        K = np.empty((n_elem, n, 3, n, 3))
        for start in range(0, n_elem, CHUNK):
            stop = min(start + CHUNK, n_elem)
            a = A[start:stop].reshape(-1, n_qp, 3, 3, 3, 3)
            for i in range(3):
                for k in range(3):
                    W = np.matmul(a[:, :, i, :, k, :], self._transposed[start:stop])
                    K[start:stop, :, i, :, k] = np.matmul(
                        self._by_node[start:stop], W.reshape(-1, n_qp * 3, n)
                    )
        return K.reshape(n_elem, 3 * n, 3 * n)


def volume_ratio_at(current: Array, dN: Array, reference_det: Array) -> Array:
    """det(dx/dxi) / det(dX/dxi) at points with derivatives ``dN`` (S, n, 3).

    Parameters
    ----------
    current : ndarray, shape (E, n, 3)
        Current nodal coordinates per element.
    dN : ndarray, shape (S, n, 3)
        Reference shape-function derivatives at the points.
    reference_det : ndarray, shape (E, S)
        det(dX/dxi) at the points.
    """
    jac = np.tensordot(current, dN, axes=([1], [1]))  # (E, i, S, j)
    return det3(np.ascontiguousarray(jac.transpose(0, 2, 1, 3))) / reference_det


def nodal_gradients(element: Element, reference: Array) -> Array:
    """dN/dX at the element's own nodes, shape (E, n, n, 3) (for nodal stresses)."""
    _, dN = element.shape_functions(element.node_coordinates)
    jac = np.einsum("eaI,qaj->eqIj", reference, dN)
    return np.asarray(np.einsum("qaj,eqjI->eqaI", dN, np.linalg.inv(jac)), dtype=np.float64)
