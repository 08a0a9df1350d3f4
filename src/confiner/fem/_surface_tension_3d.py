r"""An isotropic surface tension T on a 3D free surface of quad9 faces: the energy T A(u).

The 3D form of :mod:`confiner.fem._surface_tension`. The current area is

    A(u) = sum over faces of integral |c(xi, eta)| dxi deta,  c = x_,xi x x_,eta,

x(xi, eta) = sum_a N_a x_a the face's current position. Its variation is the
tension's load T kappa n on the surface (kappa the total curvature, 2/R on a
sphere). At a quadrature point (L = |c|, n = c / L, [v] the matrix of v x .):

    dL/dx_a = Nxi_a (x_,eta x n) + Neta_a (n x x_,xi),
    d2L/dx_a dx_b = D_a^T (I - n n^T) D_b / L - (Nxi_a Neta_b - Neta_a Nxi_b) [n],

with D_a = -Nxi_a [x_,eta] + Neta_a [x_,xi] (its column i is dc/dx_a^i). |c| is not
a polynomial in (xi, eta), so no rule integrates A exactly; the energy, gradient
and Hessian use the same rule (:data:`SURFACE_QUADRATURE_ORDER_3D` points per
direction), so they are the exact derivatives of the computed area and Newton
keeps its quadratic rate (``tests/unit/test_surface_tension_3d.py`` checks them by
finite differences, and a sphere's area against 4 pi R^2).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._face_loop import FaceLoop
from confiner.fem._global_term import TermHessian, psd_blocks
from confiner.materials._tensor import skew

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Gauss points per face direction (as the 2D tension's per edge).
SURFACE_QUADRATURE_ORDER_3D = 5


class SurfaceTension3D(FaceLoop):
    """Pi = T A(u): an isotropic tension ``T`` on a surface of quad9 faces.

    Parameters
    ----------
    points : ndarray, shape (n_points, 3)
        Reference nodal coordinates of the whole problem (D0).
    faces : ndarray of int, shape (m, 9)
        The surface's quad9 faces (their orientation does not matter).
    tension : float
        T / (E_gel D0), >= 0 (energy per unit current area).
    name : str
        Label used in messages.

    Examples
    --------
    The quarter hemisphere's free surface has the area pi R^2 / 2:

    >>> import numpy as np
    >>> from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d
    >>> mesh = build_confiner_mesh_3d(MeshSpec3D(cell_core=2, cell_shell=2, gel_size=0.5),
    ...                               gel_height=1.0, gel_half_width=1.0)
    >>> term = SurfaceTension3D(mesh.points, mesh.faces["cell_surface"], 0.1)
    >>> area = term.area(np.zeros(3 * mesh.n_points))
    >>> bool(abs(area / (np.pi * 0.25 / 2) - 1) < 1e-4)
    True
    """

    def __init__(
        self, points: Array, faces: IntArray, tension: float, name: str = "surface tension"
    ) -> None:
        if not tension >= 0.0:
            raise ValueError(f"{name}: the tension must be >= 0, got {tension!r}")
        super().__init__(points, faces, order=SURFACE_QUADRATURE_ORDER_3D)
        self.tension = float(tension)
        self.name = name

    def _at_points(self, u: Array) -> tuple[Array, Array, Array, Array]:
        """The tangents x_,xi and x_,eta, the unit normal n (each (m, Q, 3)) and L."""
        x = self.positions(u)  # (m, 9, 3)
        a = np.einsum("qa,mac->mqc", self._Nxi, x)
        b = np.einsum("qa,mac->mqc", self._Neta, x)
        c = np.cross(a, b)
        length = np.linalg.norm(c, axis=-1)
        return a, b, c / length[..., None], length

    def area(self, u: Array) -> float:
        """Current area of the surface (D0^2)."""
        *_, length = self._at_points(u)
        return float(np.sum(length * self._w))

    def energy(self, u: Array) -> float:
        """T A(u) (E_gel D0^3)."""
        return self.tension * self.area(u)

    def face_gradients(self, u: Array) -> Array:
        """d(T A)/dx of every face's 27 DOFs, shape (m, 27)."""
        a, b, n, _ = self._at_points(u)
        w = self.tension * self._w
        out = np.einsum("q,qa,mqc->mac", w, self._Nxi, np.cross(b, n))
        out += np.einsum("q,qa,mqc->mac", w, self._Neta, np.cross(n, a))
        return out.reshape(-1, 27)

    def gradient(self, u: Array) -> Array:
        """d(T A)/du, the global vector of length 3 n_points."""
        return self.assemble(self.face_gradients(u))

    def face_hessians(self, u: Array) -> Array:
        """d2(T A)/dx2 of every face, local blocks of shape (m, 27, 27) over :attr:`dofs`."""
        a, b, n, length = self._at_points(u)
        w = self.tension * self._w
        Nxi, Neta = self._Nxi, self._Neta
        # D_a = -Nxi_a [b] + Neta_a [a]: (m, Q, 9, 3, 3)
        D = -np.einsum("qa,mqij->mqaij", Nxi, skew(b)) + np.einsum("qa,mqij->mqaij", Neta, skew(a))
        proj = np.eye(3) - n[..., :, None] * n[..., None, :]
        PD = np.einsum("mqik,mqbkj->mqbij", proj, D)
        H = np.einsum("mq,mqaki,mqbkj->maibj", w / length, D, PD)
        anti = np.einsum("qa,qb->qab", Nxi, Neta)
        anti = anti - np.swapaxes(anti, 1, 2)
        H -= np.einsum("q,qab,mqij->maibj", w, anti, skew(n))
        return H.reshape(-1, 27, 27)

    def hessian(self, u: Array, convex: bool = False) -> TermHessian:
        """The Hessian in face blocks (no low-rank part); with ``convex`` each block is
        projected onto the PSD cone."""
        blocks = self.face_hessians(u)
        blocks = psd_blocks(blocks) if convex else blocks
        return TermHessian.of_blocks(self.dofs, blocks, self.n_dofs)
