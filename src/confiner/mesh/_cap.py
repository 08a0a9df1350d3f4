"""The attached cell as a spherical cap of measured height (``geometry.cell_height``).

A cap of height h0 on a footprint of diameter D0 = 1 (footprint radius a = 0.5) is
the part above the glass of a sphere of radius R = (a^2 + h0^2) / (2 h0) whose centre
lies R - h0 below the glass; its contact angle with the glass is
theta = 2 atan(h0 / a) = 2 atan(2 h0). h0 = 0.5 is the hemisphere.

The mesh is the hemisphere's O-grid (``_confiner_mesh._cell_blocks``: a core, an
upper shell and a lower region of six quads around the base corner) laid on the
cap: the same blocks and element counts, the arcs on the cap's circle (the corner
points of the blocks at the same fractions of the arc length from the base corner
to the top), the core corner K moved with the height.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.mesh._block import Block, arc, block_cells, line, merge_blocks, transfinite_block
from confiner.mesh._confiner_mesh import (
    CELL_RADIUS,
    CellMesh,
    MeshSpec,
    _counter_clockwise,
    register_cell_shape,
)
from confiner.mesh._grading import geometric

Array = NDArray[np.float64]

#: The hemisphere's height / D0 (the largest cap).
HEMISPHERE_HEIGHT = CELL_RADIUS
#: The flattest cap the layout is made for (h0 / D0).
MIN_CAP_HEIGHT = 0.2
#: The core corner K at MIN_CAP_HEIGHT, as fractions of the core side (r, z); it
#: moves linearly in h0 to (1, 1) at the hemisphere. Chosen by the smallest and the
#: largest corner angle at h0 = 0.2 (20.7 and 157.1 degrees on the default preset;
#: keeping the hemisphere's K, the core scaled with h0, gives 15.7 and 163.6).
_K_AT_MIN_HEIGHT = (0.8727, 0.3636)


def cap_radius(height: float) -> float:
    """Radius of the cap's sphere / D0: (a^2 + h0^2) / (2 h0), a = 0.5.

    Examples
    --------
    >>> cap_radius(0.5), round(cap_radius(0.2), 4)
    (0.5, 0.725)
    """
    a = CELL_RADIUS
    return (a * a + height * height) / (2.0 * height)


def contact_angle(height: float) -> float:
    """The cap's contact angle with the glass in radians: 2 atan(2 h0).

    Examples
    --------
    >>> [round(float(np.degrees(contact_angle(h))), 2) for h in (0.5, 0.3, 0.2)]
    [90.0, 61.93, 43.6]
    """
    return float(2.0 * np.arctan(height / CELL_RADIUS))


def cap_volume(height: float, kinematics: str = "axisymmetric") -> float:
    """Volume of the cap / D0^3 (axisymmetric) or area of the half segment / D0^2.

    Axisymmetric: pi h0 (3 a^2 + h0^2) / 6. Plane strain: half the circular segment,
    (R^2 (pi/2 - psi0) - a (R - h0)) / 2 with sin psi0 = (R - h0) / R (the model is
    the half x >= 0).

    Examples
    --------
    >>> round(cap_volume(0.5) / (2 / 3 * np.pi * 0.125), 12)
    1.0
    >>> round(cap_volume(0.5, "plane_strain") / (np.pi * 0.25 / 4), 12)
    1.0
    """
    a, h = CELL_RADIUS, height
    if kinematics == "axisymmetric":
        return float(np.pi * h * (3 * a * a + h * h) / 6.0)
    R = cap_radius(h)
    psi0 = np.arcsin((R - h) / R)
    return float(0.5 * (R * R * (0.5 * np.pi - psi0) - a * (R - h)))


def _check_height(height: float) -> None:
    if not 0.0 < height <= HEMISPHERE_HEIGHT:
        raise ValueError(
            f"a spherical cap's height must be in (0, {HEMISPHERE_HEIGHT:g}] D0, got {height!r}"
        )


def cap_blocks(spec: MeshSpec, height: float) -> list[Block]:
    """The hemisphere's seven blocks laid on the cap of height ``height`` (D0).

    At ``height = 0.5`` these are the hemisphere's blocks (node coordinates equal to
    round-off, a test checks).
    """
    _check_height(height)
    a = CELL_RADIUS
    R = cap_radius(height)
    zc = height - R  # the sphere's centre, on the axis below the glass
    psi0 = float(np.arctan2(-zc, a))  # polar angle of the base corner about the centre
    centre = (0.0, zc)
    s = (HEMISPHERE_HEIGHT - height) / (HEMISPHERE_HEIGHT - MIN_CAP_HEIGHT)
    side = spec.core_fraction * a
    kx = side * (1.0 + s * (_K_AT_MIN_HEIGHT[0] - 1.0))
    kz = side * (1.0 + s * (_K_AT_MIN_HEIGHT[1] - 1.0))

    def angle(t: float) -> float:
        """Polar angle about the centre at arc-length fraction t from the base corner."""
        return psi0 + t * (0.5 * np.pi - psi0)

    def on_arc(t: float) -> tuple[float, float]:
        return (R * np.cos(angle(t)), zc + R * np.sin(angle(t)))

    n, m = spec.cell_shell, spec.cell_core
    origin, A0, C, K = (0.0, 0.0), (kx, 0.0), (a, 0.0), (kx, kz)
    Q, m4 = on_arc(0.5), on_arc(0.25)

    def mid(p: tuple[float, float], q: tuple[float, float]) -> tuple[float, float]:
        return (0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]))

    def centroid(*pts: tuple[float, float]) -> tuple[float, float]:
        return (sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts))

    m1, m2, m3, m5 = mid(A0, C), mid(C, K), mid(K, A0), mid(Q, K)
    G1 = centroid(A0, C, K)
    G2 = centroid(C, Q, K, m4)
    u_n = geometric(n, 1.0)

    def quad(p0, p1, p2, p3, bottom=None):
        return transfinite_block(
            bottom or line(p0, p1), line(p1, p2), line(p3, p2), line(p0, p3), u_n, u_n
        )

    lower = [
        quad(A0, m1, G1, m3),
        quad(m1, C, m2, G1),
        quad(G1, m2, K, m3),
        quad(C, m4, G2, m2, bottom=arc(centre, R, angle(0.0), angle(0.25))),
        quad(m4, Q, m5, G2, bottom=arc(centre, R, angle(0.25), angle(0.5))),
        quad(G2, m5, K, m2),
    ]
    core = transfinite_block(
        line(origin, A0),
        line(A0, K),
        line((0, kz), K),
        line(origin, (0, kz)),
        geometric(m, 1.0),
        geometric(2 * n, 1.0),
    )
    upper = transfinite_block(
        line((0, kz), K),
        line(K, Q),
        arc(centre, R, 0.5 * np.pi, angle(0.5)),
        line((0, kz), (0, height)),
        geometric(m, 1.0),
        geometric(2 * n, 1.0),
    )
    return [core, upper, *lower]


@register_cell_shape("spherical_cap")
def spherical_cap(spec: MeshSpec, height: float = HEMISPHERE_HEIGHT) -> CellMesh:
    """A spherical cap of height ``height`` (D0) on a footprint of diameter 1 on the glass.

    The attached cell of ``geometry.cell_height < 0.5`` (:func:`cell_shape_for`).
    The surface runs from the base corner (0.5, 0) to the top (0, height).

    Examples
    --------
    >>> from confiner.mesh import MESH_PRESETS
    >>> cap = spherical_cap(MESH_PRESETS["coarse"], 0.25)
    >>> cap.top, cap.points[cap.surface[0]].tolist(), cap.points[cap.surface[-1]].tolist()
    (0.25, [0.5, 0.0], [0.0, 0.25])
    """
    blocks = cap_blocks(spec, height)
    points, grids = merge_blocks(blocks)
    cells = _counter_clockwise(points, np.concatenate([block_cells(g) for g in grids]))
    R = cap_radius(height)
    zc = height - R
    on_arc = np.flatnonzero(np.abs(np.hypot(points[:, 0], points[:, 1] - zc) - R) < 1e-9)
    on_arc = on_arc[points[on_arc, 1] > -1e-12]
    surface = on_arc[np.argsort(np.arctan2(points[on_arc, 1] - zc, points[on_arc, 0]))]
    on_base = np.flatnonzero(np.abs(points[:, 1]) < 1e-12)
    base = on_base[np.argsort(points[on_base, 0])]
    on_axis = np.flatnonzero(np.abs(points[:, 0]) < 1e-12)
    axis = on_axis[np.argsort(points[on_axis, 1])]
    return CellMesh(points, cells, surface, base, axis, top=float(height))


def cell_shape_for(cell_shape: str, cell_height: float) -> tuple[str, dict[str, float]]:
    """The registered builder and its parameters for a configured cell.

    ``geometry.cell_shape = "attached_hemisphere"`` with ``geometry.cell_height``
    below 0.5 is meshed by ``"spherical_cap"``; at 0.5 by the hemisphere's own
    builder (today's mesh, bit for bit). Another shape takes no height.

    Examples
    --------
    >>> cell_shape_for("attached_hemisphere", 0.3)
    ('spherical_cap', {'height': 0.3})
    >>> cell_shape_for("attached_hemisphere", 0.5)
    ('attached_hemisphere', {})
    """
    if cell_height == HEMISPHERE_HEIGHT:
        return cell_shape, {}
    if cell_shape != "attached_hemisphere":
        raise ValueError(
            f"cell_height = {cell_height!r} applies to the attached cell only, "
            f"not to {cell_shape!r}; leave it at {HEMISPHERE_HEIGHT:g}"
        )
    _check_height(cell_height)
    return "spherical_cap", {"height": float(cell_height)}
