"""The 3D cell's free surface as an axis-aligned ellipsoid, and the surface parallel to
it inside at a normal depth t (the cortex layer's inner surface).

Every attached 3D cell's free surface lies on one: the hemisphere and the spherical
cap on a sphere centred on the z axis, the elongated cell (either of them stretched
by sqrt(aspect) along x and shrunk by it along y) on the ellipsoid with the semi-axes
(sqrt(aspect) Rc, Rc / sqrt(aspect), Rc) about the same centre; the resting sphere on
its sphere.

The depth of a point y inside (its distance to the surface) comes from the closest
point x_i = a_i^2 y_i / (a_i^2 + mu), mu the root in (-min a_i^2, 0] of
F(mu) = sum (a_i y_i / (a_i^2 + mu))^2 - 1 (Lagrange's condition; F decreases on that
interval, F(0) <= 0 inside), found by bisection. That root is the closest point's for
every point closer to the surface than the smallest principal radius of curvature
min a_i^2 / max a_i, which the cortex's thickness must stay below.

Along a ray from a point O inside, the depth is concave (the distance to the boundary
of a convex body is) and falls to 0 where the ray leaves the ellipsoid at S; its
derivative there is -n.e, n the closest point's outer normal. Newton's method from S
for depth = t therefore moves monotonically inwards, never past the root, in the
shallow band where the closest point is unique.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

#: Bisection steps for the closest point's multiplier (the interval halves each time:
#: 80 halvings take it from ~Rc^2 below double precision).
_BISECTIONS = 80
#: Newton steps allowed for a ray's crossing of the parallel surface (it converges
#: quadratically, in 3-6 steps for the cells' shapes).
_NEWTON_STEPS = 40
#: A floor for a_i^2 + mu (the bisection may reach -min a^2 exactly, where y_i = 0).
_TINY = 1e-300


@dataclass(frozen=True)
class Ellipsoid:
    """The ellipsoid sum(((x - centre) / semi_axes)^2) = 1 (lengths in D0).

    Examples
    --------
    >>> e = Ellipsoid.sphere(0.5, centre_z=-0.2)
    >>> e.is_sphere, float(e.ray_lengths(np.zeros(3), np.array([[0.0, 0.0, 1.0]]))[0])
    (True, 0.3)
    """

    centre: tuple[float, float, float]
    semi_axes: tuple[float, float, float]

    def __post_init__(self) -> None:
        if min(self.semi_axes) <= 0.0:
            raise ValueError(f"an ellipsoid's semi-axes must be > 0, got {self.semi_axes}")

    @classmethod
    def sphere(cls, radius: float, centre_z: float = 0.0) -> Ellipsoid:
        """The sphere of ``radius`` centred at (0, 0, ``centre_z``)."""
        return cls((0.0, 0.0, centre_z), (radius, radius, radius))

    def stretched(self, stretch: Array) -> Ellipsoid:
        """The image under x -> stretch * x (a diagonal map; the centre on the z axis)."""
        c, a = np.asarray(self.centre), np.asarray(self.semi_axes)
        s = np.asarray(stretch, dtype=float)
        cx, cy, cz = (float(v) for v in c * s)
        ax, ay, az = (float(v) for v in a * s)
        return Ellipsoid((cx, cy, cz), (ax, ay, az))

    @property
    def is_sphere(self) -> bool:
        """Whether all three semi-axes are equal."""
        return max(self.semi_axes) == min(self.semi_axes)

    @property
    def min_curvature_radius(self) -> float:
        """The smallest principal radius of curvature, min a_i^2 / max a_i."""
        return min(self.semi_axes) ** 2 / max(self.semi_axes)

    def level(self, points: Array) -> Array:
        """|(x - centre) / semi_axes|: 1 on the surface, below it inside."""
        scaled = (points - np.asarray(self.centre)) / np.asarray(self.semi_axes)
        return np.linalg.norm(scaled, axis=-1)

    def ray_lengths(self, origin: Array, directions: Array, shrink: float = 0.0) -> Array:
        """Where rays from ``origin`` (inside) along unit ``directions`` (rows) leave it.

        ``shrink`` > 0 asks for the sphere of radius R - shrink instead (spheres only:
        the parallel surface of a sphere is its concentric sphere).
        """
        a = np.asarray(self.semi_axes) - shrink
        d = (np.asarray(origin) - np.asarray(self.centre)) / a
        e = directions / a
        quad = np.einsum("ij,ij->i", e, e)
        half = e @ d
        return (-half + np.sqrt(half * half - quad * (d @ d - 1.0))) / quad

    def closest_points(self, points: Array) -> tuple[Array, Array]:
        """The depth of each point inside (rows) and its closest point's outer unit normal.

        Valid for points closer to the surface than :attr:`min_curvature_radius`.

        Raises
        ------
        ValueError
            For a point outside the ellipsoid, or one whose closest point is not
            Lagrange's root in (-min a^2, 0] (a point too deep inside).
        """
        a = np.asarray(self.semi_axes)
        y = np.abs(points - np.asarray(self.centre))  # the first octant, by symmetry
        a2 = a * a
        if np.any(np.sum((y / a) ** 2, axis=1) > 1.0 + 1e-12):
            raise ValueError("a point lies outside the ellipsoid")
        lo = np.full(len(y), -a2.min())
        hi = np.zeros(len(y))
        for _ in range(_BISECTIONS):
            mid = 0.5 * (lo + hi)
            terms = (a * y) / np.maximum(a2 + mid[:, None], _TINY)  # 0 where y_i = 0
            above = np.sum(terms * terms, axis=1) > 1.0
            lo = np.where(above, mid, lo)
            hi = np.where(above, hi, mid)
        mu = 0.5 * (lo + hi)
        x = a2 * y / np.maximum(a2 + mu[:, None], _TINY)
        misfit = np.abs(np.sum((x / a) ** 2, axis=1) - 1.0)
        if np.any(misfit > 1e-10):
            raise ValueError("a point lies too deep inside the ellipsoid for its closest point")
        normal = x / a2
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        sign = np.where(points - np.asarray(self.centre) < 0.0, -1.0, 1.0)
        return np.linalg.norm(x - y, axis=1), normal * sign

    def parallel_ray_lengths(self, origin: Array, directions: Array, depth: float) -> Array:
        """Where rays from ``origin`` along unit ``directions`` cross the surface parallel
        to this one at the normal ``depth`` inside (closed form for a sphere; Newton's
        method from the outer crossing otherwise, see the module's notes).

        Raises
        ------
        ValueError
            If a ray's Newton iteration does not converge, or ends behind ``origin``
            (the origin is not deeper than ``depth``).
        """
        if self.is_sphere:
            return self.ray_lengths(origin, directions, shrink=depth)
        s = self.ray_lengths(origin, directions)
        scale = max(self.semi_axes)
        for _ in range(_NEWTON_STEPS):
            here, normal = self.closest_points(origin + s[:, None] * directions)
            excess = here - depth
            s = s + excess / np.einsum("ij,ij->i", normal, directions)
            if np.all(np.abs(excess) < 1e-14 * scale):
                break
        else:
            raise ValueError(f"the surface parallel at depth {depth} was not found on every ray")
        if np.any(s <= 0.0):
            raise ValueError(f"the origin is not deeper than {depth} inside the ellipsoid")
        return s


def axis_point_depth(ellipsoid: Ellipsoid, z: float) -> float:
    """The distance from the point (0, 0, ``z``) on the axis (inside) to the surface.

    The closest points are a pole (distance a_z - |z - z_c|) or, for each of the other
    axes i, the point of Lagrange's condition with mu = -a_i^2, where it lies on the
    surface: q_z = o a_z^2 / (a_z^2 - a_i^2), o = z - z_c.

    Examples
    --------
    >>> round(axis_point_depth(Ellipsoid((0.0, 0.0, 0.0), (0.8, 0.3, 0.5)), 0.0), 12)
    0.3
    """
    ax, ay, az = ellipsoid.semi_axes
    o = z - ellipsoid.centre[2]
    best = az - abs(o)
    for ai in (ax, ay):
        if ai == az:
            continue
        qz = o * az * az / (az * az - ai * ai)
        if abs(qz) <= az:
            qi = ai * np.sqrt(1.0 - (qz / az) ** 2)
            best = min(best, float(np.hypot(qi, qz - o)))
    return float(best)
