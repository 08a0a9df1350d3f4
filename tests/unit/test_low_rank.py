"""Sparse + low-rank tangents solved by Sherman-Morrison-Woodbury, against dense algebra."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from confiner.solver import SuperLUSolver
from confiner.solver._low_rank import LowRankSolver, LowRankTangent, shift_diagonal


def _system(n: int = 80, negative: int = 3, seed: int = 0):
    """A symmetric sparse A with ``negative`` negative eigenvalues (strong diagonal, so
    that SuperLU pivots on the diagonal and reports the inertia), U (n x 2) and c."""
    rng = np.random.default_rng(seed)
    d = rng.uniform(2.0, 4.0, n)
    d[:negative] *= -1.0
    off = sp.random(
        n, n, density=0.05, random_state=seed, data_rvs=lambda k: rng.uniform(-0.3, 0.3, k)
    )
    A = (sp.diags(d) + 0.5 * (off + off.T)).tocsr()
    U = 0.3 * rng.standard_normal((n, 2))
    U[0, :] = [6.0, 0.0]  # the first column lifts the first negative direction
    c = np.array([1.0, 0.4])
    return A, U, c, rng.standard_normal(n)


def test_smw_solve_and_solve_again_match_a_dense_solve(record) -> None:
    A, U, c, b = _system()
    M = LowRankTangent(A, U, c)
    dense = M.toarray()
    solver = LowRankSolver(SuperLUSolver())
    x = solver.solve(M, b)
    b2 = np.cos(np.arange(len(b)))
    x2 = solver.solve_again(b2)
    assert x2 is not None
    err = max(
        np.abs(x - np.linalg.solve(dense, b)).max() / np.abs(x).max(),
        np.abs(x2 - np.linalg.solve(dense, b2)).max() / np.abs(x2).max(),
    )
    record(
        "Sherman-Morrison-Woodbury vs dense solve (n = 80, rank 2, indefinite)",
        err,
        "numpy.linalg.solve of A + U C U^T",
        "1e-10 relative",
        "round-off of a well-conditioned system",
    )
    assert err < 1e-10
    assert np.abs(M @ x - b).max() < 1e-10 * np.abs(b).max()


def test_inertia_of_the_whole_tangent() -> None:
    """neg(A + U C U^T) = neg(A) - #(eig(C^-1 + U^T A^-1 U) <= 0), here 3 -> 2."""
    A, U, c, b = _system()
    M = LowRankTangent(A, U, c)
    inner = SuperLUSolver()
    inner.solve(A, b)
    assert inner.negative_eigenvalues == 3
    solver = LowRankSolver(SuperLUSolver())
    solver.solve(M, b)
    expected = int(np.count_nonzero(np.linalg.eigvalsh(M.toarray()) < 0.0))
    assert expected == 2
    assert solver.negative_eigenvalues == expected


def test_inertia_with_pardiso() -> None:
    pytest.importorskip("pypardiso")
    from confiner.solver import PardisoSolver

    A, U, c, b = _system(seed=3)
    M = LowRankTangent(A, U, c)
    solver = LowRankSolver(PardisoSolver())
    x = solver.solve(M, b)
    assert np.abs(x - np.linalg.solve(M.toarray(), b)).max() < 1e-8 * np.abs(x).max()
    expected = int(np.count_nonzero(np.linalg.eigvalsh(M.toarray()) < 0.0))
    assert solver.negative_eigenvalues == expected


def test_a_sparse_matrix_passes_straight_through() -> None:
    A, _, _, b = _system()
    plain = SuperLUSolver()
    wrapped = LowRankSolver(SuperLUSolver())
    assert np.array_equal(wrapped.solve(A, b), plain.solve(A, b))
    assert wrapped.negative_eigenvalues == plain.negative_eigenvalues
    again = wrapped.solve_again(b)
    assert again is not None and np.array_equal(again, plain.solve(A, b))


def test_diagonal_and_levenberg_marquardt_shift() -> None:
    A, U, c, b = _system()
    M = LowRankTangent(A, U, c)
    assert np.allclose(M.diagonal(), np.diag(M.toarray()), rtol=0, atol=1e-13)
    shift = 0.01 * np.abs(M.diagonal())
    shifted = shift_diagonal(M, shift)
    assert isinstance(shifted, LowRankTangent)
    assert np.allclose(shifted.toarray(), M.toarray() + np.diag(shift), rtol=0, atol=1e-13)
    # sparse matrices: the same matrix as before the low-rank type existed
    plain = shift_diagonal(A, shift)
    assert isinstance(plain, sp.csr_matrix)
    assert np.array_equal(plain.toarray(), (A + sp.diags(shift)).tocsr().toarray())
    x = LowRankSolver(SuperLUSolver()).solve(shifted, b)
    assert np.abs(shifted @ x - b).max() < 1e-10 * np.abs(b).max()


def test_negative_weights_are_refused() -> None:
    A, U, c, _ = _system()
    with pytest.raises(ValueError, match=">= 0"):
        LowRankTangent(A, U, -c)
