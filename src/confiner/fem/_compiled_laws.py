"""Compiled element kernels for the Mooney-Rivlin and Ogden laws (numba, optional).

Unlike :class:`~confiner.fem._compiled.CompiledNeoHooke`, whose tangent is
contracted with the shape-function gradients in closed form, these kernels
evaluate the law at each Gauss point as the numpy routines of
:class:`~confiner.materials.MooneyRivlin` and :class:`~confiner.materials.Ogden`
do (the same formulas, on one 3x3 F), keep the tangent's active components
A_cd (4 in plane strain, 5 in axisymmetry) and form K_e = sum_q w_q B_q^T A_q B_q.
The convexified tangent projects each A_q onto the PSD cone by its eigenvalues,
as the numpy path does. The unit tests check both paths against each other.

A law is a kind code and a flat parameter array:

- ``MOONEY_RIVLIN``: ``(c10, c01, lmbda)``;
- ``OGDEN``: ``(lmbda, mu_1 .. mu_N, alpha_1 .. alpha_N)``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from confiner._jit import jit, jit_parallel, prange
from confiner.fem._compiled import CompiledBody, _state

Array = NDArray[np.float64]

MOONEY_RIVLIN = 1
OGDEN = 2

#: (i, J) of the active components F00, F01, F10, F11, F22 (axisymmetric: all 5).
_ROWS = (0, 0, 1, 1, 2)
_COLS = (0, 1, 0, 1, 2)


@jit
def _fill(F00, F01, F10, F11, F22, F, Fi):
    """F (3x3) from its active components, and F^-1 (block diagonal); returns J."""
    F[0, 0] = F00
    F[0, 1] = F01
    F[1, 0] = F10
    F[1, 1] = F11
    F[2, 2] = F22
    J2 = F00 * F11 - F01 * F10
    Fi[0, 0] = F11 / J2
    Fi[0, 1] = -F01 / J2
    Fi[1, 0] = -F10 / J2
    Fi[1, 1] = F00 / J2
    Fi[2, 2] = 1.0 / F22
    return J2 * F22


@jit
def _gram(F, C, B):
    """C = F^T F and B = F F^T (loops: no BLAS call on tiny, strided arrays)."""
    for a in range(3):
        for b in range(3):
            vc = 0.0
            vb = 0.0
            for k in range(3):
                vc += F[k, a] * F[k, b]
                vb += F[a, k] * F[b, k]
            C[a, b] = vc
            B[a, b] = vb


@jit
def _ogden_parts(params, F, S, D, n, f):
    """Eigen-decomposition of C = F^T F, S = s(C), the divided differences D and
    f_a = F n_a (columns), as :class:`~confiner.materials.Ogden` computes them."""
    n_terms = (len(params) - 1) // 2
    C = np.zeros((3, 3))
    B = np.zeros((3, 3))
    _gram(F, C, B)
    c, vec = np.linalg.eigh(C)
    for a in range(3):
        for b in range(3):
            n[a, b] = vec[a, b]
    s = np.zeros(3)
    for a in range(3):
        for p in range(n_terms):
            s[a] += params[1 + p] * c[a] ** (0.5 * params[1 + n_terms + p] - 1.0)
    for a in range(3):
        for b in range(3):
            v = 0.0
            for k in range(3):
                v += n[a, k] * s[k] * n[b, k]
            S[a, b] = v
            t = math.log(c[a] / c[b])
            d = 0.0
            for p in range(n_terms):
                beta = 0.5 * params[1 + n_terms + p] - 1.0
                ratio = beta if t == 0.0 else math.expm1(beta * t) / math.expm1(t)
                d += params[1 + p] * c[b] ** (beta - 1.0) * ratio
            D[a, b] = d
    for i in range(3):
        for a in range(3):
            v = 0.0
            for k in range(3):
                v += F[i, k] * n[k, a]
            f[i, a] = v
    return c


@jit
def _point_energy(kind, params, F00, F01, F10, F11, F22):
    """Strain-energy density at one point; +inf where J <= 0."""
    J = (F00 * F11 - F01 * F10) * F22
    if not J > 0.0:
        return math.inf
    log_j = math.log(J)
    if kind == MOONEY_RIVLIN:
        c10 = params[0]
        c01 = params[1]
        m = 2.0 * (c10 + 2.0 * c01)
        # C = F^T F (block diagonal)
        C00 = F00 * F00 + F10 * F10
        C01 = F00 * F01 + F10 * F11
        C11 = F01 * F01 + F11 * F11
        C22 = F22 * F22
        i1 = C00 + C11 + C22
        i2 = 0.5 * (i1 * i1 - (C00 * C00 + 2.0 * C01 * C01 + C11 * C11 + C22 * C22))
        return c10 * (i1 - 3.0) + c01 * (i2 - 3.0) - m * log_j + 0.5 * params[2] * log_j**2
    n_terms = (len(params) - 1) // 2
    F = np.zeros((3, 3))
    F[0, 0] = F00
    F[0, 1] = F01
    F[1, 0] = F10
    F[1, 1] = F11
    F[2, 2] = F22
    C = np.zeros((3, 3))
    B = np.zeros((3, 3))
    _gram(F, C, B)
    c = np.linalg.eigvalsh(C)
    psi = 0.0
    m = 0.0
    for p in range(n_terms):
        mu = params[1 + p]
        alpha = params[1 + n_terms + p]
        m += mu
        psi += mu / alpha * (c[0] ** (0.5 * alpha) + c[1] ** (0.5 * alpha)
                             + c[2] ** (0.5 * alpha) - 3.0)  # fmt: skip
    return psi - m * log_j + 0.5 * params[0] * log_j**2


@jit
def _point_stress_tangent(kind, params, F, Fi, J, n_comp, want_tangent, P, A, S, D, n, f):
    """First Piola-Kirchhoff stress P (3x3) and, with ``want_tangent``, the tangent's
    active components A (n_comp x n_comp) at one point."""
    log_j = math.log(J)
    if kind == MOONEY_RIVLIN:
        c10 = params[0]
        c01 = params[1]
        lmbda = params[2]
        m = 2.0 * (c10 + 2.0 * c01)
        C = np.zeros((3, 3))
        B = np.zeros((3, 3))
        _gram(F, C, B)
        i1 = C[0, 0] + C[1, 1] + C[2, 2]
        for i in range(3):
            for jj in range(3):
                fc = F[i, 0] * C[0, jj] + F[i, 1] * C[1, jj] + F[i, 2] * C[2, jj]
                P[i, jj] = (2.0 * c10 * F[i, jj] + 2.0 * c01 * (i1 * F[i, jj] - fc)
                            + (lmbda * log_j - m) * Fi[jj, i])  # fmt: skip
        if want_tangent:
            for p in range(n_comp):
                i = _ROWS[p]
                jj = _COLS[p]
                for q in range(n_comp):
                    k = _ROWS[q]
                    ll = _COLS[q]
                    eye = 1.0 if (i == k and jj == ll) else 0.0
                    dik = 1.0 if i == k else 0.0
                    djl = 1.0 if jj == ll else 0.0
                    value = 2.0 * c10 * eye + 2.0 * c01 * (
                        2.0 * F[i, jj] * F[k, ll] + i1 * eye - dik * C[ll, jj]
                        - F[i, ll] * F[k, jj] - B[i, k] * djl
                    )  # fmt: skip
                    value += (m - lmbda * log_j) * Fi[ll, i] * Fi[jj, k]
                    value += lmbda * Fi[jj, i] * Fi[ll, k]
                    A[p, q] = value
        return
    n_terms = (len(params) - 1) // 2
    lmbda = params[0]
    m = 0.0
    for p in range(n_terms):
        m += params[1 + p]
    _ogden_parts(params, F, S, D, n, f)
    for i in range(3):
        for jj in range(3):
            fs = F[i, 0] * S[0, jj] + F[i, 1] * S[1, jj] + F[i, 2] * S[2, jj]
            P[i, jj] = fs + (lmbda * log_j - m) * Fi[jj, i]
    if want_tangent:
        for p in range(n_comp):
            i = _ROWS[p]
            jj = _COLS[p]
            for q in range(n_comp):
                k = _ROWS[q]
                ll = _COLS[q]
                value = S[ll, jj] if i == k else 0.0
                for a in range(3):
                    for b in range(3):
                        value += D[a, b] * f[i, a] * n[jj, b] * (n[ll, a] * f[k, b]
                                                                 + f[k, a] * n[ll, b])  # fmt: skip
                value += (m - lmbda * log_j) * Fi[ll, i] * Fi[jj, k]
                value += lmbda * Fi[jj, i] * Fi[ll, k]
                A[p, q] = value


@jit
def _energy(u, dofs, dNdX, hoop, dV, axisymmetric, kind, params, start, stop):
    total = 0.0
    for e in range(start, stop):
        for q in range(dNdX.shape[1]):
            F00, F01, F10, F11, F22 = _state(u, dofs, dNdX, hoop, e, q, axisymmetric)
            psi = _point_energy(kind, params, F00, F01, F10, F11, F22)
            if psi == math.inf:
                return math.inf
            total += psi * dV[e, q]
    return total


@jit
def _forces(u, dofs, dNdX, hoop, dV, axisymmetric, kind, params, start, stop, out):
    n_nodes = dNdX.shape[2]
    F = np.zeros((3, 3))
    Fi = np.zeros((3, 3))
    P = np.zeros((3, 3))
    A = np.zeros((5, 5))
    S = np.zeros((3, 3))
    D = np.zeros((3, 3))
    n = np.zeros((3, 3))
    f = np.zeros((3, 3))
    for e in range(start, stop):
        for i in range(2 * n_nodes):
            out[e, i] = 0.0
        for q in range(dNdX.shape[1]):
            F00, F01, F10, F11, F22 = _state(u, dofs, dNdX, hoop, e, q, axisymmetric)
            J = _fill(F00, F01, F10, F11, F22, F, Fi)
            _point_stress_tangent(kind, params, F, Fi, J, 5, False, P, A, S, D, n, f)
            w = dV[e, q]
            for a in range(n_nodes):
                gr = dNdX[e, q, a, 0]
                gz = dNdX[e, q, a, 1]
                fr = P[0, 0] * gr + P[0, 1] * gz
                if axisymmetric:
                    fr += P[2, 2] * hoop[e, q, a]
                out[e, 2 * a] += w * fr
                out[e, 2 * a + 1] += w * (P[1, 0] * gr + P[1, 1] * gz)


@jit
def _stiffness(u, dofs, dNdX, hoop, dV, axisymmetric, kind, params, convex, start, stop, out):
    """Element tangents K_e = sum_q w_q B_q^T A_q B_q; with ``convex``, each A_q
    projected onto the PSD cone (negative eigenvalues set to zero)."""
    n_nodes = dNdX.shape[2]
    n = 2 * n_nodes
    n_comp = 5 if axisymmetric else 4
    F = np.zeros((3, 3))
    Fi = np.zeros((3, 3))
    P = np.zeros((3, 3))
    A = np.zeros((n_comp, n_comp))
    S = np.zeros((3, 3))
    D = np.zeros((3, 3))
    vec = np.zeros((3, 3))
    f = np.zeros((3, 3))
    Bq = np.zeros((n_comp, n))
    AB = np.zeros((n_comp, n))
    for e in range(start, stop):
        for i in range(n):
            for k in range(n):
                out[e, i, k] = 0.0
        for q in range(dNdX.shape[1]):
            F00, F01, F10, F11, F22 = _state(u, dofs, dNdX, hoop, e, q, axisymmetric)
            J = _fill(F00, F01, F10, F11, F22, F, Fi)
            _point_stress_tangent(kind, params, F, Fi, J, n_comp, True, P, A, S, D, vec, f)
            if convex:
                sym = np.empty((n_comp, n_comp))
                for p in range(n_comp):
                    for r in range(n_comp):
                        sym[p, r] = 0.5 * (A[p, r] + A[r, p])
                w_eig, V = np.linalg.eigh(sym)
                for p in range(n_comp):
                    for r in range(n_comp):
                        v = 0.0
                        for s in range(n_comp):
                            v += V[p, s] * max(w_eig[s], 0.0) * V[r, s]
                        A[p, r] = v
            for a in range(n_nodes):
                gr = dNdX[e, q, a, 0]
                gz = dNdX[e, q, a, 1]
                Bq[0, 2 * a] = gr
                Bq[1, 2 * a] = gz
                Bq[2, 2 * a + 1] = gr
                Bq[3, 2 * a + 1] = gz
                if axisymmetric:
                    Bq[4, 2 * a] = hoop[e, q, a]
            w = dV[e, q]
            for p in range(n_comp):
                for j in range(n):
                    v = 0.0
                    for r in range(n_comp):
                        v += A[p, r] * Bq[r, j]
                    AB[p, j] = w * v
            for i in range(n):
                for j in range(i, n):
                    v = 0.0
                    for p in range(n_comp):
                        v += Bq[p, i] * AB[p, j]
                    out[e, i, j] += v
        for i in range(n):  # the lower triangle from the upper one
            for k in range(i + 1, n):
                out[e, k, i] = out[e, i, k]


@jit_parallel
def _energy_chunks_parallel(u, dofs, dNdX, hoop, dV, axisymmetric, kind, params, bounds, out):
    for c in prange(len(bounds) - 1):
        out[c] = _energy(u, dofs, dNdX, hoop, dV, axisymmetric, kind, params, bounds[c],
                         bounds[c + 1])  # fmt: skip


@jit_parallel
def _forces_chunks_parallel(u, dofs, dNdX, hoop, dV, axisymmetric, kind, params, bounds, out):
    for c in prange(len(bounds) - 1):
        _forces(u, dofs, dNdX, hoop, dV, axisymmetric, kind, params, bounds[c], bounds[c + 1],
                out)  # fmt: skip


@jit_parallel
def _stiffness_chunks_parallel(u, dofs, dNdX, hoop, dV, axisymmetric, kind, params, convex,
                               bounds, out):  # fmt: skip
    for c in prange(len(bounds) - 1):
        _stiffness(u, dofs, dNdX, hoop, dV, axisymmetric, kind, params, convex, bounds[c],
                   bounds[c + 1], out)  # fmt: skip


class CompiledPointwiseLaw(CompiledBody):
    """The compiled body of a Mooney-Rivlin or Ogden law (law evaluated per point).

    Parameters are those of :class:`~confiner.fem._compiled.CompiledBody` with
    ``law_args`` = (kind, params), see the module docstring.
    """

    _kernels = (
        _energy_chunks_parallel,
        _energy,
        _forces_chunks_parallel,
        _forces,
        _stiffness_chunks_parallel,
        _stiffness,
    )


def mooney_rivlin_body(
    dofs: NDArray[np.int64],
    dNdX: Array,
    hoop: Array,
    dV: Array,
    axisymmetric: bool,
    c10: float,
    c01: float,
    lmbda: float,
    *,
    samples: tuple[Array, Array, Array, Array, Array, NDArray[np.bool_], Array],
) -> CompiledPointwiseLaw:
    """Compiled kernels of a :class:`~confiner.materials.MooneyRivlin` body."""
    params = np.array([c10, c01, lmbda], dtype=float)
    return CompiledPointwiseLaw(dofs, dNdX, hoop, dV, axisymmetric, (MOONEY_RIVLIN, params),
                                samples)  # fmt: skip


def ogden_body(
    dofs: NDArray[np.int64],
    dNdX: Array,
    hoop: Array,
    dV: Array,
    axisymmetric: bool,
    lmbda: float,
    *terms: float,
    samples: tuple[Array, Array, Array, Array, Array, NDArray[np.bool_], Array],
) -> CompiledPointwiseLaw:
    """Compiled kernels of an :class:`~confiner.materials.Ogden` body; ``terms`` =
    (mu_1 .. mu_N, alpha_1 .. alpha_N)."""
    params = np.array([lmbda, *terms], dtype=float)
    return CompiledPointwiseLaw(dofs, dNdX, hoop, dV, axisymmetric, (OGDEN, params), samples)
