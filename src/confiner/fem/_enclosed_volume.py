"""The volume a body encloses, from an integral over its boundary (seed eq. 33).

The seed computes the current volume by the divergence theorem,
V = (1/3) closed-integral r . n dS. In the 2D kinematics the same theorem is
applied in the meridian (or x, y) plane to a field whose divergence is the volume
density ``f(r)`` of the kinematics (dV = f(r) dA: ``f = 2 pi r`` axisymmetric,
``f = 1`` plane strain, per unit depth):

    V = integral_A f(r) dA = closed-integral_C g(r) n_r ds = closed-integral_C g(r) dz,

with ``g(r) = integral_0^r f`` (``pi r^2``, or ``r``), ``C`` the boundary run with
the body on its left and ``n_r ds = dz`` there. The integrand vanishes

- on the symmetry axis, where r = 0 (g(0) = 0), and
- on a horizontal boundary (the glass base, a piston-driven top), where dz = 0,

so V needs only the rest of the boundary (the cell's free surface, the gel's
bottom and outer side), **provided that** the axis nodes stay at r = 0 and the
base stays horizontal: in the confiner model they do, their r and z
displacements being prescribed. The derivatives with respect to the omitted
edges' nodes are then derivatives with respect to prescribed DOFs, or zero
(on the axis g = g' = 0 axisymmetric; on a horizontal edge z' = 0), so the
gradient and Hessian over the free DOFs are exact too. With the whole closed
boundary (:func:`closed_boundary_edges`) no condition is needed.

On a quadratic (3-node) edge, r(xi) is quadratic and z'(xi) linear, so the
integrand g(r) z' is a polynomial of degree 5 (axisymmetric) or 3 (plane strain):
the 3-point Gauss-Legendre rule (exact to degree 5) integrates both exactly,
and so V, its gradient (degree <= 5) and its Hessian (degree <= 4) equal the
exact integrals of the interpolated geometry to round-off. (The body's
Gauss-point volume, :meth:`~confiner.fem.SolidBody.volume`, is exact for quad9
elements too, so the two agree to round-off; ``tests/unit/test_enclosed_volume.py``.)
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from confiner.fem._edge_loop import EdgeLoop
from confiner.fem._kinematics import Kinematics
from confiner.fem._quad9 import EDGE_NODES

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Gauss points per edge: exact for the degree-5 axisymmetric integrand (see above).
EDGE_QUADRATURE_ORDER = 3


def closed_boundary_edges(cells: IntArray) -> IntArray:
    """The whole boundary of a quad9 mesh as 3-node edges, body on the left.

    Parameters
    ----------
    cells : ndarray of int, shape (E, 9)
        Counter-clockwise quad9 connectivity.

    Returns
    -------
    ndarray of int, shape (m, 3)
        Edges (start, middle, end) met by exactly one element, in that element's
        counter-clockwise sense (so the body lies on the left).
    """
    cells = np.asarray(cells, dtype=np.int64)
    edges = cells[:, EDGE_NODES].reshape(-1, 3)
    key = np.sort(edges[:, [0, 2]], axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return edges[counts[inverse.ravel()] == 1]


class EnclosedVolume(EdgeLoop):
    """Volume enclosed by a set of quadratic boundary edges, with exact derivatives.

    Parameters
    ----------
    points : ndarray, shape (n_points, 2)
        Reference nodal coordinates of the whole problem (D0).
    edges : ndarray of int, shape (m, 3)
        Quadratic edges (start, middle, end) run with the body on the left; the
        boundary they leave out must be on the axis or horizontal (module notes).
    kinematics : Kinematics
        Axisymmetric (V in D0^3) or plane strain (area per unit depth, D0^2). Its
        volume factor f(r) must be affine in r (both are).

    Examples
    --------
    The unit square's boundary, plane strain:

    >>> import numpy as np
    >>> from confiner.fem import PlaneStrain
    >>> pts = np.array([[0, 0], [.5, 0], [1, 0], [1, .5], [1, 1], [.5, 1], [0, 1], [0, .5]])
    >>> edges = np.array([[0, 1, 2], [2, 3, 4], [4, 5, 6], [6, 7, 0]])
    >>> round(EnclosedVolume(pts, edges, PlaneStrain()).volume(np.zeros(16)), 12)
    1.0
    """

    def __init__(self, points: Array, edges: IntArray, kinematics: Kinematics) -> None:
        super().__init__(points, edges, kinematics, order=EDGE_QUADRATURE_ORDER, measure="volume")

    def _at_points(self, u: Array) -> tuple[Array, Array, Array, Array, Array]:
        """r, dz/dxi, g, g', g'' at the edge quadrature points, each (m, Q).

        g(r) = a r + b r^2 / 2 with f(r) = a + b r."""
        x = self.positions(u)
        r = x[:, :, 0] @ self._N.T
        dz = x[:, :, 1] @ self._dN.T
        g = self._a * r + 0.5 * self._b * r * r
        dg = self._a + self._b * r
        return r, dz, g, dg, np.full_like(r, self._b)

    def volume(self, u: Array) -> float:
        """Enclosed volume (D0^3; plane strain: D0^2 per unit depth) at displacement ``u``.

        Parameters
        ----------
        u : ndarray, shape (2 n_points,)
            Global displacement vector (D0, node-major).
        """
        _, dz, g, _, _ = self._at_points(u)
        return float(np.sum(g * dz * self._w))

    def edge_gradients(self, u: Array) -> Array:
        """dV/dx of every edge's six DOFs, shape (m, 6) (sum them over :attr:`dofs`)."""
        _, dz, g, dg, _ = self._at_points(u)
        out = np.empty((len(self.edges), 3, 2))
        out[:, :, 0] = (dg * dz * self._w) @ self._N  # dV/dr_a = sum_q w g'(r) N_a z'
        out[:, :, 1] = (g * self._w) @ self._dN  # dV/dz_a = sum_q w g(r) N'_a
        return out.reshape(-1, 6)

    def gradient(self, u: Array) -> Array:
        """dV/du, the global vector of length 2 n_points (zero off the edges' DOFs)."""
        return self.assemble(self.edge_gradients(u))

    def edge_hessians(self, u: Array) -> Array:
        """d2V/dx2 of every edge, local blocks of shape (m, 6, 6) over :attr:`dofs`.

        d2V/dr_a dr_b = sum_q w g'' N_a N_b z', d2V/dr_a dz_b = sum_q w g' N_a N'_b,
        d2V/dz_a dz_b = 0. V is a sum over edges, so these blocks are the whole Hessian.
        """
        _, dz, _, dg, ddg = self._at_points(u)
        N, dN, w = self._N, self._dN, self._w
        H = np.zeros((len(self.edges), 3, 2, 3, 2))
        H[:, :, 0, :, 0] = np.einsum("eq,qa,qb->eab", ddg * dz * w, N, N)
        rz = np.einsum("eq,qa,qb->eab", dg * w, N, dN)
        H[:, :, 0, :, 1] = rz
        H[:, :, 1, :, 0] = np.swapaxes(rz, 1, 2)
        return H.reshape(-1, 6, 6)


class BoundaryVolume(Protocol):
    """What a volume term needs of an enclosed volume: :class:`EnclosedVolume` (2D,
    per edge) and :class:`~confiner.fem._enclosed_volume_3d.EnclosedVolume3D` (per
    quad9 face)."""

    dofs: IntArray

    @property
    def n_dofs(self) -> int: ...

    def volume(self, u: Array) -> float: ...

    def gradient(self, u: Array) -> Array: ...

    def edge_hessians(self, u: Array) -> Array: ...


class VolumeTerm:
    """What a global term on an enclosed volume sets up: the volume, its reference
    value V0 and the DOFs of its edge blocks (the volume penalty, the cavity pressure).

    Parameters
    ----------
    volume : BoundaryVolume
        The volume the term acts on (2D edges or 3D faces).
    name : str
        Label used in messages.
    """

    def __init__(self, volume: BoundaryVolume, name: str) -> None:
        self.volume = volume
        self.name = name
        #: V0, the volume at u = 0 (D0^3; plane strain: D0^2 per unit depth).
        self.reference_volume = volume.volume(np.zeros(volume.n_dofs))

    @property
    def dofs(self) -> IntArray:
        """Global DOFs of the edge blocks, shape (m, 6)."""
        return self.volume.dofs
