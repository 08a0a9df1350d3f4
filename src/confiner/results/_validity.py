"""Validity checks of a computed equilibrium, beyond Newton's convergence."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from confiner.results._measure import sample_edges

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Largest penetration of any surface into another accepted in a result (D0).
MAX_PENETRATION = 1e-3

#: Points per quadratic edge at which every surface is checked.
SAMPLES_PER_EDGE = 8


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


def polygon_contains(points: Array, polygon: Array) -> NDArray[np.bool_]:
    """Whether each point lies inside a closed polygon (even-odd rule).

    ``polygon`` lists the vertices once (the closing segment back to the first
    vertex is implied).
    """
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    px, py = points[:, 0, None], points[:, 1, None]
    straddles = (a[None, :, 1] > py) != (b[None, :, 1] > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (py - a[None, :, 1]) / (b[None, :, 1] - a[None, :, 1])
    crossing = straddles & (px < a[None, :, 0] + t * (b[None, :, 0] - a[None, :, 0]))
    return np.asarray(np.count_nonzero(crossing, axis=1) % 2 == 1)


def _depth_inside(points: Array, boundary: Array, polygon: Array) -> float:
    """Deepest of ``points`` inside ``polygon``: its distance to ``boundary`` (>= 0)."""
    inside = polygon_contains(points, polygon)
    if not np.any(inside):
        return 0.0
    return float(np.abs(polyline_signed_distance(points[inside], boundary)).max())


@dataclass(frozen=True)
class Penetration:
    """The deepest penetration of a state and where it is.

    Attributes
    ----------
    depth : float
        Penetration / D0 (>= 0).
    site : str
        Where, in words (which surface into what).
    unchecked : mapping of str to float
        Depths that are measured and reported but not part of validity, by site
        (3D: the slave's nodes against the master's own faces).
    depths : mapping of str to float
        Every checked depth by site (``depth`` is the largest).
    """

    depth: float
    site: str
    unchecked: Mapping[str, float] = field(default_factory=dict)
    depths: Mapping[str, float] = field(default_factory=dict)

    def report(self) -> dict[str, float]:
        """Every depth by site (D0), the unchecked ones marked so."""
        return dict(self.depths) | {f"{k} (not checked)": v for k, v in self.unchecked.items()}

    def reason(self) -> str:
        """The result's ``reason`` when the depth exceeds :data:`MAX_PENETRATION`."""
        return (
            f"penetration {self.depth:.3g} D0 exceeds {MAX_PENETRATION:g} D0: {self.site} "
            "(a finer mesh, mesh.refinement > 1, resolves the contact edge better)"
        )


def sampled_penetrations(
    cell_surface: Array, gel_bottom: Array, cell_nodes: Array | None = None
) -> dict[str, float]:
    """Depth of the sampled surfaces below the glass (z = 0) and inside each other (D0).

    Parameters
    ----------
    cell_surface : ndarray, shape (k, 2)
        Points along the deformed cell surface (:func:`~confiner.results.sample_edges`,
        from its base or lower pole to its top on the axis, the cell on the left).
    gel_bottom : ndarray, shape (m, 2)
        Points along the deformed gel bottom (from the axis outwards, the gel on
        the left).
    cell_nodes : ndarray, shape (j, 2), optional
        The cell points checked against the gel (default: ``cell_surface``).

    Returns
    -------
    dict
        Depth (>= 0) for each of: the cell surface below the glass, the gel bottom
        below the glass, the cell surface inside the gel ("inside": the even-odd
        test against the gel bottom closed far above every point; the depth: the
        distance to the sampled gel bottom).

    Notes
    -----
    The gel bottom is the gel-cell pair's slave: its points are held against the
    C1 master curve built on the cell's edges (:mod:`confiner.contact._mortar`)
    and checked at its 4 quadrature points per edge (the pair's contact points).
    Against the cell's quadratic edges themselves, sampled, they reach 1.03e-3 D0
    on the coarse small model at E_cell/E_gel = 1 (the master curve is not the
    edges): that check is not part of validity.

    Examples
    --------
    >>> import numpy as np
    >>> cell = np.array([[0.5, 0.0], [0.25, -0.01], [0.0, 0.5]])
    >>> gel = np.array([[0.0, 0.6], [1.0, 0.6]])
    >>> {k: round(v, 3) for k, v in sampled_penetrations(cell, gel).items()}
    ... # doctest: +NORMALIZE_WHITESPACE
    {'the cell surface below the glass': 0.01, 'the gel bottom below the glass': 0.0,
     'the cell surface inside the gel': 0.0}
    """
    # Closed beyond the axis (r = -1), so that points on the axis are strictly inside.
    top = max(float(cell_surface[:, 1].max()), float(gel_bottom[:, 1].max())) + 1.0
    gel_outline = np.vstack(
        [gel_bottom, [[gel_bottom[-1, 0], top], [-1.0, top], [-1.0, gel_bottom[0, 1]]]]
    )
    return {
        "the cell surface below the glass": max(0.0, float(-cell_surface[:, 1].min())),
        "the gel bottom below the glass": max(0.0, float(-gel_bottom[:, 1].min())),
        "the cell surface inside the gel": _depth_inside(
            cell_surface if cell_nodes is None else cell_nodes, gel_bottom, gel_outline
        ),
    }


class _ContactPoints(Protocol):
    name: str

    def point_gaps(self, x: Array) -> Array: ...


def deepest_penetration(
    x: Array, contacts: Sequence[_ContactPoints], cell_edges: IntArray, gel_edges: IntArray
) -> Penetration:
    """The deepest penetration of a deformed state and where it is.

    Parameters
    ----------
    x : ndarray, shape (n, 2)
        Current nodal positions (D0).
    contacts : sequence
        Contact sets (``name``, ``point_gaps(x)``): the depth below zero of
        their contact points' gaps.
    cell_edges, gel_edges : ndarray of int, shape (m, 3)
        The cell surface's and the gel bottom's quadratic edges, each sampled at
        8 points per edge for :func:`sampled_penetrations` (the cell's nodes are
        checked against the gel).

    Returns
    -------
    Penetration
        Depth (D0, >= 0) and site of the deepest of all these checks.
    """
    depths = {f"the {c.name} contact points": max(0.0, -float(np.min(c.point_gaps(x))))
              for c in contacts}  # fmt: skip
    cell, gel = (sample_edges(x, e, per_edge=SAMPLES_PER_EDGE) for e in (cell_edges, gel_edges))
    # The cell's nodes against the gel: its sampled points reach 1.01e-3 D0 into the gel
    # on the coarse small model at E_cell/E_gel = 0.5 (docs/model.md, Contact).
    depths.update(sampled_penetrations(cell, gel, x[np.unique(cell_edges)]))
    site = max(depths, key=lambda k: depths[k])
    return Penetration(depths[site], site, depths=depths)
