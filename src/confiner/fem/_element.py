"""Finite elements as objects: what a region needs to know of its element type.

An element is its reference shape: the node coordinates, the shape functions and
their derivatives, a quadrature rule, the boundary facets (edges in 2D, faces in
3D) with their own nodes in order, and a grid of sample points for validity checks:
the 9-node quadrilateral (2D) and the 27-node hexahedron (3D, faces of quad9).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from confiner.fem import _hex27, _quad9

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


class Element(Protocol):
    """A Lagrange element type in its reference coordinates."""

    @property
    def name(self) -> str:
        """Name, as VTK/meshio write it (``"quad9"``, ``"hexahedron27"``)."""
        ...

    @property
    def dim(self) -> int:
        """Reference dimension (2 or 3)."""
        ...

    @property
    def n_nodes(self) -> int:
        """Nodes per element."""
        ...

    @property
    def node_coordinates(self) -> Array:
        """Reference coordinates of the nodes, shape (n_nodes, dim)."""
        ...

    @property
    def facets(self) -> IntArray:
        """Local nodes of each boundary facet (edges in 2D, faces in 3D), in order."""
        ...

    def shape_functions(self, xi: Array) -> tuple[Array, Array]:
        """Values (n, n_nodes) and reference derivatives (n, n_nodes, dim) at ``xi``."""
        ...

    def quadrature(self, order: int) -> tuple[Array, Array]:
        """Gauss points (n, dim) and weights (n,) with ``order`` points per direction."""
        ...

    def sample_points(self, per_direction: int) -> Array:
        """A regular grid of reference points including the nodes, shape (n, dim)."""
        ...

    def facet_shape_functions(self, s: Array) -> tuple[Array, Array]:
        """Basis of one facet and its derivatives at facet coordinates ``s``."""
        ...


@dataclass(frozen=True)
class Quad9:
    """The nine-node Lagrange quadrilateral (biquadratic), VTK node order.

    Corners counter-clockwise, then the mid-edge nodes (bottom, right, top, left),
    then the centre node; the edges run counter-clockwise, each as (start, middle,
    end).

    Examples
    --------
    >>> import numpy as np
    >>> N, dN = QUAD9.shape_functions(np.array([[0.0, 0.0]]))
    >>> N.shape, dN.shape, float(N.sum())
    ((1, 9), (1, 9, 2), 1.0)
    """

    name: str = "quad9"
    dim: int = 2
    n_nodes: int = 9
    _nodes: Array = field(default_factory=lambda: _quad9.NODE_XI.copy(), repr=False)
    _edges: IntArray = field(default_factory=lambda: _quad9.EDGE_NODES.copy(), repr=False)

    @property
    def node_coordinates(self) -> Array:
        """Reference coordinates of the nodes, shape (9, 2)."""
        return self._nodes

    @property
    def facets(self) -> IntArray:
        """The four edges' local nodes, shape (4, 3), each ordered along the edge."""
        return self._edges

    def shape_functions(self, xi: Array) -> tuple[Array, Array]:
        """Values (n, 9) and derivatives (n, 9, 2) at reference points ``xi`` (n, 2)."""
        return _quad9.shape_functions(xi)

    def quadrature(self, order: int) -> tuple[Array, Array]:
        """Tensor-product Gauss-Legendre rule, ``order`` points per direction."""
        return _quad9.gauss_legendre_2d(order)

    def sample_points(self, per_direction: int) -> Array:
        """Regular ``per_direction`` x ``per_direction`` grid including the nodes."""
        return _quad9.sample_grid(per_direction)

    def facet_shape_functions(self, s: Array) -> tuple[Array, Array]:
        """Quadratic 3-node edge basis (nodes at s = -1, 0, 1) and its derivative."""
        return _quad9.edge_shape_functions(s)

    def linear_basis(self, xi: Array) -> Array:
        """The complete linear polynomials 1, xi, eta at ``xi``, shape (n, 3).

        The pressure space of the mixed (Q9/P1-disc) formulation.
        """
        xi = np.atleast_2d(xi)
        return np.column_stack([np.ones(len(xi)), xi[:, 0], xi[:, 1]])


@dataclass(frozen=True)
class Hex27:
    """The 27-node Lagrange hexahedron (triquadratic), VTK node order (cell type 29).

    Corners of the bottom face (zeta = -1) counter-clockwise, then of the top face;
    the mid-edge nodes of the bottom, the top and the vertical edges; the six face
    centres (x-, x+, y-, y+, z-, z+); the centre node. Each face is a quad9
    (:data:`QUAD9` order) whose corners turn counter-clockwise seen from outside, so
    that its normal d x/ds x d x/dt points out of the element.

    Examples
    --------
    >>> import numpy as np
    >>> N, dN = HEX27.shape_functions(np.array([[0.1, -0.3, 0.7]]))
    >>> N.shape, dN.shape, round(float(N.sum()), 12)
    ((1, 27), (1, 27, 3), 1.0)
    >>> HEX27.facets.shape
    (6, 9)
    """

    name: str = "hexahedron27"
    dim: int = 3
    n_nodes: int = 27
    _nodes: Array = field(default_factory=lambda: _hex27.NODE_XI.copy(), repr=False)
    _faces: IntArray = field(default_factory=lambda: _hex27.FACE_NODES.copy(), repr=False)

    @property
    def node_coordinates(self) -> Array:
        """Reference coordinates of the nodes, shape (27, 3)."""
        return self._nodes

    @property
    def facets(self) -> IntArray:
        """The six faces' local nodes, shape (6, 9), each in quad9 order, outward."""
        return self._faces

    def shape_functions(self, xi: Array) -> tuple[Array, Array]:
        """Values (n, 27) and derivatives (n, 27, 3) at reference points ``xi`` (n, 3)."""
        return _hex27.shape_functions(xi)

    def quadrature(self, order: int) -> tuple[Array, Array]:
        """Tensor-product Gauss-Legendre rule, ``order`` points per direction."""
        return _hex27.gauss_legendre_3d(order)

    def sample_points(self, per_direction: int) -> Array:
        """Regular ``per_direction``^3 grid including the nodes."""
        return _hex27.sample_grid(per_direction)

    def facet_shape_functions(self, s: Array) -> tuple[Array, Array]:
        """The quad9 basis of a face at face coordinates ``s`` (n, 2) and its derivatives."""
        return _quad9.shape_functions(s)

    def linear_basis(self, xi: Array) -> Array:
        """The complete linear polynomials 1, xi, eta, zeta at ``xi``, shape (n, 4)."""
        xi = np.atleast_2d(xi)
        return np.column_stack([np.ones(len(xi)), xi[:, 0], xi[:, 1], xi[:, 2]])


#: The quad9 element.
QUAD9 = Quad9()

#: The hexahedron27 element.
HEX27 = Hex27()

#: Element types by name.
ELEMENTS: dict[str, Element] = {QUAD9.name: QUAD9, HEX27.name: HEX27}
