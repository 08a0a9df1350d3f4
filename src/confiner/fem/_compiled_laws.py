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
def _block_eigen(F00, F01, F10, F11, F22, c, n):
    """Eigenpairs of C = F^T F for the block-diagonal F of these kinematics, closed form.

    The in-plane 2x2 block: c_big = mean + sqrt(half_diff^2 + C01^2), c_small from
    the determinant (J2^2, no cancellation), the axis at theta = atan2(2 C01, C00 -
    C11) / 2 (any axis when the two are equal); the third pair is (F22^2, e_3).
    """
    C00 = F00 * F00 + F10 * F10
    C01 = F00 * F01 + F10 * F11
    C11 = F01 * F01 + F11 * F11
    J2 = F00 * F11 - F01 * F10
    half = 0.5 * (C00 - C11)
    big = 0.5 * (C00 + C11) + math.sqrt(half * half + C01 * C01)
    c[0] = big
    c[1] = J2 * J2 / big
    c[2] = F22 * F22
    theta = 0.5 * math.atan2(2.0 * C01, C00 - C11)
    cs = math.cos(theta)
    sn = math.sin(theta)
    n[0, 0] = cs
    n[1, 0] = sn
    n[0, 1] = -sn
    n[1, 1] = cs
    n[2, 2] = 1.0
    n[0, 2] = 0.0
    n[1, 2] = 0.0
    n[2, 0] = 0.0
    n[2, 1] = 0.0


@jit
def _ogden_parts(params, F, c, S, D, n, f, want_tangent):
    """Eigenpairs (c_a, n_a) of C, S = s(C), the divided differences D and f_a = F n_a
    (columns), as :class:`~confiner.materials.Ogden` computes them (D and f only with
    ``want_tangent``)."""
    n_terms = (len(params) - 1) // 2
    _block_eigen(F[0, 0], F[0, 1], F[1, 0], F[1, 1], F[2, 2], c, n)
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    for p in range(n_terms):
        mu = params[1 + p]
        e = 0.5 * params[1 + n_terms + p] - 1.0
        s0 += mu * c[0] ** e
        s1 += mu * c[1] ** e
        s2 += mu * c[2] ** e
    for a in range(3):
        for b in range(3):
            S[a, b] = n[a, 0] * s0 * n[b, 0] + n[a, 1] * s1 * n[b, 1] + n[a, 2] * s2 * n[b, 2]
            if not want_tangent:
                continue
            t = math.log(c[a] / c[b])
            d = 0.0
            for p in range(n_terms):
                beta = 0.5 * params[1 + n_terms + p] - 1.0
                ratio = beta if t == 0.0 else math.expm1(beta * t) / math.expm1(t)
                d += params[1 + p] * c[b] ** (beta - 1.0) * ratio
            D[a, b] = d
    if want_tangent:
        for i in range(3):
            for a in range(3):
                f[i, a] = F[i, 0] * n[0, a] + F[i, 1] * n[1, a] + F[i, 2] * n[2, a]


@jit
def _project_psd(A, m, W, V):
    """A (m x m, m <= 5) -> its nearest PSD matrix (negative eigenvalues set to zero).

    A Cholesky test first (a positive-definite A is kept); otherwise cyclic Jacobi
    rotations to round-off (allocation-free; the numpy path's LAPACK eigh gives the
    same projection to round-off).
    """
    for p in range(m):
        for r in range(m):
            W[p, r] = 0.5 * (A[p, r] + A[r, p])
    # Cholesky on V's storage: all pivots > 0 <=> positive definite.
    definite = True
    for j in range(m):
        d = W[j, j]
        for k in range(j):
            d -= V[j, k] * V[j, k]
        if not d > 0.0:
            definite = False
            break
        V[j, j] = math.sqrt(d)
        for i in range(j + 1, m):
            v = W[i, j]
            for k in range(j):
                v -= V[i, k] * V[j, k]
            V[i, j] = v / V[j, j]
    if definite:
        for p in range(m):
            for r in range(m):
                A[p, r] = W[p, r]
        return
    for p in range(m):
        for r in range(m):
            V[p, r] = 1.0 if p == r else 0.0
    for _ in range(60):
        off = 0.0
        total = 0.0
        for p in range(m):
            total += W[p, p] * W[p, p]
            for r in range(p + 1, m):
                off += W[p, r] * W[p, r]
        if off <= 1e-32 * (total + 2.0 * off):
            break
        for p in range(m - 1):
            for r in range(p + 1, m):
                apr = W[p, r]
                if apr == 0.0:
                    continue
                theta = (W[r, r] - W[p, p]) / (2.0 * apr)
                t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
                if theta < 0.0:
                    t = -t
                cs = 1.0 / math.sqrt(t * t + 1.0)
                sn = t * cs
                for k in range(m):
                    wkp = W[k, p]
                    wkr = W[k, r]
                    W[k, p] = cs * wkp - sn * wkr
                    W[k, r] = sn * wkp + cs * wkr
                for k in range(m):
                    wpk = W[p, k]
                    wrk = W[r, k]
                    W[p, k] = cs * wpk - sn * wrk
                    W[r, k] = sn * wpk + cs * wrk
                for k in range(m):
                    vkp = V[k, p]
                    vkr = V[k, r]
                    V[k, p] = cs * vkp - sn * vkr
                    V[k, r] = sn * vkp + cs * vkr
    for p in range(m):
        for r in range(m):
            v = 0.0
            for k in range(m):
                lam = W[k, k]
                if lam > 0.0:
                    v += V[p, k] * lam * V[r, k]
            A[p, r] = v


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
    C00 = F00 * F00 + F10 * F10
    C01 = F00 * F01 + F10 * F11
    C11 = F01 * F01 + F11 * F11
    half = 0.5 * (C00 - C11)
    big = 0.5 * (C00 + C11) + math.sqrt(half * half + C01 * C01)
    J2 = F00 * F11 - F01 * F10
    c = (big, J2 * J2 / big, F22 * F22)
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
def _point_stress_tangent(kind, params, F, Fi, J, n_comp, want_tangent, P, A, S, D, n, f, C,
                          B, c):  # fmt: skip
    """First Piola-Kirchhoff stress P (3x3) and, with ``want_tangent``, the tangent's
    active components A (n_comp x n_comp) at one point."""
    log_j = math.log(J)
    if kind == MOONEY_RIVLIN:
        c10 = params[0]
        c01 = params[1]
        lmbda = params[2]
        m = 2.0 * (c10 + 2.0 * c01)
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
    _ogden_parts(params, F, c, S, D, n, f, want_tangent)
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
    C = np.zeros((3, 3))
    B = np.zeros((3, 3))
    c = np.zeros(3)
    for e in range(start, stop):
        for i in range(2 * n_nodes):
            out[e, i] = 0.0
        for q in range(dNdX.shape[1]):
            F00, F01, F10, F11, F22 = _state(u, dofs, dNdX, hoop, e, q, axisymmetric)
            J = _fill(F00, F01, F10, F11, F22, F, Fi)
            _point_stress_tangent(kind, params, F, Fi, J, 5, False, P, A, S, D, n, f, C, B, c)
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
    C = np.zeros((3, 3))
    B = np.zeros((3, 3))
    c = np.zeros(3)
    W = np.zeros((n_comp, n_comp))
    V = np.zeros((n_comp, n_comp))
    AB = np.zeros((n_comp, n))
    for e in range(start, stop):
        for i in range(n):
            for k in range(n):
                out[e, i, k] = 0.0
        for q in range(dNdX.shape[1]):
            F00, F01, F10, F11, F22 = _state(u, dofs, dNdX, hoop, e, q, axisymmetric)
            J = _fill(F00, F01, F10, F11, F22, F, Fi)
            _point_stress_tangent(kind, params, F, Fi, J, n_comp, True, P, A, S, D, vec, f, C,
                                  B, c)  # fmt: skip
            if convex:
                _project_psd(A, n_comp, W, V)
            w = dV[e, q]
            # B's column of DOF (a, r) has gr, gz, N_a/R at components 0, 1, 4; that of
            # (a, z) has gr, gz at components 2, 3.
            for a in range(n_nodes):
                gr = dNdX[e, q, a, 0]
                gz = dNdX[e, q, a, 1]
                h = hoop[e, q, a] if axisymmetric else 0.0
                for p in range(n_comp):
                    v = A[p, 0] * gr + A[p, 1] * gz
                    if axisymmetric:
                        v += A[p, 4] * h
                    AB[p, 2 * a] = w * v
                    AB[p, 2 * a + 1] = w * (A[p, 2] * gr + A[p, 3] * gz)
            for a in range(n_nodes):
                gr = dNdX[e, q, a, 0]
                gz = dNdX[e, q, a, 1]
                h = hoop[e, q, a] if axisymmetric else 0.0
                i = 2 * a
                for j in range(i, n):
                    v = gr * AB[0, j] + gz * AB[1, j]
                    if axisymmetric:
                        v += h * AB[4, j]
                    out[e, i, j] += v
                for j in range(i + 1, n):
                    out[e, i + 1, j] += gr * AB[2, j] + gz * AB[3, j]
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
