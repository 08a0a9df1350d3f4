"""Contact points at the nodes of a chain of quadratic boundary edges."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confiner.fem._kinematics import Kinematics
from confiner.fem._quad9 import edge_shape_functions, gauss_legendre_1d

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class SurfacePoints:
    """Slave nodes of a contact surface with their tributary reference areas.

    Attributes
    ----------
    nodes : ndarray of int, shape (n,)
        Node ids, in order along the surface.
    weight : ndarray, shape (n,)
        Tributary reference area: the integral of the node's edge shape function
        (axisymmetric: times 2 pi r; plane strain: per unit depth).
    size : ndarray, shape (n,)
        Tributary reference length (for penalty scaling).
    """

    nodes: IntArray
    weight: Array
    size: Array

    def positions(self, x: Array) -> Array:
        """Current positions of the points from nodal positions ``x`` (n_points, 2)."""
        return x[self.nodes]

    def __len__(self) -> int:
        return len(self.nodes)


def surface_nodes(points: Array, edges: IntArray, kinematics: Kinematics) -> SurfacePoints:
    """Nodal contact points of a chain of 3-node edges (node-to-segment contact).

    Weights are the consistent integrals of the quadratic edge shape functions,
    i.e. Simpson's 1/6, 4/6, 1/6 of the edge length on a straight edge at
    constant radius. Nodes on the symmetry axis carry zero weight in
    axisymmetry and are dropped.
    """
    s, w = gauss_legendre_1d(4)
    N, dN = edge_shape_functions(s)  # (g, 3)
    X = points[edges]  # (m, 3, 2)
    pos = np.einsum("gk,mki->mgi", N, X)
    jac = np.linalg.norm(np.einsum("gk,mki->mgi", dN, X), axis=-1)
    dA = jac * w[None, :] * kinematics.volume_factor(pos[..., 0])
    dS = jac * w[None, :]
    n_points = len(points)
    weight = np.bincount(
        edges.ravel(), weights=np.einsum("gk,mg->mk", N, dA).ravel(), minlength=n_points
    )
    size = np.bincount(
        edges.ravel(), weights=np.einsum("gk,mg->mk", N, dS).ravel(), minlength=n_points
    )
    ordered = np.concatenate([edges[:, :2].ravel(), edges[-1:, 2]])
    keep = weight[ordered] > 1e-14 * weight.max()
    nodes = ordered[keep]
    return SurfacePoints(nodes=nodes, weight=weight[nodes], size=size[nodes])
