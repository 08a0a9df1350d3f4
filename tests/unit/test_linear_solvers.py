"""Sparse direct solvers: solutions, pattern changes and the reused ordering."""

import contextlib

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from confiner.solver._linear import PardisoSolver, SuperLUSolver


def _laplacian(n: int, extra: list[tuple[int, int]] = ()) -> sp.csr_matrix:
    """A symmetric positive-definite 2D Laplacian plus symmetric couplings ``extra``."""
    one = sp.diags([-1.0, 2.0, -1.0], [-1, 0, 1], shape=(n, n))
    K = sp.kron(sp.identity(n), one) + sp.kron(one, sp.identity(n))
    K = K.tolil()
    for i, j in extra:
        K[i, j] = K[j, i] = -0.1
        K[i, i] += 0.1
        K[j, j] += 0.1
    return K.tocsr()


def _solvers():
    out = [SuperLUSolver()]
    with contextlib.suppress(ImportError):
        out.append(PardisoSolver())
    return out


@pytest.mark.parametrize("solver", _solvers(), ids=lambda s: s.name)
def test_solves_through_pattern_changes(solver) -> None:
    """Growing the pattern (as contact couplings do) keeps the solutions exact."""
    rng = np.random.default_rng(0)
    n = 20
    b = rng.normal(size=n * n)
    patterns = [[], [(0, 399)], [(0, 399), (5, 250)], [(0, 399), (5, 250)]]
    for extra in patterns:
        K = _laplacian(n, extra)
        x = solver.solve(K, b)
        assert np.allclose(x, spla.spsolve(K.tocsc(), b), rtol=1e-10, atol=1e-12)


def test_pardiso_reuses_its_ordering_until_the_pattern_grows_by_5_percent() -> None:
    pytest.importorskip("pypardiso")
    solver = PardisoSolver()
    n = 20
    b = np.ones(n * n)
    solver.solve(_laplacian(n), b)
    first = solver._ordering
    assert first is not None and sorted(first[0]) == list(range(1, n * n + 1))
    solver.solve(_laplacian(n, [(0, 399)]), b)  # 2 new entries: the ordering is reused
    assert solver._ordering is first
    many = [(i, i + 200) for i in range(0, 199, 2)]  # 200 new entries, > 5 % of the nnz
    K = _laplacian(n, many)
    assert K.nnz > 1.05 * _laplacian(n).nnz
    x = solver.solve(K, b)
    assert solver._ordering is not first  # METIS again
    assert np.allclose(x, spla.spsolve(K.tocsc(), b), rtol=1e-10)
