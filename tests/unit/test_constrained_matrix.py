"""P^T K P on a pattern fixed by K's pattern (fem/_constrained_matrix.py)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from confiner._jit import compiled_kernels_available
from confiner.fem._constrained_matrix import ROWS_PER_CHUNK, ConstrainedMatrix


def _case(n_unknowns: int, n_slaves: int, seed: int) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """A symmetric K on the unknowns then the slaves, and a prolongation whose slave rows
    interpolate 3 or 9 unknowns (as hanging nodes do)."""
    rng = np.random.default_rng(seed)
    n = n_unknowns + n_slaves
    i, j = rng.integers(0, n, size=(2, 8 * n))
    A = sp.csr_matrix((rng.normal(size=8 * n), (i, j)), shape=(n, n))
    K = (A + A.T + sp.eye(n)).tocsr()
    rows = [np.arange(n_unknowns)]
    cols = [np.arange(n_unknowns)]
    vals = [np.ones(n_unknowns)]
    for s in range(n_slaves):
        m = rng.choice(n_unknowns, size=3 if s % 2 else 9, replace=False)
        rows.append(np.full(len(m), n_unknowns + s))
        cols.append(m)
        vals.append(rng.normal(size=len(m)))
    P = sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(n, n_unknowns),
    )
    return K, P


@pytest.mark.parametrize("threads", ["1", "2"])
@pytest.mark.parametrize("numba", [True, False], ids=["compiled", "numpy"])
def test_reduced_matrix_is_p_t_k_p_and_keeps_its_pattern(monkeypatch, threads, numba) -> None:
    if numba and not compiled_kernels_available():
        pytest.skip("numba not installed")
    if not numba:
        monkeypatch.setenv("CONFINER_NO_NUMBA", "1")
    monkeypatch.setenv("CONFINER_KERNEL_THREADS", threads)
    K, P = _case(2 * ROWS_PER_CHUNK + 300, 500, seed=1)  # three chunks of rows
    reduce = ConstrainedMatrix(P)
    want = (P.T @ K @ P).tocsr()
    scale = abs(want).max()
    got = reduce(K)
    assert got.has_sorted_indices
    assert abs(got - want).max() <= 1e-13 * scale
    # Values that are zero now (a contact coupling carrying no force) keep their entries:
    # the reduced pattern depends on K's pattern only (compiled), so PARDISO's analysis
    # holds.
    K0 = K.copy()
    K0.data[::3] = 0.0
    again = reduce(K0)
    assert abs(again - (P.T @ K0 @ P)).max() <= 1e-13 * scale
    if numba:
        assert np.array_equal(again.indptr, got.indptr)
        assert np.array_equal(again.indices, got.indices)
        assert reduce.pattern_changes == 1
    # A grown pattern of K is found and set up anew.
    grown = (K + sp.csr_matrix(([1.0, 1.0], ([0, 5], [5, 0])), shape=K.shape)).tocsr()
    assert abs(reduce(grown) - (P.T @ grown @ P)).max() <= 1e-13 * scale
    if numba:
        assert reduce.pattern_changes == 2
