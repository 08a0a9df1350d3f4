"""Energy terms that couple many nodes at once (not element or contact stencils).

A global term, such as the volume penalty (:mod:`confiner.fem._volume_penalty`),
adds to the problem's energy, gradient and tangent. Its Hessian is given in two
parts, so that no dense block ever enters the sparse matrix:

- local blocks (small dense matrices on a few DOFs each, scattered like contact
  stencils), and
- a low-rank part ``U diag(c) U^T`` with ``U`` dense, n x k, k small, which the
  linear solver applies by Sherman-Morrison-Woodbury
  (:mod:`confiner.solver._low_rank`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class TermHessian:
    """The Hessian of a global term: local blocks plus ``factors diag(weights) factors^T``.

    Attributes
    ----------
    dofs : ndarray of int, shape (m, s)
        Global DOFs of each local block.
    blocks : ndarray, shape (m, s, s)
        The local blocks (energy units per DOF^2).
    factors : ndarray, shape (n_dofs, k)
        Dense columns over the global DOFs.
    weights : ndarray, shape (k,)
        Their weights (>= 0 for a positive semi-definite low-rank part).
    """

    dofs: IntArray
    blocks: Array
    factors: Array
    weights: Array

    @classmethod
    def of_blocks(cls, dofs: IntArray, blocks: Array, n_dofs: int) -> TermHessian:
        """Local blocks only (an empty low-rank part over ``n_dofs`` global DOFs)."""
        return cls(dofs, blocks, np.zeros((n_dofs, 0)), np.zeros(0))


def psd_blocks(blocks: Array) -> Array:
    """Each symmetric block (m, s, s) projected onto the PSD cone: its negative
    eigenvalues set to zero (the ``convex`` Hessian of a global term)."""
    w, V = np.linalg.eigh(blocks)
    out: Array = (V * np.maximum(w, 0.0)[:, None, :]) @ np.swapaxes(V, 1, 2)
    return out


class GlobalTerm(Protocol):
    """What :class:`~confiner.model.Problem` needs of a global energy term."""

    name: str

    @property
    def dofs(self) -> IntArray:
        """Global DOFs its local blocks can touch, shape (m, s)."""
        ...

    def energy(self, u: Array) -> float:
        """The term's energy at global displacement ``u``."""
        ...

    def gradient(self, u: Array) -> Array:
        """d energy / du, global (length 2 n_points)."""
        ...

    def hessian(self, u: Array, convex: bool = False) -> TermHessian:
        """The Hessian; with ``convex``, a positive semi-definite version."""
        ...
