"""A sparse tangent plus a dense low-rank update, solved by Sherman-Morrison-Woodbury.

A global energy term (the volume penalty) has a Hessian that couples every one of
its DOFs: ``c g g^T``. Put into the sparse matrix, it would make a dense block of
the boundary DOFs (fill-in for the factorisation, a pattern the assembler never
planned). Instead the tangent is kept as ``M = A + U C U^T`` (A sparse, U dense
n x k, C = diag(c), c >= 0) and

    M^-1 b = y - Z (I + C U^T Z)^-1 C U^T y,   y = A^-1 b,  Z = A^-1 U

(Sherman-Morrison-Woodbury, in the form that needs no C^-1): one factorisation of
A, one back-substitution per column of U for Z (cached with the factorisation and
reused by :meth:`LowRankSolver.solve_again`), and a k x k solve.

Inertia. With S = C^-1 + U^T A^-1 U (k x k, symmetric), Haynsworth's inertia
additivity applied to the bordered matrix [[A, U], [U^T, -C^-1]] through both of
its Schur complements gives In(A) + In(-S) = In(M) + In(-C^-1), hence

    neg(M) = neg(A) - #{eigenvalues of S <= 0}.

So the solver reports the exact number of negative eigenvalues of the *whole*
tangent M from the sparse factorisation's count and k eigenvalues of S, and
Newton's indefiniteness test (:func:`confiner.solver._newton._indefinite`) sees
the same matrix it steps with. (U C U^T is PSD, so neg(M) <= neg(A): the
penalty can only remove negative directions, at most k of them.)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from confiner.solver._linear import LinearSolver

Array = NDArray[np.float64]


@dataclass(frozen=True)
class LowRankTangent:
    """M = sparse + factors diag(weights) factors^T, never formed.

    Parameters
    ----------
    sparse : scipy.sparse.csr_matrix, shape (n, n)
        The sparse part (elements, contact, local blocks of the global terms).
    factors : ndarray, shape (n, k)
        Dense columns U.
    weights : ndarray, shape (k,)
        C's diagonal, each >= 0.
    """

    sparse: sp.csr_matrix
    factors: Array
    weights: Array

    def __post_init__(self) -> None:
        n = self.sparse.shape[0]
        if self.factors.ndim != 2 or self.factors.shape[0] != n:
            raise ValueError(f"factors must have shape ({n}, k), got {self.factors.shape}")
        if self.weights.shape != (self.factors.shape[1],):
            raise ValueError(
                f"weights must have shape ({self.factors.shape[1]},), got {self.weights.shape}"
            )
        if np.any(self.weights < 0.0):
            raise ValueError(f"the low-rank weights must be >= 0 (PSD), got {self.weights}")

    @property
    def shape(self) -> tuple[int, int]:
        """(n, n)."""
        n = int(self.sparse.shape[0])
        return n, n

    def diagonal(self) -> Array:
        """The diagonal of M (the low-rank part included)."""
        return np.asarray(self.sparse.diagonal()) + (self.factors**2) @ self.weights

    def __matmul__(self, x: Array) -> Array:
        """M x for a vector (n,) or a block of vectors (n, j)."""
        low = self.factors.T @ x
        w = self.weights if np.ndim(x) == 1 else self.weights[:, None]
        return np.asarray(self.sparse @ x) + self.factors @ (w * low)

    def toarray(self) -> Array:
        """M as a dense array (small problems and tests only)."""
        dense = self.sparse.toarray()
        return dense + (self.factors * self.weights) @ self.factors.T


Tangent: TypeAlias = sp.csr_matrix | LowRankTangent


def shift_diagonal(K: Tangent, shift: Array) -> Tangent:
    """K + diag(shift), the shift added to the sparse part (a Levenberg-Marquardt step)."""
    if isinstance(K, LowRankTangent):
        return LowRankTangent((K.sparse + sp.diags(shift)).tocsr(), K.factors, K.weights)
    return (K + sp.diags(shift)).tocsr()


class LowRankSolver:
    """A :class:`~confiner.solver.LinearSolver` for sparse and :class:`LowRankTangent` matrices.

    A plain sparse matrix goes straight to the inner solver (same numbers, same
    cost). A low-rank tangent is solved by Sherman-Morrison-Woodbury on the inner
    solver's factorisation of its sparse part (module notes); the factorisation,
    A^-1 U and the small k x k matrix are kept for :meth:`solve_again`.

    Parameters
    ----------
    inner : LinearSolver
        Factorises the sparse part (PARDISO or SuperLU).
    """

    def __init__(self, inner: LinearSolver) -> None:
        self.inner = inner
        self.name = inner.name
        self.negative_eigenvalues: int | None = None
        #: (U, c, Z = A^-1 U, I + C U^T Z) of the last low-rank factorisation.
        self._update: tuple[Array, Array, Array, Array] | None = None

    def solve(self, K: Tangent, b: Array) -> Array:
        """Factorise K (its sparse part) and solve K x = b."""
        self._update = None
        if not isinstance(K, LowRankTangent):
            x = self.inner.solve(K, b)
            self.negative_eigenvalues = self.inner.negative_eigenvalues
            return x
        active = K.weights > 0.0
        U = np.ascontiguousarray(K.factors[:, active])
        c = K.weights[active]
        y = self.inner.solve(K.sparse, b)
        negative = self.inner.negative_eigenvalues
        Z = np.empty_like(U)
        for j in range(U.shape[1]):
            z = self.inner.solve_again(U[:, j])
            if z is None:
                raise RuntimeError(f"{self.inner.name} kept no factorisation for A^-1 U")
            Z[:, j] = z
        UtZ = U.T @ Z
        UtZ = 0.5 * (UtZ + UtZ.T)  # symmetric up to round-off (A is)
        small = np.eye(len(c)) + c[:, None] * UtZ
        if negative is not None and len(c):
            s_eigs = np.linalg.eigvalsh(np.diag(1.0 / c) + UtZ)
            negative -= int(np.count_nonzero(s_eigs <= 0.0))
        self.negative_eigenvalues = negative
        self._update = (U, c, Z, small)
        return self._apply(y)

    def _apply(self, y: Array) -> Array:
        """y - Z (I + C U^T Z)^-1 C U^T y (y = A^-1 b)."""
        if self._update is None:
            return y
        U, c, Z, small = self._update
        if len(c) == 0:
            return y
        try:
            coefficients = np.linalg.solve(small, c * (U.T @ y))
        except np.linalg.LinAlgError as exc:
            raise RuntimeError(f"the low-rank update made the tangent singular: {exc}") from exc
        return y - Z @ coefficients

    def solve_again(self, b: Array) -> Array | None:
        """Solve with the last factorisation and its low-rank update (None if there is none)."""
        y = self.inner.solve_again(b)
        return None if y is None else self._apply(y)
