"""Derived quantities read off a deformed configuration."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._quad9 import edge_shape_functions

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def sample_edges(x: Array, edges: IntArray, per_edge: int = 16) -> Array:
    """Points along a chain of quadratic edges (their exact interpolation), shape (k, 2).

    Consecutive edges share their end node, which appears once.
    """
    s = np.linspace(-1.0, 1.0, per_edge + 1)
    N, _ = edge_shape_functions(s)
    pts = np.einsum("gk,mki->mgi", N, x[edges])
    return np.concatenate([pts[0], pts[1:, 1:].reshape(-1, 2)])


def lateral_diameter(x: Array, surface_edges: IntArray) -> float:
    """Largest lateral diameter of the cell / D0: twice the largest radius of its surface."""
    return float(2.0 * sample_edges(x, surface_edges)[:, 0].max())


def cell_height(x: Array, surface_edges: IntArray) -> float:
    """Height of the cell / D0: its highest point above the glass (z = 0).

    What a microscope measures from the glass; the lowest point is not
    subtracted (a quadratic edge dipping below the glass between its nodes would
    add its dip, see :func:`confiner.results._validity.sampled_penetrations`).
    """
    return float(sample_edges(x, surface_edges)[:, 1].max())


def contact_radius(positions: Array, pressure: Array) -> float:
    """Largest radius of the points carrying contact pressure (0 if none)."""
    active = pressure > 0.0
    return float(positions[active, 0].max()) if np.any(active) else 0.0
