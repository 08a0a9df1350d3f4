"""Sparse assembly into the reduced (free-DOF) system with a pattern computed once."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


class ReducedAssembler:
    """Scatter element matrices straight into CSR storage of the free DOFs.

    Parameters
    ----------
    reduced_index : ndarray of int, shape (n_dofs,)
        For every global DOF its index among the free DOFs, or -1 if prescribed.
    element_dofs : sequence of ndarray, each shape (E_b, n_b)
        Global DOFs of the elements of each body.
    extra_blocks : sequence of ndarray of int
        Global DOF sets whose full coupling is added to the pattern (contact
        zones), so that the pattern never changes while contact evolves.

    Notes
    -----
    The CSR pattern is built once from sorted ``row * n + col`` keys; each
    assembly is one ``np.bincount`` over the element entries, so there is no
    Python loop over elements and no COO-to-CSR conversion per Newton step.
    """

    def __init__(
        self,
        reduced_index: IntArray,
        element_dofs: Sequence[IntArray],
        extra_blocks: Sequence[IntArray] = (),
    ) -> None:
        self.reduced_index = np.asarray(reduced_index, dtype=np.int64)
        self.n_free = int(self.reduced_index.max()) + 1
        self._masks: list[NDArray[np.bool_]] = []
        keys = []
        for dofs in element_dofs:
            red = self.reduced_index[dofs]
            rows = np.repeat(red[:, :, None], red.shape[1], axis=2)
            cols = np.repeat(red[:, None, :], red.shape[1], axis=1)
            mask = (rows >= 0) & (cols >= 0)
            self._masks.append(mask)
            keys.append(rows[mask] * self.n_free + cols[mask])
        n_body_keys = sum(len(k) for k in keys)
        for block in extra_blocks:
            red = self.reduced_index[np.unique(block)]
            red = red[red >= 0]
            keys.append((red[:, None] * self.n_free + red[None, :]).ravel())
        all_keys = np.concatenate(keys)
        unique, inverse = np.unique(all_keys, return_inverse=True)
        inverse = inverse[:n_body_keys]
        self._keys = unique
        self._inverse = inverse
        self.nnz = len(unique)
        rows_u = unique // self.n_free
        self.indices = (unique % self.n_free).astype(np.int32)
        self.indptr = np.zeros(self.n_free + 1, dtype=np.int32)
        np.cumsum(np.bincount(rows_u, minlength=self.n_free), out=self.indptr[1:])
        self._element_dofs = [np.asarray(d) for d in element_dofs]

    def matrix(
        self,
        element_matrices: Sequence[Array],
        coo: tuple[IntArray, IntArray, Array] | None = None,
    ) -> sp.csr_matrix:
        """Assemble the reduced matrix on the fixed pattern.

        Parameters
        ----------
        element_matrices : sequence of ndarray
            One (E_b, n_b, n_b) array per body.
        coo : (rows, cols, values), optional
            Further entries in global DOF numbering (contact); they must fall
            inside the pattern (bodies + ``extra_blocks``).
        """
        values = np.concatenate([k[m] for k, m in zip(element_matrices, self._masks, strict=True)])
        data = np.bincount(self._inverse, weights=values, minlength=self.nnz)
        if coo is not None and len(coo[0]):
            r = self.reduced_index[coo[0]]
            c = self.reduced_index[coo[1]]
            keep = (r >= 0) & (c >= 0)
            key = r[keep] * self.n_free + c[keep]
            pos = np.searchsorted(self._keys, key)
            if np.any(pos >= self.nnz) or np.any(self._keys[np.minimum(pos, self.nnz - 1)] != key):
                raise ValueError("matrix entries outside the assembly pattern")
            data += np.bincount(pos, weights=coo[2][keep], minlength=self.nnz)
        return sp.csr_matrix((data, self.indices, self.indptr), shape=(self.n_free, self.n_free))

    def full_vector(self, element_vectors: Sequence[Array], n_dofs: int) -> Array:
        """Assemble a global (all-DOF) vector from one (E_b, n_b) array per body."""
        out = np.zeros(n_dofs)
        for vec, dofs in zip(element_vectors, self._element_dofs, strict=True):
            out += np.bincount(dofs.ravel(), weights=vec.ravel(), minlength=n_dofs)
        return out

    def reduce_vector(self, full: Array) -> Array:
        """Restrict a global vector to the free DOFs."""
        free = self.reduced_index >= 0
        out = np.zeros(self.n_free)
        out[self.reduced_index[free]] = full[free]
        return out
