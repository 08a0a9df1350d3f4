"""Frictionless contact of a 3D surface with a rigid plane (the glass), at its nodes.

The slave surface is a set of quad9 faces (hexahedron27 boundary faces); each node is
a contact point with its consistent tributary area w_a = int N_a dA (the tensor
product of Simpson's 1/6, 4/6, 1/6 on a flat face: every weight positive). The
point energies, the multipliers' Uzawa update and the KKT residual are the 2D
plane's (:class:`~confiner.contact.PlaneContact`, :mod:`confiner.contact._terms`);
only the stencils have three DOFs per node.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confiner.contact._pairs import PlaneContact
from confiner.contact._surface import SurfacePoints
from confiner.contact._terms import ContactContribution, al_terms, stencil_dofs
from confiner.fem._quad9 import gauss_legendre_2d
from confiner.fem._quad9 import shape_functions as quad9_shape_functions

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def face_points(points: Array, faces: IntArray) -> SurfacePoints:
    """Nodal contact points of a surface of quad9 faces (node-to-plane contact).

    Parameters
    ----------
    points : ndarray, shape (n_points, 3)
        Reference node coordinates (D0).
    faces : ndarray of int, shape (F, 9)
        The faces' nodes in quad9 order.

    Returns
    -------
    SurfacePoints
        The surface's nodes (sorted), their tributary reference areas (D0^2, 3x3
        Gauss rule on each face) and a tributary length sqrt(area) for the penalty.
    """
    st, w = gauss_legendre_2d(3)
    N, dN = quad9_shape_functions(st)
    X = points[faces]  # (F, 9, 3)
    t1 = np.einsum("ga,fai->fgi", dN[:, :, 0], X)
    t2 = np.einsum("ga,fai->fgi", dN[:, :, 1], X)
    dA = np.linalg.norm(np.cross(t1, t2), axis=-1) * w  # (F, g)
    per_node = np.einsum("ga,fg->fa", N, dA)
    weight = np.bincount(faces.ravel(), weights=per_node.ravel(), minlength=len(points)).astype(
        np.float64
    )
    nodes = np.unique(faces)
    return SurfacePoints(nodes=nodes, weight=weight[nodes], size=np.sqrt(weight[nodes]))


@dataclass
class PlaneContact3D(PlaneContact):
    """Contact of a 3D surface's nodes with the rigid plane ``x[axis] >= level``.

    Parameters
    ----------
    name : str
        Label (``"cell-glass"``, ``"gel-glass"``).
    surface : SurfacePoints
        The slave nodes and their tributary areas (:func:`face_points`).
    penalty : ndarray, shape (n,)
        Per-point penalty (E_gel / D0; the converged answer does not depend on it).
    axis : int
        The plane's normal axis (2: the glass z = level).
    level : float
        The plane's position (D0).
    """

    axis: int = 2

    def coupled_dofs(self) -> IntArray:
        """Every DOF this contact can couple (its slave nodes; the plane is rigid)."""
        return stencil_dofs(self.surface.nodes[:, None], 3).ravel()

    def contribution(
        self, x: Array, geometric: bool = True, convex: bool = False
    ) -> ContactContribution:
        """Energy and derivatives at nodal positions ``x`` (n_points, 3); the Hessian
        blocks (3 x 3 per active node) are PSD already."""
        g = self.gaps(x)
        energy, d_gap, d2_gap, active = al_terms(
            g, self.surface.weight, self.penalty, self.multiplier
        )
        nodes = self.surface.nodes[active]
        grad = np.zeros((len(nodes), 3))
        grad[:, self.axis] = d_gap[active]
        hess = np.zeros((len(nodes), 3, 3))
        hess[:, self.axis, self.axis] = d2_gap[active]
        return ContactContribution(
            float(energy.sum()), [(stencil_dofs(nodes[:, None], 3), grad, hess)]
        )

    def force_blocks(self, x: Array) -> list[tuple[IntArray, Array]]:
        """Energy gradient only, as (dofs (k, 3), grad (k, 3)) blocks (the residual path)."""
        g = self.gaps(x)
        _, d_gap, _, active = al_terms(g, self.surface.weight, self.penalty, self.multiplier)
        nodes = self.surface.nodes[active]
        grad = np.zeros((len(nodes), 3))
        grad[:, self.axis] = d_gap[active]
        return [(stencil_dofs(nodes[:, None], 3), grad)]
