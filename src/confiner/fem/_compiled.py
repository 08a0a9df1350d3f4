"""Compiled element kernels for the neo-Hooke law of seed eq. (5) (numba, optional).

The numpy element routines of :class:`~confiner.fem.SolidBody` build the full
3x3 deformation gradient, its inverse, the 9x9 material tangent and the dense
products B^T A B for every Gauss point: ~10 numpy passes over arrays of 10^5
entries per call, about half of a Newton iteration on the default mesh. These
kernels do the same integrals in one compiled loop per element, with the
neo-Hooke tangent contracted in closed form (no A, no B):

    K_ab,ik = dV [ mu (delta_ik dN_a . dN_b + delta_i0 delta_k0 H_a H_b)
                 + c (g_a,k g_b,i + delta_i0 delta_k0 h_a h_b)
                 + lambda (g_a,i + delta_i0 h_a)(g_b,k + delta_k0 h_b) ],

with dN_a the reference gradient of shape function a, g_a = F^-T dN_a its
spatial gradient, H_a = N_a / R and h_a = N_a / r the hoop terms (axisymmetric
only) and c = mu - lambda ln J. This is the tangent A_iJkL = mu d_ik d_JL +
c F^-1_Li F^-1_Jk + lambda F^-1_Ji F^-1_Lk of :class:`~confiner.materials.NeoHooke`
contracted with the element's virtual displacement gradients.

The kernels are optional (see :mod:`confiner._jit`): without numba the bodies
use their numpy routines; the unit tests check both paths against each other.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from confiner._jit import (
    compiled_kernels_available,
    jit,
    jit_parallel,
    kernel_threads,
    parallel_lock,
    prange,
)

__all__ = [
    "CompiledBody",
    "CompiledNeoHooke",
    "compiled_kernels_available",
    "scatter_add",
]

Array = NDArray[np.float64]

#: Bodies with at least this many elements run their element loops on numba's threads
#: (``CONFINER_KERNEL_THREADS``, default all of numba's). On 2 cores, alone: tangents
#: 1.7x faster for the default mesh's gel (652 elements), 1.7x for the seed-sized
#: one's (3320); none for the default cell (126). In whole solves, between PARDISO's
#: threaded factorisations: default 2.00 -> 1.84 s, seed-sized 12.4 -> 10.9 s
#: (benchmarks/run.py has the serial baseline).
PARALLEL_MIN_ELEMENTS = 500
#: Element ranges of a body above that size (a few per thread for load balance).
CHUNKS = 16


@jit
def _state(u, dofs, dNdX, hoop, e, q, axisymmetric):
    """(F00, F01, F10, F11, F22) at Gauss point q of element e."""
    F00 = 1.0
    F01 = 0.0
    F10 = 0.0
    F11 = 1.0
    F22 = 1.0
    for a in range(dNdX.shape[2]):
        ur = u[dofs[e, 2 * a]]
        uz = u[dofs[e, 2 * a + 1]]
        gr = dNdX[e, q, a, 0]
        gz = dNdX[e, q, a, 1]
        F00 += ur * gr
        F01 += ur * gz
        F10 += uz * gr
        F11 += uz * gz
        if axisymmetric:
            F22 += ur * hoop[e, q, a]
    return F00, F01, F10, F11, F22


@jit
def _inverse(F00, F01, F10, F11, F22):
    """ln J and F^-1 (block diagonal: i_JK of the in-plane block, then 1 / F22)."""
    J2 = F00 * F11 - F01 * F10
    return math.log(J2 * F22), F11 / J2, -F01 / J2, -F10 / J2, F00 / J2, 1.0 / F22


@jit
def _energy(u, dofs, dNdX, hoop, dV, axisymmetric, mu, lmbda, start, stop):
    total = 0.0
    for e in range(start, stop):
        for q in range(dNdX.shape[1]):
            F00, F01, F10, F11, F22 = _state(u, dofs, dNdX, hoop, e, q, axisymmetric)
            J = (F00 * F11 - F01 * F10) * F22
            if not J > 0.0:
                return math.inf
            log_j = math.log(J)
            trace_c = F00 * F00 + F01 * F01 + F10 * F10 + F11 * F11 + F22 * F22
            psi = 0.5 * mu * (trace_c - 3.0) - mu * log_j + 0.5 * lmbda * log_j * log_j
            total += psi * dV[e, q]
    return total


@jit
def _forces(u, dofs, dNdX, hoop, dV, axisymmetric, mu, lmbda, start, stop, out):
    n_nodes = dNdX.shape[2]
    for e in range(start, stop):
        for i in range(2 * n_nodes):
            out[e, i] = 0.0
        for q in range(dNdX.shape[1]):
            F00, F01, F10, F11, F22 = _state(u, dofs, dNdX, hoop, e, q, axisymmetric)
            log_j, i00, i01, i10, i11, i22 = _inverse(F00, F01, F10, F11, F22)
            s = lmbda * log_j - mu
            # P_iJ = mu F_iJ + (lambda ln J - mu) F^-1_Ji
            P00 = mu * F00 + s * i00
            P01 = mu * F01 + s * i10
            P10 = mu * F10 + s * i01
            P11 = mu * F11 + s * i11
            P22 = mu * F22 + s * i22
            w = dV[e, q]
            for a in range(n_nodes):
                gr = dNdX[e, q, a, 0]
                gz = dNdX[e, q, a, 1]
                fr = P00 * gr + P01 * gz
                if axisymmetric:
                    fr += P22 * hoop[e, q, a]
                out[e, 2 * a] += w * fr
                out[e, 2 * a + 1] += w * (P10 * gr + P11 * gz)


@jit
def _pointwise_modes(F00, F01, F10, F11, F22, log_j, i00, i01, i10, i11, i22, mu, lmbda,
                     axisymmetric, modes, values):  # fmt: skip
    """The negative eigenpairs of the Gauss-point tangent A = d2 psi / dF dF.

    Writes each eigenvector (unit, as F components F00, F01, F10, F11, F22) into a
    row of ``modes`` and its eigenvalue into ``values``; returns how many.

    With F = R S (polar, in-plane) and m = mu - lambda ln J, the in-plane *twist*
    mode T R / sqrt(2) (T the quarter turn) has the eigenvalue
    (psi_1 + psi_2) / (s_1 + s_2) = mu - m / (s_1 s_2) of the principal-stretch
    form psi(s_1, s_2, s_3) (Smith et al. 2019, analytic eigensystems of isotropic
    energies): negative in a compressed element, the common case. The *flip*
    mode's mu + m / (s_1 s_2) and the stretch block diag(mu + m / s_i^2) +
    lambda v v^T (v_i = 1 / s_i) can only go negative when m < 0 (ln J >
    mu / lambda, a dilated point); there the tangent is decomposed numerically.
    """
    J2 = F00 * F11 - F01 * F10
    m = mu - lmbda * log_j
    if not (J2 > 0.0 and F22 > 0.0 and math.isfinite(m)):
        return 0  # an inverted point: its tangent is not finite either
    # The smaller of s_1^2, s_2^2 (eigenvalues of the in-plane C = F^T F), from
    # their product J2^2 and the larger one (no cancellation).
    half = 0.5 * (F00 * F00 + F10 * F10 + F01 * F01 + F11 * F11)
    small_sq = J2 * J2 / (half + math.sqrt(max(half * half - J2 * J2, 0.0)))
    stretch_ok = mu + m / small_sq > 0.0
    hoop_ok = (not axisymmetric) or mu + m * i22 * i22 > 0.0
    if m >= 0.0 or (mu + m / J2 > 0.0 and stretch_ok and hoop_ok):
        twist = mu - m / J2
        if twist >= 0.0:
            return 0
        a = F00 + F11
        b = F10 - F01
        norm = math.sqrt(a * a + b * b)
        c = a / norm
        s = b / norm
        r = 1.0 / math.sqrt(2.0)
        modes[0, 0] = -s * r
        modes[0, 1] = -c * r
        modes[0, 2] = c * r
        modes[0, 3] = -s * r
        modes[0, 4] = 0.0
        values[0] = twist
        return 1
    # A dilated point: the whole tangent, A_iJkL = mu d_ik d_JL + m Fi_Li Fi_Jk +
    # lambda Fi_Ji Fi_Lk (Fi = F^-1), decomposed numerically.
    n_comp = 5 if axisymmetric else 4
    Fi = np.zeros((3, 3))
    Fi[0, 0] = i00
    Fi[0, 1] = i01
    Fi[1, 0] = i10
    Fi[1, 1] = i11
    Fi[2, 2] = i22
    rows = (0, 0, 1, 1, 2)
    cols = (0, 1, 0, 1, 2)
    A = np.empty((n_comp, n_comp))
    for p in range(n_comp):
        i = rows[p]
        jj = cols[p]
        for q in range(n_comp):
            k = rows[q]
            ll = cols[q]
            value = m * Fi[ll, i] * Fi[jj, k] + lmbda * Fi[jj, i] * Fi[ll, k]
            if i == k and jj == ll:
                value += mu
            A[p, q] = value
    w, V = np.linalg.eigh(A)
    count = 0
    for p in range(n_comp):
        if w[p] < 0.0:
            for q in range(5):
                modes[count, q] = V[q, p] if q < n_comp else 0.0
            values[count] = w[p]
            count += 1
    return count


@jit
def _stiffness(u, dofs, dNdX, hoop, dV, axisymmetric, mu, lmbda, convex, start, stop, out):
    """Element tangents; with ``convex``, of the tangent projected onto the PSD cone at
    every Gauss point (negative eigenvalues of d2 psi / dF dF set to zero)."""
    n_nodes = dNdX.shape[2]
    n = 2 * n_nodes
    g0 = np.empty(n_nodes)
    g1 = np.empty(n_nodes)
    hc = np.empty(n_nodes)  # N_a / r (current)
    hr = np.empty(n_nodes)  # N_a / R (reference)
    modes = np.zeros((5, 5))
    values = np.zeros(5)
    mode_vector = np.empty(n)
    for e in range(start, stop):
        for i in range(n):
            for k in range(n):
                out[e, i, k] = 0.0
        for q in range(dNdX.shape[1]):
            F00, F01, F10, F11, F22 = _state(u, dofs, dNdX, hoop, e, q, axisymmetric)
            log_j, i00, i01, i10, i11, i22 = _inverse(F00, F01, F10, F11, F22)
            w = dV[e, q]
            wm = w * mu
            wc = w * (mu - lmbda * log_j)
            wl = w * lmbda
            for a in range(n_nodes):
                gr = dNdX[e, q, a, 0]
                gz = dNdX[e, q, a, 1]
                # g_a,k = sum_J dN_a,J F^-1_Jk
                g0[a] = gr * i00 + gz * i10
                g1[a] = gr * i01 + gz * i11
                if axisymmetric:
                    hr[a] = hoop[e, q, a]
                    hc[a] = hoop[e, q, a] * i22
                else:
                    hr[a] = 0.0
                    hc[a] = 0.0
            for a in range(n_nodes):
                ga0 = g0[a]
                ga1 = g1[a]
                gra = dNdX[e, q, a, 0]
                gza = dNdX[e, q, a, 1]
                va0 = ga0 + hc[a]  # tr(F^-1 H) of (a, r)
                for b in range(a, n_nodes):
                    gb0 = g0[b]
                    gb1 = g1[b]
                    dot = gra * dNdX[e, q, b, 0] + gza * dNdX[e, q, b, 1]
                    vb0 = gb0 + hc[b]
                    k00 = wm * (dot + hr[a] * hr[b]) + wc * (ga0 * gb0 + hc[a] * hc[b])
                    k00 += wl * va0 * vb0
                    k01 = wc * ga1 * gb0 + wl * va0 * gb1
                    k10 = wc * ga0 * gb1 + wl * ga1 * vb0
                    k11 = wm * dot + wc * ga1 * gb1 + wl * ga1 * gb1
                    out[e, 2 * a, 2 * b] += k00
                    out[e, 2 * a, 2 * b + 1] += k01
                    out[e, 2 * a + 1, 2 * b] += k10
                    out[e, 2 * a + 1, 2 * b + 1] += k11
            if not convex:
                continue
            count = _pointwise_modes(F00, F01, F10, F11, F22, log_j, i00, i01, i10, i11,
                                     i22, mu, lmbda, axisymmetric, modes, values)  # fmt: skip
            for p in range(count):
                # K += w |lambda_p| b b^T with b_(a,i) = sum_J E_iJ dN_a,J (+ E_22 N_a / R).
                for a in range(n_nodes):
                    gr = dNdX[e, q, a, 0]
                    gz = dNdX[e, q, a, 1]
                    mode_vector[2 * a] = modes[p, 0] * gr + modes[p, 1] * gz + modes[p, 4] * hr[a]
                    mode_vector[2 * a + 1] = modes[p, 2] * gr + modes[p, 3] * gz
                weight = -w * values[p]
                for i in range(n):
                    wi = weight * mode_vector[i]
                    for k in range(i, n):
                        out[e, i, k] += wi * mode_vector[k]
        for i in range(n):  # the lower triangle from the upper one
            for k in range(i + 1, n):
                out[e, k, i] = out[e, i, k]


@jit
def _min_jacobian(u, dofs, dNdX, hoop, axisymmetric, reference, dN_samples, N_samples,
                  ref_det_samples, R_samples, on_axis_samples, dxi_dR_samples, start,
                  stop):  # fmt: skip
    """Smallest J over the Gauss points (det F) and the sample grid of every element
    (axisymmetric: times r/R, on the axis its limit dr/dR)."""
    worst = math.inf
    n_nodes = dNdX.shape[2]
    ur = np.empty(n_nodes)
    uz = np.empty(n_nodes)
    for e in range(start, stop):
        for a in range(n_nodes):
            ur[a] = u[dofs[e, 2 * a]]
            uz[a] = u[dofs[e, 2 * a + 1]]
        for q in range(dNdX.shape[1]):
            F00 = 1.0
            F01 = 0.0
            F10 = 0.0
            F11 = 1.0
            F22 = 1.0
            for a in range(n_nodes):
                gr = dNdX[e, q, a, 0]
                gz = dNdX[e, q, a, 1]
                F00 += ur[a] * gr
                F01 += ur[a] * gz
                F10 += uz[a] * gr
                F11 += uz[a] * gz
                F22 += ur[a] * hoop[e, q, a]
            if not axisymmetric:
                F22 = 1.0
            det_f = (F00 * F11 - F01 * F10) * F22
            if det_f < worst:
                worst = det_f
            elif det_f != det_f:
                return det_f  # NaN (a non-finite state) propagates, as numpy's min does
        for s in range(dN_samples.shape[0]):
            j00 = 0.0
            j01 = 0.0
            j10 = 0.0
            j11 = 0.0
            r = 0.0
            for a in range(n_nodes):
                x = reference[e, a, 0] + ur[a]
                z = reference[e, a, 1] + uz[a]
                d0 = dN_samples[s, a, 0]
                d1 = dN_samples[s, a, 1]
                j00 += x * d0
                j01 += x * d1
                j10 += z * d0
                j11 += z * d1
                r += x * N_samples[s, a]
            ratio = (j00 * j11 - j01 * j10) / ref_det_samples[e, s]
            if axisymmetric:
                if on_axis_samples[e, s]:
                    ratio *= j00 * dxi_dR_samples[e, s, 0] + j01 * dxi_dR_samples[e, s, 1]
                else:
                    ratio *= r / R_samples[e, s]
            if ratio < worst:
                worst = ratio
            elif ratio != ratio:
                return ratio
    return worst


# Parallel chunk drivers: each kernel runs over the element ranges
# bounds[c]:bounds[c + 1] on numba's threads. The serial path calls the range kernels
# chunk by chunk from Python (no second compiled copy of each kernel: numba caches a
# caller with its callees, and compilation is what a first run waits for). Reductions
# are per chunk and summed in chunk order, so both give the same numbers bitwise.


@jit_parallel
def _energy_chunks_parallel(u, dofs, dNdX, hoop, dV, axisymmetric, mu, lmbda, bounds, out):
    for c in prange(len(bounds) - 1):
        out[c] = _energy(u, dofs, dNdX, hoop, dV, axisymmetric, mu, lmbda, bounds[c],
                         bounds[c + 1])  # fmt: skip


@jit_parallel
def _forces_chunks_parallel(u, dofs, dNdX, hoop, dV, axisymmetric, mu, lmbda, bounds, out):
    for c in prange(len(bounds) - 1):
        _forces(u, dofs, dNdX, hoop, dV, axisymmetric, mu, lmbda, bounds[c], bounds[c + 1],
                out)  # fmt: skip


@jit_parallel
def _stiffness_chunks_parallel(u, dofs, dNdX, hoop, dV, axisymmetric, mu, lmbda, convex,
                               bounds, out):  # fmt: skip
    for c in prange(len(bounds) - 1):
        _stiffness(u, dofs, dNdX, hoop, dV, axisymmetric, mu, lmbda, convex, bounds[c],
                   bounds[c + 1], out)  # fmt: skip


@jit_parallel
def _min_jacobian_chunks_parallel(u, dofs, dNdX, hoop, axisymmetric, reference, dN_samples,
                                  N_samples, ref_det_samples, R_samples, on_axis_samples,
                                  dxi_dR_samples, bounds, out):  # fmt: skip
    for c in prange(len(bounds) - 1):
        out[c] = _min_jacobian(u, dofs, dNdX, hoop, axisymmetric, reference, dN_samples,
                               N_samples, ref_det_samples, R_samples, on_axis_samples,
                               dxi_dR_samples, bounds[c], bounds[c + 1])  # fmt: skip


@jit
def _scatter_add(positions, values, data):
    """data[positions[i]] += values[i] for every i with positions[i] >= 0, in order."""
    for i in range(positions.shape[0]):
        p = positions[i]
        if p >= 0:
            data[p] += values[i]


def scatter_add(positions: NDArray[np.int64], values: Array, data: Array) -> None:
    """Add ``values`` into ``data`` at ``positions`` (entries at -1 are skipped).

    The sum runs in entry order, so it is bitwise equal to ``np.bincount`` over
    the kept entries. Needs the compiled kernels (see
    :func:`compiled_kernels_available`).
    """
    _scatter_add(positions, values, data)


@jit
def _fill_local_table(indptr, indices, local_reduced, local_of, n1, table):
    """table[i * n1 + j] = CSR position of (local i, local j), for every pattern entry
    among the local DOFs (the rest of the table is left as it is)."""
    for i in range(local_reduced.shape[0]):
        r = local_reduced[i]
        for p in range(indptr[r], indptr[r + 1]):
            j = local_of[indices[p]]
            if j >= 0:
                table[i * n1 + j] = p


def local_position_table(
    indptr: NDArray[np.int32],
    indices: NDArray[np.int32],
    local_reduced: NDArray[np.int64],
    local_of: NDArray[np.int64],
) -> NDArray[np.int64]:
    """The CSR position of every pair of local DOFs, flat (n + 1)^2 with n local DOFs:
    -1 where the pattern has no entry, -2 in the last row and column (the prescribed
    DOFs' dummy slot). One pass over the local rows of the pattern."""
    n = len(local_reduced)
    n1 = n + 1
    table = np.full((n1, n1), -1, dtype=np.int64)
    table[n, :] = -2
    table[:, n] = -2
    flat = table.ravel()
    _fill_local_table(indptr, indices, local_reduced, local_of, n1, flat)
    return flat


@jit
def _missing_block_entries(local, values, table, n1, out):
    """Flat local pairs i * n1 + j of the nonzero block entries outside the pattern,
    written to ``out`` (as many as fit); returns how many there are."""
    count = 0
    for b in range(local.shape[0]):
        for i in range(local.shape[1]):
            row = local[b, i] * n1
            for j in range(local.shape[1]):
                if table[row + local[b, j]] == -1 and values[b, i, j] != 0.0:
                    if count < out.shape[0]:
                        out[count] = row + local[b, j]
                    count += 1
    return count


def missing_block_entries(
    local: NDArray[np.int64], values: Array, table: NDArray[np.int64], n1: int
) -> NDArray[np.int64]:
    """The flat local pairs of the nonzero entries of dense blocks (local DOFs (k, m),
    values (k, m, m)) that the pattern lacks (with repeats)."""
    out = np.empty(1024, dtype=np.int64)
    count = _missing_block_entries(local, values, table, n1, out)
    if count > len(out):
        out = np.empty(count, dtype=np.int64)
        _missing_block_entries(local, values, table, n1, out)
    return out[:count]


@jit
def _scatter_blocks(local, values, table, n1, data):
    for b in range(local.shape[0]):
        for i in range(local.shape[1]):
            row = local[b, i] * n1
            for j in range(local.shape[1]):
                pos = table[row + local[b, j]]
                if pos >= 0:
                    data[pos] += values[b, i, j]


def scatter_blocks(
    local: NDArray[np.int64], values: Array, table: NDArray[np.int64], n1: int, data: Array
) -> None:
    """Add dense blocks (local DOFs (k, m), values (k, m, m)) into CSR ``data`` through
    the local position table, entry by entry in order (bitwise the sum of
    :func:`scatter_add` over the blocks' positions); entries at -1 or -2 are skipped."""
    _scatter_blocks(local, np.ascontiguousarray(values, dtype=float), table, n1, data)


class CompiledBody:
    """Energy, element forces, element tangents and the J check of one body, compiled.

    The geometry and the chunked driver shared by every compiled law; a subclass
    names its kernels (``_kernels``: the parallel and serial energy, force and
    stiffness kernels) and passes its law's arguments (``law_args``, placed after
    ``axisymmetric`` in every kernel call).

    Parameters
    ----------
    dofs : ndarray of int, shape (E, 18)
        Global DOFs of each element (node-major, r before z).
    dNdX : ndarray, shape (E, Q, 9, 2)
        Reference shape-function gradients at the Gauss points.
    hoop : ndarray, shape (E, Q, 9)
        N_a / R at the Gauss points (ignored in plane strain).
    dV : ndarray, shape (E, Q)
        Gauss weights times reference volume factors.
    axisymmetric : bool
        Whether the hoop stretch 1 + u_r / R is active.
    law_args : tuple
        The law's arguments of the kernels.
    samples : tuple of arrays
        ``(reference (E, 9, 2), dN (S, 9, 2), N (S, 9), ref_det (E, S),
        R (E, S), on_axis (E, S))`` of the J check's sample grid.
    """

    #: (energy parallel, energy, forces parallel, forces, stiffness parallel, stiffness)
    _kernels: tuple[Callable[..., Any], ...] = ()

    def __init__(
        self,
        dofs: NDArray[np.int64],
        dNdX: Array,
        hoop: Array,
        dV: Array,
        axisymmetric: bool,
        law_args: tuple[Any, ...],
        samples: tuple[Array, Array, Array, Array, Array, NDArray[np.bool_], Array],
    ) -> None:
        self._args = (
            np.ascontiguousarray(dofs, dtype=np.int64),
            np.ascontiguousarray(dNdX, dtype=float),
            np.ascontiguousarray(hoop, dtype=float),
        )
        self._dV = np.ascontiguousarray(dV, dtype=float)
        self._axisymmetric = bool(axisymmetric)
        self._law_args = law_args
        self._samples = tuple(np.ascontiguousarray(s) for s in samples)
        n = len(dofs)
        self._bounds = (
            np.array([0, n], dtype=np.int64)
            if n < PARALLEL_MIN_ELEMENTS
            else np.linspace(0, n, CHUNKS + 1).astype(np.int64)
        )

    def _chunks(self) -> tuple[NDArray[np.int64], bool]:
        """Element ranges for the kernels, and whether to run them in parallel.

        A body of at least :data:`PARALLEL_MIN_ELEMENTS` elements is cut into
        :data:`CHUNKS` ranges (the same in serial and in parallel, so the numbers do
        not depend on the thread count); a smaller one is one range, run serially.
        The ranges are fixed at construction; the thread count is read per call.
        """
        return self._bounds, len(self._bounds) > 2 and kernel_threads() > 1

    def _run(
        self,
        parallel_kernel: Callable[..., Any],
        kernel: Callable[..., Any],
        inputs: tuple[Any, ...],
        out: Array,
        per_chunk: bool,
    ) -> None:
        """``kernel(*inputs, start, stop[, out])`` over the element chunks, or
        ``parallel_kernel(*inputs, bounds, out)`` on numba's threads.

        With ``per_chunk`` the kernel returns one value per chunk (into ``out[c]``);
        otherwise it writes its elements' rows of ``out``.
        """
        bounds, parallel = self._chunks()
        if parallel:
            with parallel_lock:
                parallel_kernel(*inputs, bounds, out)
            return
        for c in range(len(bounds) - 1):
            if per_chunk:
                out[c] = kernel(*inputs, bounds[c], bounds[c + 1])
            else:
                kernel(*inputs, bounds[c], bounds[c + 1], out)

    def _material(self) -> tuple[Any, ...]:
        return (*self._args, self._dV, self._axisymmetric, *self._law_args)

    def energy(self, u: Array) -> float:
        """Strain energy of the body; +inf if J <= 0 at a Gauss point."""
        out = np.empty(len(self._bounds) - 1)
        self._run(self._kernels[0], self._kernels[1], (u, *self._material()), out, True)
        return float(out.sum())  # in chunk order; one chunk: its value exactly

    def element_forces(self, u: Array) -> Array:
        """Element internal-force vectors, shape (E, 18)."""
        out = np.empty(self._args[0].shape)
        self._run(self._kernels[2], self._kernels[3], (u, *self._material()), out, False)
        return out

    def element_stiffness(self, u: Array, convex: bool = False) -> Array:
        """Element tangent matrices, shape (E, 18, 18).

        With ``convex``, of the Gauss-point tangents projected onto the positive
        semi-definite cone (a PSD matrix).
        """
        dofs = self._args[0]
        out = np.empty((*dofs.shape, dofs.shape[1]))
        inputs = (u, *self._material(), convex)
        self._run(self._kernels[4], self._kernels[5], inputs, out, False)
        return out

    def min_jacobian(self, u: Array) -> float:
        """Smallest volume ratio over the Gauss points and the sample grid."""
        out = np.empty(len(self._bounds) - 1)
        inputs = (u, *self._args, self._axisymmetric, *self._samples)
        self._run(_min_jacobian_chunks_parallel, _min_jacobian, inputs, out, True)
        return float(out.min())  # NaN propagates


class CompiledNeoHooke(CompiledBody):
    """The compiled body of the neo-Hooke law of seed eq. (5) (closed-form tangent
    contraction and analytic PSD projection, see :func:`_pointwise_modes`).

    Parameters are those of :class:`CompiledBody` with ``law_args`` = (mu, lmbda),
    the Lamé parameters.
    """

    _kernels = (
        _energy_chunks_parallel,
        _energy,
        _forces_chunks_parallel,
        _forces,
        _stiffness_chunks_parallel,
        _stiffness,
    )

    def __init__(
        self,
        dofs: NDArray[np.int64],
        dNdX: Array,
        hoop: Array,
        dV: Array,
        axisymmetric: bool,
        mu: float,
        lmbda: float,
        samples: tuple[Array, Array, Array, Array, Array, NDArray[np.bool_], Array],
    ) -> None:
        super().__init__(dofs, dNdX, hoop, dV, axisymmetric, (float(mu), float(lmbda)), samples)
