"""Linear multi-point constraints on DOFs: u_s = sum_j w_sj u_mj (hanging nodes).

The nested 3D gel (:mod:`confiner.mesh._nested_gel`) has nodes that follow a coarse
face. The problem keeps them out of its unknowns q: the displacement fills them in
from their masters, the gradient and every column of the tangent hand each slave's
entry on to its masters with the same weights (u = P q, gradient P^T g, tangent
P^T K P), so the solver sees an ordinary symmetric system in q.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from confiner.mesh._nested_gel import HangingNodes

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class DofConstraints:
    """u[slaves] = sum_j weights[:, j] u[masters[:, j]] (masters are never slaves).

    Attributes
    ----------
    slaves : ndarray of int, shape (s,)
    masters : ndarray of int, shape (s, m)
    weights : ndarray, shape (s, m)
    """

    slaves: IntArray
    masters: IntArray
    weights: Array

    def __post_init__(self) -> None:
        if np.isin(self.masters[self.weights != 0.0], self.slaves).any():
            raise ValueError("a constrained DOF's master is constrained itself")

    def __len__(self) -> int:
        return len(self.slaves)

    @classmethod
    def from_hanging(
        cls, hanging: HangingNodes, dim: int, prescribed: NDArray[np.bool_]
    ) -> DofConstraints:
        """Every component of every hanging node, except the prescribed ones (a hanging
        node on a symmetry plane keeps its prescribed normal component: its masters
        lie on the plane too, so the two agree)."""
        comp = np.arange(dim)
        slaves = (dim * hanging.nodes[:, None] + comp).ravel()
        masters = (dim * hanging.masters[:, None, :] + comp[None, :, None]).reshape(len(slaves), -1)
        weights = np.repeat(hanging.weights, dim, axis=0)
        keep = ~np.asarray(prescribed)[slaves]
        return cls(slaves[keep], masters[keep], weights[keep])

    def apply(self, u: Array) -> None:
        """Set the slaves of the global vector ``u`` (in place) from their masters."""
        u[self.slaves] = np.einsum("sm,sm->s", self.weights, u[self.masters])

    def transpose(self, g: Array) -> Array:
        """Hand each slave's entry of ``g`` (n_dofs,) or (n_dofs, k) on to its masters;
        the slaves' rows of the result are zero."""
        out = np.array(g, dtype=float, copy=True)
        share = self.weights[:, :, None] * out[self.slaves][:, None].reshape(
            len(self.slaves), 1, -1
        )
        flat = out.reshape(len(out), -1)
        cols = flat.shape[1]
        for c in range(cols):
            flat[:, c] += np.bincount(
                self.masters.ravel(), weights=share[:, :, c].ravel(), minlength=len(out)
            )
        flat[self.slaves] = 0.0
        return out

    def prolongation(self, unknown_of: IntArray, n_unknowns: int) -> sp.csr_matrix:
        """P with u_ext = P q: rows the extended unknowns (the unknowns, then slave i at
        ``n_unknowns + i``), columns the unknowns. ``unknown_of[dof]`` is each DOF's
        unknown (-1: prescribed, whose masters' columns drop)."""
        first_slot = n_unknowns
        rows = [np.arange(n_unknowns)]
        cols = [np.arange(n_unknowns)]
        vals = [np.ones(n_unknowns)]
        m_cols = unknown_of[self.masters]
        keep = (m_cols >= 0) & (self.weights != 0.0)
        slot = np.broadcast_to(first_slot + np.arange(len(self.slaves))[:, None], m_cols.shape)
        rows.append(slot[keep])
        cols.append(m_cols[keep])
        vals.append(self.weights[keep])
        n_ext = first_slot + len(self.slaves)
        return sp.csr_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
            shape=(n_ext, n_unknowns),
        )
