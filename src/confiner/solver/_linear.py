"""Sparse direct linear solvers behind one small interface."""

from __future__ import annotations

import glob
import os
import sys
from typing import Protocol

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

Array = NDArray[np.float64]


class LinearSolver(Protocol):
    """Solves K x = b for a symmetric sparse K (possibly indefinite)."""

    name: str
    #: Negative eigenvalues of the last factorised matrix (its inertia), or None
    #: where the factorisation does not tell.
    negative_eigenvalues: int | None

    def solve(self, K: sp.csr_matrix, b: Array) -> Array:
        """Factorise K and solve."""
        ...

    def solve_again(self, b: Array) -> Array | None:
        """Solve with the last factorisation (None if there is none)."""
        ...


#: SuperLU pivots on the diagonal unless it is below this fraction of its column's
#: largest entry. At SuperLU's default (1, partial pivoting) none of the first 60
#: tangents of a default solve at E_cell/E_gel = 0.01 kept its pivots on the diagonal
#: (no inertia); at 1e-3, 59 of 60 did, 29 of them indefinite, every inertia equal to
#: PARDISO's; the residuals were the same (4.6e-10 relative) and the factorisations
#: took 7.2 s instead of 13.1 s. (At 1e-2 the first, indefinite, tangent of the small
#: model still pivoted off the diagonal.)
SUPERLU_DIAG_PIVOT_THRESHOLD = 0.001


class SuperLUSolver:
    """SciPy's SuperLU with a symmetric (minimum-degree on A^T + A) ordering.

    The inertia is read off the factorisation when every pivot was taken on the
    diagonal (``perm_r == perm_c``, which symmetric mode with a small pivot
    threshold gives): then P K P^T = L U with U = D L^T, and the signs of U's
    diagonal are those of K's eigenvalues (Sylvester's law of inertia). Otherwise
    it is unknown (None).
    """

    name = "superlu"

    def __init__(self) -> None:
        self._lu: spla.SuperLU | None = None
        self.negative_eigenvalues: int | None = None

    def solve(self, K: sp.csr_matrix, b: Array) -> Array:
        """Factorise K and solve."""
        self._lu = spla.splu(
            K.tocsc(),
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=SUPERLU_DIAG_PIVOT_THRESHOLD,
            options={"SymmetricMode": True},
        )
        self.negative_eigenvalues = None
        if np.array_equal(self._lu.perm_r, self._lu.perm_c):
            self.negative_eigenvalues = int(np.count_nonzero(self._lu.U.diagonal() < 0.0))
        return self._lu.solve(b)

    def solve_again(self, b: Array) -> Array | None:
        """Solve with the last factorisation (None if there is none)."""
        return None if self._lu is None else self._lu.solve(b)


def _point_pypardiso_at_mkl() -> None:
    """Tell pypardiso where MKL's runtime is before it looks for it.

    Without ``PYPARDISO_MKL_RT``, pypardiso globs the whole environment
    recursively for ``*mkl_rt*`` on import and again for every solver object:
    0.5 s each, 10 % of a default solve (profiled). The ``mkl`` wheel puts the
    library in ``<prefix>/lib``, so one non-recursive look is enough; if it is
    not there, pypardiso's own search runs as before.
    """
    if "PYPARDISO_MKL_RT" in os.environ:
        return
    found = sorted(glob.glob(os.path.join(sys.prefix, "lib", "libmkl_rt.so*")), key=len)
    found += sorted(glob.glob(os.path.join(sys.prefix, "Library", "bin", "mkl_rt*.dll")), key=len)
    if found:
        os.environ["PYPARDISO_MKL_RT"] = found[0]


#: PARDISO controls (0-based ``iparm`` indices, MKL documentation): user values (0),
#: METIS nested-dissection ordering (1), iterative refinement only after perturbed
#: pivots (7), pivot perturbation 1e-8 (9), 1x1 and 2x2 Bunch-Kaufman pivoting (20).
#: MKL's all-defaults mode (iparm[0] = 0) ran two refinement steps on every solve of
#: this problem although no pivot was perturbed: each a solve and a product with K,
#: which doubled the solve phase for no change in the residual (5e-8 either way).
PARDISO_IPARM = {0: 1, 1: 2, 7: 0, 9: 8, 20: 1}


class PardisoSolver:
    """Intel MKL PARDISO (symmetric indefinite, upper triangle) via pypardiso.

    Parameters
    ----------
    mkl_defaults : bool
        Leave ``iparm`` at MKL's defaults instead of :data:`PARDISO_IPARM` (the
        benchmark's baseline).
    """

    name = "pardiso"

    def __init__(self, mkl_defaults: bool = False) -> None:
        _point_pypardiso_at_mkl()
        import pypardiso

        self._solver = pypardiso.PyPardisoSolver(mtype=-2)
        if not mkl_defaults:
            for index, value in PARDISO_IPARM.items():
                self._solver.iparm[index] = value
        self._pattern: tuple[NDArray[np.int32], NDArray[np.int32]] | None = None
        self._upper: sp.csr_matrix | None = None
        self._upper_index: NDArray[np.intp] | None = None
        self._factorised = False
        self.negative_eigenvalues: int | None = None
        #: METIS ordering of the last full analysis and the nnz it was computed for.
        self._ordering: tuple[NDArray[np.int32], int] | None = None

    def _same_pattern(self, K: sp.csr_matrix) -> bool:
        if self._pattern is None:
            return False
        indptr, indices = self._pattern
        return (
            indptr.shape == K.indptr.shape
            and indices.shape == K.indices.shape
            and np.array_equal(indptr, K.indptr)
            and np.array_equal(indices, K.indices)
        )

    def _analyse(self, upper: sp.csr_matrix) -> None:
        """Symbolic analysis; METIS is rerun only when the pattern has grown by 5 %.

        The contact couplings extend the pattern a few entries at a time (15 times
        in a default solve). METIS took 43 ms of each such analysis against 16 ms
        with the previous ordering given back (``iparm[4] = 1``), whose fill-in is
        the same to within the few new entries.
        """
        solver = self._solver
        n = upper.shape[0]
        reuse = (
            self._ordering is not None
            and len(self._ordering[0]) == n
            and upper.nnz <= 1.05 * self._ordering[1]
        )
        solver.free_memory(everything=True)
        if reuse:
            assert self._ordering is not None
            solver.perm = self._ordering[0].copy()
            solver.iparm[4] = 1
        else:
            solver.perm = np.zeros(n, dtype=np.int32)
            solver.iparm[4] = 2  # PARDISO returns its METIS ordering in perm
        solver.set_phase(11)
        solver._check_A(upper)
        solver._call_pardiso(upper, np.zeros((n, 1)))
        if not reuse:
            self._ordering = (solver.perm.copy(), upper.nnz)

    def solve(self, K: sp.csr_matrix, b: Array) -> Array:
        """Factorise K and solve; the symbolic analysis is reused while the pattern holds."""
        self._factorised = False
        if not self._same_pattern(K):
            K.sort_indices()
            n = K.shape[0]
            rows = np.repeat(np.arange(n), np.diff(K.indptr))
            upper = K.indices >= rows
            self._upper_index = np.flatnonzero(upper)
            # The upper triangle's CSR straight from the sorted full pattern (what
            # sp.triu computes, without its COO round trip: 13 ms per pattern change on
            # the seed-sized mesh).
            indptr = np.zeros(n + 1, dtype=np.int32)
            np.cumsum(np.bincount(rows[upper], minlength=n), out=indptr[1:])
            self._upper = sp.csr_matrix(
                (K.data[self._upper_index], K.indices[self._upper_index], indptr), shape=K.shape
            )
            self._pattern = (K.indptr.copy(), K.indices.copy())
            self._analyse(self._upper)
        assert self._upper is not None and self._upper_index is not None
        # An integer gather: faster than a boolean mask over all nnz.
        np.take(K.data, self._upper_index, out=self._upper.data)
        self._solver.set_phase(23)
        x = self._call(b)
        self._factorised = True
        # iparm[22] (0-based): the number of negative eigenvalues, read off the
        # Bunch-Kaufman LDL^T factorisation (mtype -2).
        self.negative_eigenvalues = int(self._solver.iparm[22])
        return x

    def _call(self, b: Array) -> Array:
        """Run the phase set on the solver for one right-hand side."""
        assert self._upper is not None
        rhs = np.asfortranarray(np.asarray(b, dtype=float).reshape(-1, 1))
        return np.asarray(self._solver._call_pardiso(self._upper, rhs)).ravel()

    def solve_again(self, b: Array) -> Array | None:
        """Forward/back substitution with the last factorisation (phase 33)."""
        if not self._factorised or self._upper is None:
            return None
        self._solver.set_phase(33)
        return self._call(b)


def make_linear_solver(name: str = "auto") -> LinearSolver:
    """Return a solver: ``'superlu'``, ``'pardiso'`` or ``'auto'`` (pardiso if installed)."""
    if name == "superlu":
        return SuperLUSolver()
    if name in ("pardiso", "auto"):
        try:
            return PardisoSolver()
        except ImportError:
            if name == "pardiso":
                raise
    return SuperLUSolver()
