"""A region: cells of one element type with their quadrature, geometry precomputed."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._element import QUAD9, Element
from confiner.materials._tensor import det2, det3, inv2, inv3

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Sample points per direction of the validity checks (nodes included).
SAMPLES_PER_DIRECTION = 5


def _inverse_and_det(jac: Array) -> tuple[Array, Array]:
    """Inverse and determinant of (..., d, d) matrices (closed form for d = 2, 3)."""
    if jac.shape[-1] == 2:
        return inv2(jac)
    return inv3(jac)


def _jacobians(reference: Array, dN: Array) -> Array:
    """dX/dxi (E, Q, dim, dim) of elements with nodes ``reference`` (E, n, dim)."""
    if reference.shape[-1] == 3:
        return np.matmul(np.swapaxes(reference, 1, 2)[:, None], dN[None])
    return np.einsum("eaI,qaj->eqIj", reference, dN)


class Region:
    """The cells of one element type, with their quadrature and reference geometry.

    Parameters
    ----------
    points : ndarray, shape (n_points, dim)
        Reference coordinates of all nodes of the problem (global numbering).
    cells : ndarray, shape (n_cells, element.n_nodes)
        Connectivity in global node numbers, positively oriented.
    element : Element
        The element type (default quad9).
    quadrature_order : int
        Gauss points per direction (3 integrates the quad9 mass matrix exactly).
    name : str
        Label used in messages.

    Attributes
    ----------
    reference : ndarray, shape (E, n, dim)
        Nodal reference coordinates per element.
    points, weights : ndarray
        The quadrature rule in reference coordinates.
    N, dN : ndarray
        Shape functions (Q, n) and their reference derivatives (Q, n, dim) at the
        Gauss points.
    dNdX : ndarray, shape (E, Q, n, dim)
        Shape-function gradients with respect to the reference coordinates.
    det : ndarray, shape (E, Q)
        Determinant of the reference Jacobian dX/dxi (positive: checked).
    sample_N, sample_dN : ndarray
        Shape functions and derivatives at the sample grid.
    sample_det : ndarray, shape (E, S)
        Reference Jacobian determinant at the samples.
    sample_inverse_jacobian : ndarray, shape (E, S, dim, dim)
        dxi/dX at the samples (identity where the Jacobian vanishes).

    Raises
    ------
    ValueError
        When an element has a non-positive reference Jacobian at a Gauss point.
    """

    def __init__(
        self,
        points: Array,
        cells: IntArray,
        element: Element = QUAD9,
        quadrature_order: int = 3,
        name: str = "region",
    ) -> None:
        self.name = name
        self.element = element
        self.quadrature_order = int(quadrature_order)
        self.cells = np.asarray(cells, dtype=np.int64)
        if self.cells.ndim != 2 or self.cells.shape[1] != element.n_nodes:
            raise ValueError(
                f"{name}: cells must have shape (n, {element.n_nodes}) for {element.name}, "
                f"got {self.cells.shape}"
            )
        self.reference = np.asarray(points, dtype=float)[self.cells]
        self.points, self.weights = element.quadrature(self.quadrature_order)
        self.N, self.dN = element.shape_functions(self.points)
        jac = _jacobians(self.reference, self.dN)
        inv_jac, self.det = _inverse_and_det(jac)
        if np.any(self.det <= 0.0):
            bad = int(np.argmin(self.det.min(axis=1)))
            raise ValueError(
                f"{name}: element {bad} has a non-positive reference Jacobian; "
                "the mesh is tangled or not counter-clockwise"
            )
        if element.dim == 3:  # batched products: einsum is slow on 27-node elements
            self.dNdX = np.matmul(self.dN[None], inv_jac)
        else:
            self.dNdX = np.einsum("qaj,eqjI->eqaI", self.dN, inv_jac)
        samples = element.sample_points(SAMPLES_PER_DIRECTION)
        self.sample_N, self.sample_dN = element.shape_functions(samples)
        sample_jac = _jacobians(self.reference, self.sample_dN)
        self.sample_det = det2(sample_jac) if element.dim == 2 else det3(sample_jac)
        eye = np.eye(element.dim)
        safe = np.where(np.abs(self.sample_det)[..., None, None] > 0, sample_jac, eye)
        if element.dim == 3:
            self.sample_inverse_jacobian = inv3(safe)[0]
        else:
            self.sample_inverse_jacobian = np.linalg.inv(safe)

    @property
    def dim(self) -> int:
        """Spatial dimension of the region."""
        return self.element.dim

    @property
    def n_cells(self) -> int:
        """Number of elements."""
        return len(self.cells)

    @property
    def nodes(self) -> IntArray:
        """The region's nodes (sorted global numbers)."""
        return np.unique(self.cells)
