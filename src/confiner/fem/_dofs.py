"""The map from nodes to degrees of freedom: node-major, ``dim`` per node."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class DofMap:
    """Degrees of freedom of ``n_points`` nodes with ``dim`` displacement components each.

    DOF ``dim * node + component`` (node-major), the layout every vector and
    matrix of a problem shares.

    Examples
    --------
    >>> import numpy as np
    >>> dofs = DofMap(n_points=4, dim=2)
    >>> dofs.n_dofs, dofs.node_dofs(np.array([1, 3]), component=1).tolist()
    (8, [3, 7])
    >>> dofs.element_dofs(np.array([[0, 2]])).tolist()
    [[0, 1, 4, 5]]
    """

    n_points: int
    dim: int = 2

    @property
    def n_dofs(self) -> int:
        """Number of DOFs."""
        return self.dim * self.n_points

    def node_dofs(self, nodes: IntArray, component: int | None = None) -> IntArray:
        """DOFs of ``nodes``: one component (shape of ``nodes``) or all (flattened, node-major)."""
        nodes = np.asarray(nodes, dtype=np.int64)
        if component is not None:
            if not 0 <= component < self.dim:
                raise ValueError(f"component must be in [0, {self.dim}), got {component}")
            return self.dim * nodes + component
        return (self.dim * nodes[..., None] + np.arange(self.dim)).reshape(*nodes.shape[:-1], -1)

    def element_dofs(self, cells: IntArray) -> IntArray:
        """DOFs of each element, shape (n_cells, n_nodes * dim), node-major."""
        return self.node_dofs(np.asarray(cells, dtype=np.int64))

    def as_nodal(self, u: Array) -> Array:
        """A DOF vector as one row per node, shape (n_points, dim)."""
        return np.asarray(u).reshape(-1, self.dim)
