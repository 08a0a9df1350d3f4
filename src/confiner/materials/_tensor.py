"""Closed-form determinants and inverses of batches of small matrices, and the
cross product's matrix.

``numpy.linalg`` calls LAPACK once per 3x3 matrix, which dominates the cost of
element routines with ~10^5 quadrature points; these formulas are vectorised.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def det2(A: Array) -> Array:
    """Determinant of (..., 2, 2) matrices."""
    return A[..., 0, 0] * A[..., 1, 1] - A[..., 0, 1] * A[..., 1, 0]


def det3(A: Array) -> Array:
    """Determinant of (..., 3, 3) matrices."""
    return (
        A[..., 0, 0] * (A[..., 1, 1] * A[..., 2, 2] - A[..., 1, 2] * A[..., 2, 1])
        - A[..., 0, 1] * (A[..., 1, 0] * A[..., 2, 2] - A[..., 1, 2] * A[..., 2, 0])
        + A[..., 0, 2] * (A[..., 1, 0] * A[..., 2, 1] - A[..., 1, 1] * A[..., 2, 0])
    )


#: The last few read-only arguments of ``inv3`` with their results (see ``inv3``);
#: several slots because the bodies of a problem alternate.
_recent_inverses: list[tuple[Array, Array, Array]] = []
_RECENT = 4


def inv3(A: Array) -> tuple[Array, Array]:
    """Inverse and determinant of (..., 3, 3) matrices (adjugate formula).

    A read-only argument (the deformation gradients a body caches per state) is
    remembered with its result, so the stress and the tangent at one state share
    one inversion; the results are then read-only too. The memo holds a
    reference to the argument, so its identity cannot be reused by another array.
    """
    for known, inverse, det in list(_recent_inverses):
        if known is A:
            return inverse, det
    inverse, det = _inv3(A)
    if not A.flags.writeable:
        inverse.flags.writeable = False
        det.flags.writeable = False
        _recent_inverses.append((A, inverse, det))
        del _recent_inverses[:-_RECENT]
    return inverse, det


def _inv3(A: Array) -> tuple[Array, Array]:
    a = A
    cof = np.empty_like(a)
    cof[..., 0, 0] = a[..., 1, 1] * a[..., 2, 2] - a[..., 1, 2] * a[..., 2, 1]
    cof[..., 0, 1] = a[..., 0, 2] * a[..., 2, 1] - a[..., 0, 1] * a[..., 2, 2]
    cof[..., 0, 2] = a[..., 0, 1] * a[..., 1, 2] - a[..., 0, 2] * a[..., 1, 1]
    cof[..., 1, 0] = a[..., 1, 2] * a[..., 2, 0] - a[..., 1, 0] * a[..., 2, 2]
    cof[..., 1, 1] = a[..., 0, 0] * a[..., 2, 2] - a[..., 0, 2] * a[..., 2, 0]
    cof[..., 1, 2] = a[..., 0, 2] * a[..., 1, 0] - a[..., 0, 0] * a[..., 1, 2]
    cof[..., 2, 0] = a[..., 1, 0] * a[..., 2, 1] - a[..., 1, 1] * a[..., 2, 0]
    cof[..., 2, 1] = a[..., 0, 1] * a[..., 2, 0] - a[..., 0, 0] * a[..., 2, 1]
    cof[..., 2, 2] = a[..., 0, 0] * a[..., 1, 1] - a[..., 0, 1] * a[..., 1, 0]
    det = (
        a[..., 0, 0] * cof[..., 0, 0]
        + a[..., 0, 1] * cof[..., 1, 0]
        + a[..., 0, 2] * cof[..., 2, 0]
    )
    return cof / det[..., None, None], det


def inv2(A: Array) -> tuple[Array, Array]:
    """Inverse and determinant of (..., 2, 2) matrices."""
    det = det2(A)
    out = np.empty_like(A)
    out[..., 0, 0] = A[..., 1, 1]
    out[..., 0, 1] = -A[..., 0, 1]
    out[..., 1, 0] = -A[..., 1, 0]
    out[..., 1, 1] = A[..., 0, 0]
    return out / det[..., None, None], det


def skew(v: Array) -> Array:
    """[v], the matrix of the cross product: [v] w = v x w, for v of shape (..., 3).

    Examples
    --------
    >>> import numpy as np
    >>> v, w = np.array([1.0, 2.0, 3.0]), np.array([-1.0, 0.5, 2.0])
    >>> bool(np.allclose(skew(v) @ w, np.cross(v, w)))
    True
    """
    out = np.zeros((*v.shape[:-1], 3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out
