"""The hemispherical cell in 3D: the O-grid of the 2D cell swept into a cube-sphere.

The octant x, y, z >= 0 of the hemisphere of radius R is a core cube [0, a]^3 and
three shell blocks, one on each of the core's outer faces, running out to the
sphere; the outer surface is the equi-angular cube-sphere patch of that face (its
edges are arcs of great circles at equal angles). No element is degenerate: the
pole and the axis are interior to the core's and a shell's faces, and each
symmetry plane cuts the octant along the 2D O-grid (core square, two shell quads).

The shells on x = a and y = a meet the glass along the bonded rim. With one element
at the rim its 90-degree edge must open towards 180 degrees when a soft cell's flank
rolls onto the glass, and the element degenerates first (the 2D model met the same
limit). ``rim_split`` cuts the corner of those shells' cross-section, as the 2D
O-grid's lower region is cut: two triangles along the line from the rim to the
opposite corner, each split into three quads through its centre, swept around the
rim. The rim is then shared by two elements of about 40 and 50 degrees.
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
    rim_split: int = 0,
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
    rim_split : int
        0: each shell one block. An even k >= 2: the k x k elements of the x and y
        shells' cross-section at the bonded rim (the outer k across the shell, the
        lowest k up the patch; k <= ``shell`` and k <= ``core``) are remeshed as six
        blocks sharing the rim (:func:`rim_corner_blocks`); the rest of those shells
        stays structured, so the blocks conform to the core and the z shell as before.

    Returns
    -------
    list of ndarray, each (2 i + 1, 2 j + 1, 2 k + 1, 3)
        The core, then the shells on x = a, y = a and z = a (with ``rim_split``, the
        x shell's blocks, then the y shell's, then the z shell); each grid's axes
        form a right-handed frame.
    """
    if rim_split and not (2 <= rim_split <= min(core, shell) and rim_split % 2 == 0):
        raise ValueError(
            "rim_split must be 0 or an even number from 2 to min(core, shell) = "
            f"{min(core, shell)}, got {rim_split}"
        )
    a = core_fraction * radius
    s = with_midpoints(geometric(core, core_grading))
    rho = with_midpoints(geometric(shell, shell_ratio))
    gx, gy, gz = np.meshgrid(s, s, s, indexing="ij")
    core_grid = a * np.stack([gx, gy, gz], axis=-1)
    U, V = np.meshgrid(s, s, indexing="ij")
    # The x-shell in (rho, u, v) order: radial, then along y, then along z.
    x_shell = _x_shell_points(rho[:, None, None], U[None], V[None], a, radius)
    # The y and z shells are the x shell with the coordinates permuted, their grid
    # axes permuted to stay right-handed: y shell (x, rho, z), z shell (x, y, rho).
    z_shell = np.transpose(x_shell[..., [1, 2, 0]], (1, 2, 0, 3))
    x_blocks = _split_x_shell(rho, s, a, radius, rim_split) if rim_split else [x_shell]
    y_blocks = [np.transpose(b[..., [1, 0, 2]], (1, 0, 2, 3)) for b in x_blocks]
    return [core_grid, *x_blocks, *y_blocks, z_shell]


def _x_shell_points(rho: Array, u: Array, v: Array, a: float, radius: float) -> Array:
    """The x shell's map (rho, u, v) -> x: from the core's face x = a (rho = 0) out
    to the sphere patch (rho = 1), linear in rho. Arrays broadcast together."""
    inner = np.stack([np.ones_like(u), u, v], axis=-1) * a
    outer = _sphere_patch(u, v, radius)
    return inner + rho[..., None] * (outer - inner)


def _split_x_shell(rho: Array, s: Array, a: float, radius: float, k: int) -> list[Array]:
    """The x shell's blocks with its rim corner split (grids in (rho, u, v) order)."""
    n2, k2 = len(rho) - 1, 2 * k
    blocks_2d = []
    if n2 > k2:  # inside the corner: the shell's inner layers, the whole patch
        blocks_2d.append(np.stack(np.meshgrid(rho[: n2 - k2 + 1], s, indexing="ij"), axis=-1))
    if len(s) - 1 > k2:  # above the corner: its layers, the rest of the patch
        blocks_2d.append(np.stack(np.meshgrid(rho[n2 - k2 :], s[k2:], indexing="ij"), axis=-1))
    blocks_2d += rim_corner_blocks(rho[n2 - k2 :], s[: k2 + 1])
    grids = []
    for b in blocks_2d:  # sweep each (rho, v) block along u: axes (rho-ish, u, v-ish)
        r = b[:, None, :, 0] * np.ones((1, len(s), 1))
        v = b[:, None, :, 1] * np.ones((1, len(s), 1))
        u = np.broadcast_to(s[None, :, None], r.shape)
        grids.append(_x_shell_points(r, u, v, a, radius))
    return grids


def _coons(bottom: Array, right: Array, top: Array, left: Array) -> Array:
    """Discrete Coons patch of four node rows: bottom and top (N, 2) left to right,
    left and right (M, 2) bottom to top, corners shared; blended by node index."""
    xi = np.linspace(0.0, 1.0, len(bottom))[:, None, None]
    eta = np.linspace(0.0, 1.0, len(left))[None, :, None]
    return (
        (1 - eta) * bottom[:, None]
        + eta * top[:, None]
        + (1 - xi) * left[None]
        + xi * right[None]
        - (
            (1 - xi) * (1 - eta) * bottom[0]
            + xi * (1 - eta) * bottom[-1]
            + (1 - xi) * eta * top[0]
            + xi * eta * top[-1]
        )
    )


def _segment(p: Array, q: Array, n_elements: int) -> Array:
    """Nodes (mid-nodes included) of ``n_elements`` equal elements from p to q."""
    t = np.linspace(0.0, 1.0, 2 * n_elements + 1)[:, None]
    return p + t * (q - p)


def rim_corner_blocks(rho: Array, v: Array) -> list[Array]:
    """Six quad9 node grids in the (rho, v) plane that fill the corner rectangle
    ``rho`` x ``v`` (node values, mid-nodes included, an even number k of elements
    each) with its corner C = (rho[-1], v[0]) (the rim) shared by two blocks.

    The rectangle B C A F (B = (rho[0], v[0]), A = (rho[-1], v[-1]), F = (rho[0],
    v[-1])) is cut along the diagonal C F; each triangle is split into three quads
    through its centroid and the nodes halfway along its sides (p = k / 2 elements
    from each end), so each block is p x p elements and the rectangle's four sides
    keep their k elements at the given nodes (the blocks conform to the structured
    grid around them). The triangle B C F: B-m1-G1-m3, m1-C-m2-G1, G1-m2-F-m3; the
    triangle C A F: C-m4-G2-m2, m4-A-m5-G2, G2-m5-F-m2. Each grid is (2 p + 1,
    2 p + 1, 2) and counter-clockwise. (An odd k, cut after ceil(k / 2) elements,
    puts the centroid on the line m1 m3: the blocks tangle.)

    Examples
    --------
    >>> grid = np.linspace(0.0, 1.0, 5)
    >>> [b.shape for b in rim_corner_blocks(grid, grid)]
    [(3, 3, 2), (3, 3, 2), (3, 3, 2), (3, 3, 2), (3, 3, 2), (3, 3, 2)]
    """
    k = (len(rho) - 1) // 2
    if len(v) != len(rho) or k < 2 or k % 2:
        raise ValueError("the corner needs the same even number k >= 2 of elements on both sides")
    p = k // 2
    h = 2 * p  # the grid index halfway along a side
    base = np.column_stack([rho, np.full_like(rho, v[0])])  # B -> C
    arc = np.column_stack([np.full_like(v, rho[-1]), v])  # C -> A
    inner = np.column_stack([np.full_like(v, rho[0]), v])  # B -> F
    upper = np.column_stack([rho, np.full_like(rho, v[-1])])  # F -> A
    B, C, A, F = base[0], base[-1], arc[-1], inner[-1]
    m1, m3, m4, m5 = base[h], inner[h], arc[h], upper[h]
    diagonal = _segment(C, F, k)  # C -> m2 -> F
    m2 = diagonal[h]
    G1 = (B + C + F) / 3.0
    G2 = (C + A + F) / 3.0
    return [
        _coons(base[: h + 1], _segment(m1, G1, p), _segment(m3, G1, p), inner[: h + 1]),
        _coons(base[h:], diagonal[: h + 1], _segment(G1, m2, p), _segment(m1, G1, p)),
        _coons(_segment(G1, m2, p), diagonal[h:], inner[h:], _segment(G1, m3, p)),
        _coons(arc[: h + 1], _segment(m4, G2, p), _segment(m2, G2, p), diagonal[: h + 1]),
        _coons(arc[h:], upper[h:][::-1], _segment(G2, m5, p), _segment(m4, G2, p)),
        _coons(_segment(G2, m5, p), upper[: h + 1][::-1], diagonal[h:], _segment(G2, m2, p)),
    ]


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
