"""Validity checks of a computed equilibrium, beyond Newton's convergence."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Largest penetration of any surface into another accepted in a result (D0).
MAX_PENETRATION = 1e-3


def polyline_signed_distance(points: Array, vertices: Array) -> Array:
    """Signed distance of points to an open polyline (body on its left, > 0 outside)."""
    a, b = vertices[:-1], vertices[1:]
    e = b - a
    rel = points[:, None, :] - a[None]
    t = np.clip(np.einsum("psi,si->ps", rel, e) / np.einsum("si,si->s", e, e), 0.0, 1.0)
    diff = rel - t[..., None] * e[None]
    dist = np.sqrt(np.einsum("psi,psi->ps", diff, diff))
    seg = np.argmin(dist, axis=1)
    rows = np.arange(len(points))
    es = e[seg]
    side = rel[rows, seg, 0] * es[:, 1] - rel[rows, seg, 1] * es[:, 0]
    return np.where(side >= 0.0, 1.0, -1.0) * dist[rows, seg]


def polyline_self_intersections(vertices: Array) -> int:
    """Number of crossings between non-adjacent segments of an open polyline.

    A deformed cell surface that crosses itself has folded into itself: a state
    that needs self-contact, which the model does not enforce, so such a result is
    reported invalid rather than returned as an answer.
    """
    a, b = vertices[:-1], vertices[1:]
    n = len(a)
    i, j = np.triu_indices(n, k=2)  # skip each segment and its neighbour

    def cross(o: Array, p: Array, q: Array) -> Array:
        return (p[..., 0] - o[..., 0]) * (q[..., 1] - o[..., 1]) - (p[..., 1] - o[..., 1]) * (
            q[..., 0] - o[..., 0]
        )

    d1 = cross(a[i], b[i], a[j])
    d2 = cross(a[i], b[i], b[j])
    d3 = cross(a[j], b[j], a[i])
    d4 = cross(a[j], b[j], b[i])
    return int(np.count_nonzero((d1 * d2 < 0) & (d3 * d4 < 0)))
