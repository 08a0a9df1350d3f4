"""Projection of symmetric element blocks onto the positive semi-definite cone.

Used for the *convexified* Newton tangent (see :func:`confiner.solver.newton_solve`):
where the assembled tangent is indefinite (a soft cell compressed under the gel
buckles its surface elements; a contact pressure on a curved master surface has
a destabilising geometric stiffness), each contact-point block H, and the element
matrix of a mixed-formulation body, is replaced by H+ = V max(w, 0) V^T, the
nearest PSD matrix in the Frobenius norm. (Displacement-formulation bodies
project their material tangent at every Gauss point instead, see
:meth:`confiner.fem.SolidBody.element_stiffness`.) The sum of PSD blocks is PSD,
so the Newton step descends on the energy.

Blocks that are already PSD are returned unchanged: a pivot-free LDL^T screen
(compiled) finds them at a fraction of an eigen-decomposition's cost, and only
the others are decomposed.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner._jit import compiled_kernels_available, jit

Array = NDArray[np.float64]

#: Pivots above -TOLERANCE * (largest |diagonal entry|) count as non-negative:
#: the rigid-body modes of an element give zero pivots up to round-off.
TOLERANCE = 1e-10


@jit
def _has_negative_pivot(H, A, tolerance):  # pragma: no cover - compiled
    """LDL^T without pivoting (in the work array A): True if a pivot is clearly negative."""
    n = H.shape[0]
    scale = 0.0
    for i in range(n):
        scale = max(scale, abs(H[i, i]))
    floor = tolerance * max(scale, 1e-300)
    A[:, :] = H
    column = np.empty(n)
    for k in range(n):
        d = A[k, k]
        if d < -floor:
            return True
        if d <= floor:
            # A (numerically) zero pivot. In a PSD matrix its column is zero too
            # (a_ik^2 <= a_ii a_kk <= floor * scale); a clearly larger entry makes the
            # 2x2 minor [[0, b], [b, c]] negative: indefinite.
            for i in range(k + 1, n):
                if A[i, k] * A[i, k] > 4.0 * floor * max(scale, 1e-300):
                    return True
            continue
        for i in range(k + 1, n):
            column[i] = A[i, k]
        for i in range(k + 1, n):
            f = column[i] / d
            if f != 0.0:
                for j in range(k + 1, i + 1):
                    A[i, j] -= f * column[j]
    return False


@jit
def _indefinite_mask(blocks, tolerance):  # pragma: no cover - compiled
    out = np.zeros(blocks.shape[0], dtype=np.bool_)
    work = np.empty(blocks.shape[1:])
    for e in range(blocks.shape[0]):
        out[e] = _has_negative_pivot(blocks[e], work, tolerance)
    return out


def indefinite_blocks(blocks: Array) -> NDArray[np.bool_]:
    """Which of the symmetric blocks (k, n, n) have a negative eigenvalue."""
    if len(blocks) == 0:
        return np.zeros(0, dtype=bool)
    if compiled_kernels_available():
        return _indefinite_mask(np.ascontiguousarray(blocks), TOLERANCE)
    w = np.linalg.eigvalsh(blocks)
    scale = np.abs(np.diagonal(blocks, axis1=1, axis2=2)).max(axis=1)
    return w[:, 0] < -TOLERANCE * np.maximum(scale, 1e-300)


def project_psd(blocks: Array) -> Array:
    """The blocks with their negative eigenvalues set to zero (a copy if any changed)."""
    bad = np.flatnonzero(indefinite_blocks(blocks))
    if len(bad) == 0:
        return blocks
    out = np.array(blocks, copy=True)
    sub = 0.5 * (out[bad] + np.swapaxes(out[bad], 1, 2))
    w, V = np.linalg.eigh(sub)
    out[bad] = (V * np.maximum(w, 0.0)[:, None, :]) @ np.swapaxes(V, 1, 2)
    return out
