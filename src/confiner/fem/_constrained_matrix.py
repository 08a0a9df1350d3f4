"""P^T K P on a pattern that depends on K's pattern only.

A model with hanging nodes (the nested 3D gel) solves on its unknowns: the
assembled matrix K of the unknowns and the constrained DOFs is reduced to
P^T K P, P the prolongation (``model/_constraints.py``). SciPy's sparse product
drops the entries whose sum is zero, so the reduced pattern changed with the
values: wherever a contact coupling of the assembled pattern carried no force
at the moment (a point just out of contact). Each change cost PARDISO a new
symbolic analysis: 33 analyses for 16 pattern changes in one 3D solve, about
1 s each on its 70,904 unknowns.

:class:`ConstrainedMatrix` computes the two products R (K P) (R = P^T) on the
patterns of the symbolic products, found once per pattern of K (the product of
the patterns with every value positive, so nothing cancels), with a compiled
row-by-row kernel (Gustavson's, over chunks of rows in parallel). Without the
compiled kernels it is SciPy's product, as before.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from confiner._jit import (
    compiled_kernels_available,
    jit,
    jit_parallel,
    kernel_threads,
    parallel_lock,
    prange,
)

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Rows per chunk of the compiled product (each chunk keeps one column marker).
ROWS_PER_CHUNK = 4096


@jit
def _product_rows(a_ptr, a_idx, a_val, b_ptr, b_idx, b_val, c_ptr, c_idx, c_val, marker,
                  start, stop):  # fmt: skip
    """C[start:stop] += A[start:stop] B on C's fixed pattern (Gustavson's row loop)."""
    for i in range(start, stop):
        for p in range(c_ptr[i], c_ptr[i + 1]):
            marker[c_idx[p]] = p
        for pa in range(a_ptr[i], a_ptr[i + 1]):
            j = a_idx[pa]
            v = a_val[pa]
            for pb in range(b_ptr[j], b_ptr[j + 1]):
                c_val[marker[b_idx[pb]]] += v * b_val[pb]


@jit_parallel
def _product_chunks_parallel(a_ptr, a_idx, a_val, b_ptr, b_idx, b_val, c_ptr, c_idx, c_val,
                             n_cols, bounds):  # fmt: skip
    for c in prange(len(bounds) - 1):
        marker = np.empty(n_cols, dtype=np.int64)
        _product_rows(a_ptr, a_idx, a_val, b_ptr, b_idx, b_val, c_ptr, c_idx, c_val, marker,
                      bounds[c], bounds[c + 1])  # fmt: skip


def _symbolic(A: sp.csr_matrix, B: sp.csr_matrix) -> sp.csr_matrix:
    """The pattern of A B (sorted), whatever the values."""
    a = sp.csr_matrix((np.ones(A.nnz), A.indices, A.indptr), shape=A.shape)
    b = sp.csr_matrix((np.ones(B.nnz), B.indices, B.indptr), shape=B.shape)
    out = (a @ b).tocsr()
    out.sort_indices()
    return out


def fixed_pattern_product(A: sp.csr_matrix, B: sp.csr_matrix, C: sp.csr_matrix) -> Array:
    """The values of A B on the pattern of C (which must hold A B's), compiled."""
    n_rows = A.shape[0]
    out = np.zeros(C.nnz)
    a, b, c = (A.indptr, A.indices, A.data), (B.indptr, B.indices, B.data), (C.indptr, C.indices)
    bounds = np.arange(0, n_rows + ROWS_PER_CHUNK, ROWS_PER_CHUNK).clip(max=n_rows)
    if kernel_threads() > 1 and len(bounds) > 2:
        with parallel_lock:
            _product_chunks_parallel(*a, *b, *c, out, B.shape[1], bounds)
    else:
        _product_rows(*a, *b, *c, out, np.empty(B.shape[1], dtype=np.int64), 0, n_rows)
    return out


class ConstrainedMatrix:
    """P^T K P for a fixed prolongation P, on a pattern fixed by K's.

    Parameters
    ----------
    prolongation : scipy.sparse matrix, shape (n_extended, n_unknowns)
    """

    def __init__(self, prolongation: sp.spmatrix) -> None:
        self.prolongation = sp.csr_matrix(prolongation)
        self.prolongation.sort_indices()
        self.restriction = sp.csr_matrix(self.prolongation.T)
        self.restriction.sort_indices()
        self._key: tuple[IntArray, IntArray] | None = None
        self._patterns: tuple[sp.csr_matrix, sp.csr_matrix] | None = None
        #: Symbolic set-ups so far (one per pattern of K).
        self.pattern_changes = 0

    def _same_key(self, K: sp.csr_matrix) -> bool:
        if self._key is None:
            return False
        indptr, indices = self._key
        return (
            K.indices.shape == indices.shape
            and np.array_equal(K.indptr, indptr)
            and np.array_equal(K.indices, indices)
        )

    def __call__(self, K: sp.csr_matrix) -> sp.csr_matrix:
        """P^T K P (CSR, sorted indices)."""
        if not compiled_kernels_available():
            out = (self.restriction @ K @ self.prolongation).tocsr()
            out.sort_indices()
            return out
        K = sp.csr_matrix(K)
        if not K.has_sorted_indices:
            K.sort_indices()
        if not self._same_key(K):
            kp = _symbolic(K, self.prolongation)
            self._patterns = (kp, _symbolic(self.restriction, kp))
            self._key = (K.indptr.copy(), K.indices.copy())
            self.pattern_changes += 1
        assert self._patterns is not None
        kp, reduced = self._patterns
        kp_values = sp.csr_matrix(
            (fixed_pattern_product(K, self.prolongation, kp), kp.indices, kp.indptr),
            shape=kp.shape,
        )
        values = fixed_pattern_product(self.restriction, kp_values, reduced)
        return sp.csr_matrix((values, reduced.indices, reduced.indptr), shape=reduced.shape)


__all__ = ["ConstrainedMatrix", "fixed_pattern_product"]
