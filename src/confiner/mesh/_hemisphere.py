"""The hemispherical cell in 3D: the O-grid of the 2D cell swept into a cube-sphere.

The octant x, y, z >= 0 of the hemisphere of radius R is a core cube [0, a]^3 and
three shell blocks, one on each of the core's outer faces, running out to the
sphere; the outer surface is the equi-angular cube-sphere patch of that face (its
edges are arcs of great circles at equal angles). No element is degenerate: the
pole and the axis are interior to the core's and a shell's faces, and each
symmetry plane cuts the octant along the 2D O-grid (core square, two shell quads).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.mesh._grading import geometric, with_midpoints

Array = NDArray[np.float64]


def _sphere_patch(u: Array, v: Array, radius: float) -> Array:
    """Equi-angular cube-sphere patch over the face x = 1: points (.., 3) on the sphere."""
    d = np.stack([np.ones_like(u), np.tan(0.25 * np.pi * u), np.tan(0.25 * np.pi * v)], axis=-1)
    return radius * d / np.linalg.norm(d, axis=-1, keepdims=True)


def hemisphere_octant_grids(
    radius: float,
    core: int,
    shell: int,
    core_fraction: float,
    shell_ratio: float = 1.0,
    core_grading: float = 1.0,
) -> list[Array]:
    """Node grids (mid-nodes included) of the octant's four hexahedron27 blocks.

    Parameters
    ----------
    radius : float
        Sphere radius (D0).
    core : int
        Elements along each edge of the core cube (and of each shell's sphere patch).
    shell : int
        Elements across the shell, from the core to the sphere.
    core_fraction : float
        Side of the core cube as a fraction of the radius (its corner sits at
        sqrt(3) core_fraction R from the centre).
    shell_ratio : float
        Growth of the shell's element sizes from the core outwards (< 1: finer at
        the surface).
    core_grading : float
        Growth of the element sizes along the core's edges from the symmetry planes
        and the base outwards (> 1: finer at the axis, so at the pole, and at the
        base; the shells' patches take the same lines, so the blocks stay conforming).

    Returns
    -------
    list of ndarray, each (2 i + 1, 2 j + 1, 2 k + 1, 3)
        The core, then the shells on x = a, y = a and z = a; each grid's axes form a
        right-handed frame.
    """
    a = core_fraction * radius
    s = with_midpoints(geometric(core, core_grading))
    rho = with_midpoints(geometric(shell, shell_ratio))
    gx, gy, gz = np.meshgrid(s, s, s, indexing="ij")
    core_grid = a * np.stack([gx, gy, gz], axis=-1)
    U, V = np.meshgrid(s, s, indexing="ij")
    inner = np.stack([np.ones_like(U), U, V], axis=-1) * a  # on the face x = a
    outer = _sphere_patch(U, V, radius)
    # The x-shell in (rho, u, v) order: radial, then along y, then along z.
    x_shell = inner[None] + rho[:, None, None, None] * (outer - inner)[None]
    # The y and z shells are the x shell with the coordinates permuted, their grid
    # axes permuted to stay right-handed: y shell (x, rho, z), z shell (x, y, rho).
    y_shell = np.transpose(x_shell[..., [1, 0, 2]], (1, 0, 2, 3))
    z_shell = np.transpose(x_shell[..., [1, 2, 0]], (1, 2, 0, 3))
    return [core_grid, x_shell, y_shell, z_shell]


def hemisphere_to_cap(points: Array, radius: float, height: float, inner: float = 0.0) -> Array:
    """Lay a hemisphere's points on the spherical cap of the same footprint, moving
    each along its ray from the base's centre.

    The cap of height ``height`` <= ``radius`` on the footprint of radius ``radius``
    is the part above z = 0 of the sphere of radius Rc = (radius^2 + height^2) /
    (2 height) centred at (0, 0, height - Rc). A ray from the origin with unit
    direction w meets it at t(w) = -(Rc - height) w_z + sqrt((Rc - height)^2 w_z^2 +
    radius^2): ``radius`` at the rim (w_z = 0), ``height`` at the pole. A point x at
    |x| >= ``inner`` goes to s x with s = t(w) / radius, w = x / |x|: the hemisphere's
    surface lands on the cap, the base (z = 0) and the planes x = 0, y = 0 on
    themselves, and the Jacobian determinant is s^3 > 0 (s is constant along a ray).
    That scale is not smooth at the origin, so inside the ball |x| < ``inner`` it is
    t(z / inner) / radius instead, a smooth function of z alone, which meets the
    outer one on the sphere |x| = ``inner``; there the determinant is s^2 d(w t(w))/dw
    / radius at w = z / inner, > 0 because the cap's height above the glass grows as
    the ray steepens. So the map is valid everywhere, smooth inside and outside the
    ball, continuous across it.

    Examples
    --------
    >>> p = np.array([[0.0, 0.0, 0.5], [0.5, 0.0, 0.0], [0.3, 0.0, 0.4]])
    >>> q = hemisphere_to_cap(p, 0.5, 0.3, inner=0.2)
    >>> q[:2].round(12).tolist(), round(float(np.linalg.norm(q[2] - [0, 0, 0.3 - 17 / 30])), 12)
    ([[0.0, 0.0, 0.3], [0.5, 0.0, 0.0]], 0.566666666667)
    """
    if not 0.0 < height <= radius:
        raise ValueError(f"the cap's height must be in (0, {radius}], got {height!r}")
    offset = 0.5 * (radius * radius - height * height) / height  # Rc - height
    length = np.maximum(np.linalg.norm(points, axis=-1, keepdims=True), inner)
    wz = np.divide(points[..., 2:3], length, out=np.zeros_like(length), where=length > 0)
    t = -offset * wz + np.sqrt(offset * offset * wz * wz + radius * radius)
    return points * (t / radius)
