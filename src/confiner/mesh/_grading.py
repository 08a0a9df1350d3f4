"""One-dimensional node distributions for structured meshes."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


def geometric(n_elements: int, ratio: float) -> Array:
    """Element boundaries on [0, 1] whose sizes grow by ``ratio`` from 0 to 1.

    ``ratio < 1`` refines toward 1, ``ratio > 1`` toward 0, ``ratio == 1`` is uniform.
    """
    if n_elements < 1:
        raise ValueError("n_elements must be >= 1")
    sizes = ratio ** np.arange(n_elements, dtype=float)
    edges = np.concatenate([[0.0], np.cumsum(sizes)])
    return edges / edges[-1]


def uniform_then_geometric(
    length: float, near_length: float, near_size: float, growth: float, max_size: float
) -> Array:
    """Element boundaries on [0, length]: uniform ``near_size`` up to ``near_length``,
    then sizes growing by ``growth`` up to ``max_size``; the last element is stretched
    or merged so the boundaries end exactly at ``length``."""
    if near_length >= length:
        n = max(1, int(np.ceil(length / near_size)))
        return np.linspace(0.0, length, n + 1)
    n_near = max(1, round(near_length / near_size))
    edges = list(np.linspace(0.0, near_length, n_near + 1))
    size = near_length / n_near
    while edges[-1] < length:
        size = min(size * growth, max_size)
        edges.append(edges[-1] + size)
    if len(edges) > n_near + 2 and (edges[-1] - length) > 0.5 * (edges[-1] - edges[-2]):
        edges.pop()
    edges[-1] = length
    return np.asarray(edges)


def with_midpoints(edges: Array) -> Array:
    """Insert the midpoint of each interval (quadratic element nodes)."""
    mids = 0.5 * (edges[:-1] + edges[1:])
    out = np.empty(2 * len(edges) - 1)
    out[0::2] = edges
    out[1::2] = mids
    return out
