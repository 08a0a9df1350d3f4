"""The cell's free surface as an ellipsoid (:mod:`confiner.mesh._ellipsoid`): ray
lengths, closest points and the parallel surface, against an independent minimisation
of the distance over the surface's parametrisation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize

from confiner.mesh._ellipsoid import Ellipsoid, axis_point_depth

#: The elongated hemisphere at aspect 3 (R sqrt 3, R / sqrt 3, R), centred below the
#: glass as a cap's sphere is.
ELONGATED = Ellipsoid((0.0, 0.0, -0.1), (0.5 * np.sqrt(3.0), 0.5 / np.sqrt(3.0), 0.5))


def _surface(e: Ellipsoid, u: float, v: float) -> np.ndarray:
    a = np.asarray(e.semi_axes)
    return np.asarray(e.centre) + a * np.array(
        [np.cos(u) * np.cos(v), np.sin(u) * np.cos(v), np.sin(v)]
    )


def brute_force_depth(e: Ellipsoid, p: np.ndarray) -> float:
    """min |p - x(u, v)| over the surface: a 181 x 91 grid, then Nelder-Mead from its best."""
    u, v = np.meshgrid(np.linspace(-np.pi, np.pi, 181), np.linspace(-np.pi / 2, np.pi / 2, 91))
    a = np.asarray(e.semi_axes)
    grid = np.asarray(e.centre) + a * np.stack(
        [np.cos(u) * np.cos(v), np.sin(u) * np.cos(v), np.sin(v)], axis=-1
    )
    best = np.unravel_index(np.argmin(np.linalg.norm(grid - p, axis=-1)), u.shape)
    result = minimize(
        lambda q: float(np.linalg.norm(_surface(e, *q) - p)),
        [u[best], v[best]],
        method="Nelder-Mead",
        options={"xatol": 1e-12, "fatol": 1e-15, "maxiter": 4000},
    )
    return float(result.fun)


def _shallow_points(e: Ellipsoid, n: int, depth: float, seed: int = 3) -> np.ndarray:
    """Points at most ``depth`` inside along random rays from the centre."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    s = e.ray_lengths(np.asarray(e.centre), d)
    return np.asarray(e.centre) + d * (s - depth * rng.uniform(0.0, 1.0, n))[:, None]


def test_the_closest_points_match_a_brute_force_minimisation() -> None:
    """Depths of points in the shallow band (below the smallest radius of curvature,
    0.096 here) agree with the parametrisation's minimum to 1e-9 (Nelder-Mead's
    tolerance); the normal is the gradient of the level at the closest point."""
    points = _shallow_points(ELONGATED, 12, 0.09)
    depth, normal = ELONGATED.closest_points(points)
    for p, d in zip(points, depth, strict=True):
        assert d == pytest.approx(brute_force_depth(ELONGATED, p), abs=1e-9)
    closest = points + depth[:, None] * normal
    assert np.allclose(ELONGATED.level(closest), 1.0, atol=1e-13)
    a = np.asarray(ELONGATED.semi_axes)
    gradient = (closest - np.asarray(ELONGATED.centre)) / a**2
    assert np.allclose(np.cross(gradient, normal), 0.0, atol=1e-13)
    assert np.all(np.einsum("ij,ij->i", gradient, normal) > 0.0)


def test_a_spheres_depth_is_its_radius_less_the_distance() -> None:
    sphere = Ellipsoid.sphere(0.6, centre_z=-0.2)
    points = _shallow_points(sphere, 50, 0.3)
    depth, normal = sphere.closest_points(points)
    rel = points - np.array([0.0, 0.0, -0.2])
    assert np.allclose(depth, 0.6 - np.linalg.norm(rel, axis=1), atol=1e-15)
    assert np.allclose(normal, rel / np.linalg.norm(rel, axis=1, keepdims=True), atol=1e-14)


def test_the_parallel_surface_along_rays_is_at_the_depth() -> None:
    """Newton's crossings along rays from the base's centre: at depth t to 1e-14 by the
    method's own measure and to 1e-9 by the brute force; the sphere's closed form
    (its concentric sphere) by the same measure."""
    t = 0.05
    origin = np.zeros(3)
    rng = np.random.default_rng(5)
    d = rng.normal(size=(10, 3))
    d[:, 2] = np.abs(d[:, 2])
    d[0] = [1.0, 0.0, 0.0]  # along the glass
    d[1] = [0.0, 0.0, 1.0]  # the axis
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    s = ELONGATED.parallel_ray_lengths(origin, d, t)
    points = origin + s[:, None] * d
    assert np.allclose(ELONGATED.closest_points(points)[0], t, atol=1e-14)
    for p in points[:4]:
        assert brute_force_depth(ELONGATED, p) == pytest.approx(t, abs=1e-9)
    assert points[0, 2] == 0.0 and points[1, 0] == points[1, 1] == 0.0
    cap = Ellipsoid.sphere(0.6, centre_z=-0.2)
    s = cap.parallel_ray_lengths(origin, d, t)
    assert np.allclose(cap.closest_points(origin + s[:, None] * d)[0], t, atol=1e-15)


def test_the_depth_of_a_point_on_the_axis() -> None:
    """The pole, or the side's closest point off the axis (for a z axis longer than
    another), against the brute force."""
    for e, z in ((ELONGATED, 0.0), (ELONGATED, 0.25), (Ellipsoid((0, 0, 0), (0.3, 0.4, 0.8)), 0.5)):
        expected = brute_force_depth(e, np.array([0.0, 0.0, z]))
        assert axis_point_depth(e, z) == pytest.approx(expected, abs=1e-9)


def test_points_outside_or_too_deep_are_refused() -> None:
    with pytest.raises(ValueError, match="outside"):
        ELONGATED.closest_points(np.array([[2.0, 0.0, 0.0]]))
    with pytest.raises(ValueError, match="too deep"):  # the centre: on every axis plane
        Ellipsoid((0, 0, 0), (0.3, 0.4, 0.8)).closest_points(np.array([[0.0, 0.0, 0.0]]))
    with pytest.raises(ValueError, match="semi-axes must be > 0"):
        Ellipsoid((0, 0, 0), (0.3, 0.0, 0.8))
