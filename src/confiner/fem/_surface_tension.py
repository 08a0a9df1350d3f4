"""An isotropic surface tension T on a free surface: the energy T A(u).

The current area of a surface made of quadratic edges is, in the 2D kinematics
(dA = f(r) ds, the kinematics' volume factor: ``f = 2 pi r`` axisymmetric, the
surface of revolution; ``f = 1`` plane strain, per unit depth),

    A(u) = sum over edges of integral_{-1}^{1} f(r(xi)) |x'(xi)| dxi,

x(xi) = sum_a N_a(xi) x_a the edge's current position. Its variation is the
tension's load on the surface: the Laplace pressure T kappa (kappa the total
curvature, 2/R on a sphere) along the normal, and in the plane strain case T/R.

Derivatives at a quadrature point (L = |x'|, t = x'/L, f = a + b r):

    d(f L)/dx_a^c = b delta_c0 N_a L + f t_c N'_a,
    d2(f L)/dx_a^c dx_b^d = b (delta_c0 N_a t_d N'_b + delta_d0 N_b t_c N'_a)
                            + f N'_a N'_b (delta_cd - t_c t_d) / L.

|x'| is not a polynomial in xi, so no rule integrates A exactly; the energy,
gradient and Hessian use the same rule (:data:`SURFACE_QUADRATURE_ORDER`
points), so they are the exact derivatives of the computed area and Newton
keeps its quadratic rate (``tests/unit/test_surface_tension.py`` checks them by
finite differences and the area of a sphere against 4 pi R^2).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._edge_loop import EdgeLoop
from confiner.fem._global_term import TermHessian, psd_blocks
from confiner.fem._kinematics import Kinematics

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Gauss points per edge (the area of a quadratic arc of 1/12 of a circle is good to ~1e-9).
SURFACE_QUADRATURE_ORDER = 5


class SurfaceTension(EdgeLoop):
    """Pi = T A(u): an isotropic tension ``T`` on a surface of quadratic edges.

    Parameters
    ----------
    points : ndarray, shape (n_points, 2)
        Reference nodal coordinates of the whole problem (D0).
    edges : ndarray of int, shape (m, 3)
        The surface's quadratic edges (start, middle, end); their sense does not matter.
    kinematics : Kinematics
        Axisymmetric (areas in D0^2) or plane strain (lengths per unit depth).
    tension : float
        T / (E_gel D0), >= 0 (energy per unit current area).
    name : str
        Label used in messages.

    Examples
    --------
    A hemisphere's free surface has the area 2 pi R^2:

    >>> import numpy as np
    >>> from confiner.fem import Axisymmetric
    >>> from confiner.mesh import MESH_PRESETS, build_confiner_mesh
    >>> mesh = build_confiner_mesh(MESH_PRESETS["coarse"])
    >>> term = SurfaceTension(mesh.points, mesh.cell_surface_edges, Axisymmetric(), 0.1)
    >>> area = term.area(np.zeros(2 * mesh.n_points))
    >>> bool(abs(area / (2 * np.pi * 0.25) - 1) < 1e-5)  # quadratic arcs: 3e-6
    True
    """

    def __init__(
        self,
        points: Array,
        edges: IntArray,
        kinematics: Kinematics,
        tension: float,
        name: str = "surface tension",
    ) -> None:
        if not tension >= 0.0:
            raise ValueError(f"{name}: the tension must be >= 0, got {tension!r}")
        super().__init__(points, edges, kinematics, order=SURFACE_QUADRATURE_ORDER, measure="area")
        self.tension = float(tension)
        self.name = name

    def _at_points(self, u: Array) -> tuple[Array, Array, Array, Array]:
        """f(r), L = |x'|, t = x'/L (m, Q, 2) and the current x' at the quadrature points."""
        x = self.positions(u)
        r = np.einsum("qa,ea->eq", self._N, x[:, :, 0])
        dx = np.einsum("qa,eac->eqc", self._dN, x)
        length = np.sqrt(np.einsum("eqc,eqc->eq", dx, dx))
        return self._a + self._b * r, length, dx / length[..., None], dx

    def area(self, u: Array) -> float:
        """Current area of the surface (D0^2; plane strain: D0 per unit depth)."""
        f, length, _, _ = self._at_points(u)
        return float(np.sum(f * length * self._w))

    def energy(self, u: Array) -> float:
        """T A(u) (E_gel D0^3; plane strain per unit depth)."""
        return self.tension * self.area(u)

    def edge_gradients(self, u: Array) -> Array:
        """d(T A)/dx of every edge's six DOFs, shape (m, 6)."""
        f, length, t, _ = self._at_points(u)
        w = self.tension * self._w
        out = np.einsum("eq,eqc,qa->eac", f * w, t, self._dN)
        out[:, :, 0] += np.einsum("eq,qa->ea", self._b * length * w, self._N)
        return out.reshape(-1, 6)

    def gradient(self, u: Array) -> Array:
        """d(T A)/du, the global vector of length 2 n_points."""
        return self.assemble(self.edge_gradients(u))

    def edge_hessians(self, u: Array) -> Array:
        """d2(T A)/dx2 of every edge, local blocks of shape (m, 6, 6) over :attr:`dofs`."""
        f, length, t, _ = self._at_points(u)
        w = self.tension * self._w
        N, dN = self._N, self._dN
        proj = np.eye(2) - t[..., :, None] * t[..., None, :]  # (m, Q, 2, 2)
        H = np.einsum("eq,qa,qb,eqcd->eacbd", f * w / length, dN, dN, proj)
        cross = np.einsum("eq,qa,eqd,qb->eabd", self._b * w * np.ones_like(f), N, t, dN)
        H[:, :, 0, :, :] += cross
        H[:, :, :, :, 0] += np.swapaxes(cross, 1, 2).transpose(0, 1, 3, 2)
        return H.reshape(-1, 6, 6)

    def hessian(self, u: Array, convex: bool = False) -> TermHessian:
        """The Hessian in edge blocks (no low-rank part).

        With ``convex`` the blocks are projected onto the PSD cone (negative
        eigenvalues set to zero).
        """
        blocks = self.edge_hessians(u)
        blocks = psd_blocks(blocks) if convex else blocks
        return TermHessian.of_blocks(self.dofs, blocks, self.n_dofs)
