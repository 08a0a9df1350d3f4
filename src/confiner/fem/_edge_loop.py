"""Quadratic boundary edges set up for an integral over them (a volume, an area).

The enclosed volume (:class:`~confiner.fem._enclosed_volume.EnclosedVolume`) and
the surface tension (:class:`~confiner.fem._surface_tension.SurfaceTension`) both
integrate over a set of 3-node edges of the 2D mesh: each edge's nodes (start,
middle, end), its six global DOFs, the quadratic Lagrange basis on
xi = -1, 0, 1 at a Gauss-Legendre rule, and the kinematics' measure factor
f(r) = a + b r (``2 pi r`` axisymmetric, ``1`` plane strain). :class:`EdgeLoop`
holds that set-up; each integral brings its rule's order and its integrand.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._kinematics import Kinematics
from confiner.fem._quad9 import gauss_legendre_1d

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def edge_basis(xi: Array) -> tuple[Array, Array]:
    """Quadratic Lagrange basis on the edge nodes (start, middle, end) at xi = -1, 0, 1.

    Returns
    -------
    values, derivatives : ndarray, shape (len(xi), 3)
        N_a(xi) and dN_a/dxi.
    """
    values = np.stack([0.5 * xi * (xi - 1.0), 1.0 - xi * xi, 0.5 * xi * (xi + 1.0)], axis=-1)
    derivs = np.stack([xi - 0.5, -2.0 * xi, xi + 0.5], axis=-1)
    return values, derivs


def affine_factor(kinematics: Kinematics, what: str = "volume") -> tuple[float, float]:
    """(a, b) of the kinematics' measure factor f(r) = a + b r (axisymmetric 2 pi r,
    plane strain 1); an error if it is not affine (``what`` names the measure)."""
    f0, f1 = (float(v) for v in kinematics.volume_factor(np.array([0.0, 1.0])))
    if not np.isclose(float(kinematics.volume_factor(np.array([2.0]))[0]), 2 * f1 - f0):
        raise ValueError(f"{kinematics.name}: the {what} factor f(r) must be affine in r")
    return f0, f1 - f0


def edge_dofs(edges: IntArray) -> IntArray:
    """Global DOFs of every quadratic edge, (m, 6): (r0, z0, r1, z1, r2, z2)."""
    return (2 * edges[:, :, None] + np.arange(2)).reshape(len(edges), 6)


class EdgeLoop:
    """A set of quadratic edges with a Gauss rule and the kinematics' measure factor.

    Parameters
    ----------
    points : ndarray, shape (n_points, 2)
        Reference nodal coordinates of the whole problem (D0).
    edges : ndarray of int, shape (m, 3)
        Quadratic edges (start, middle, end).
    kinematics : Kinematics
        Axisymmetric or plane strain; its measure factor f(r) must be affine in r.
    order : int
        Gauss-Legendre points per edge.
    measure : str
        What f(r) measures, for the error when it is not affine (``volume``, ``area``).

    Attributes
    ----------
    dofs : ndarray of int, shape (m, 6)
        Global DOFs of every edge: (r0, z0, r1, z1, r2, z2).

    Examples
    --------
    >>> import numpy as np
    >>> from confiner.fem import PlaneStrain
    >>> pts = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]])
    >>> loop = EdgeLoop(pts, np.array([[0, 1, 2]]), PlaneStrain(), order=3)
    >>> loop.dofs.tolist(), loop.n_dofs
    ([[0, 1, 2, 3, 4, 5]], 6)
    """

    def __init__(
        self,
        points: Array,
        edges: IntArray,
        kinematics: Kinematics,
        *,
        order: int,
        measure: str = "volume",
    ) -> None:
        self.points = np.asarray(points, dtype=float)
        self.edges = np.asarray(edges, dtype=np.int64).reshape(-1, 3)
        self.kinematics = kinematics
        self._a, self._b = affine_factor(kinematics, measure)
        xi, self._w = gauss_legendre_1d(order)
        self._N, self._dN = edge_basis(xi)  # (Q, 3)
        self.dofs = edge_dofs(self.edges)

    @property
    def n_dofs(self) -> int:
        """Global DOF count of the problem (2 per node)."""
        return 2 * len(self.points)

    def positions(self, u: Array) -> Array:
        """Current nodal positions of every edge at global displacement ``u``, (m, 3, 2)."""
        return self.points[self.edges] + np.asarray(u)[self.dofs].reshape(-1, 3, 2)

    def assemble(self, edge_values: Array) -> Array:
        """Sum per-edge values over :attr:`dofs`, (m, 6), into a global vector (2 n_points)."""
        out: Array = np.bincount(
            self.dofs.ravel(), weights=edge_values.ravel(), minlength=self.n_dofs
        ).astype(float)
        return out
