"""Shape measures against closed forms: polygon moments, Feret widths, edge blur, curvature."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("skimage")

from confiner.measure import (
    MeasureOptions,
    SyntheticCell,
    diameter_sigma_um,
    feret_diameters,
    measure_frame,
    polygon_moments,
    synthetic_image,
)


def _ellipse_polygon(a: float, b: float, angle: float, n: int = 2000) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    x, y = a * np.cos(t), b * np.sin(t)
    c, s = math.cos(angle), math.sin(angle)
    return np.stack([3 + c * x - s * y, -2 + s * x + c * y], axis=1)


def test_polygon_moments_of_an_ellipse() -> None:
    a, b, angle = 5.0, 2.0, 0.3
    area, cx, cy, cov = polygon_moments(_ellipse_polygon(a, b, angle))
    evals, evecs = np.linalg.eigh(cov)
    # Inscribed 2000-gon: relative area deficit ~ (2π/n)²/6 = 1.6e-6.
    assert area == pytest.approx(math.pi * a * b, rel=3e-6)
    assert (cx, cy) == pytest.approx((3.0, -2.0), abs=1e-9)
    # Filled ellipse: central second moments a²/4 and b²/4 along its axes.
    assert 4 * np.sqrt(evals[::-1]) == pytest.approx([2 * a, 2 * b], rel=3e-6)
    assert abs(math.atan2(evecs[1, 1], evecs[0, 1]) % math.pi - angle) < 1e-6


def test_feret_of_an_ellipse_is_its_axes() -> None:
    fmin, fmax = feret_diameters(_ellipse_polygon(5.0, 2.0, 1.1))
    assert (fmin, fmax) == pytest.approx((4.0, 10.0), rel=1e-5)


def test_synthetic_image_conserves_area() -> None:
    # Blur conserves the integral: the normalised excess intensity is the ellipse's area.
    cell = SyntheticCell(64.3, 60.8, 20.0, 12.0, 0.4)
    img = synthetic_image([cell], (128, 128), blur_px=2.0)
    area = ((img - 0.2) / 0.6).sum()
    assert area == pytest.approx(math.pi * 20 * 12, rel=2e-3)  # 8x8 sub-sampled edge pixels


@pytest.mark.parametrize("blur", [0.5, 1.5, 3.0])
@pytest.mark.parametrize("radius", [15.0, 25.0])
def test_diameter_and_blur_recovered(blur: float, radius: float) -> None:
    cells = [
        SyntheticCell(60.3, 60.7, radius),
        SyntheticCell(160, 70, radius * 1.3, radius / 1.3, 0.5),
    ]
    img = synthetic_image(cells, (140, 240), blur_px=blur, noise=0.02, illumination=0.4)
    frame = measure_frame(img, MeasureOptions())
    assert len(frame.shapes) == 2
    for shape in frame.shapes:
        # Sub-pixel edge + curvature correction: 0.13 % worst seen; 0.5 % leaves room.
        assert shape.diameter_px == pytest.approx(2 * radius, rel=5e-3)
        # Blur from the edge slope; below ~0.8 px the central-difference gradient floors it.
        assert shape.blur_px == pytest.approx(max(blur, 0.8), rel=0.2)
    disc = min(frame.shapes, key=lambda s: s.x_px)
    assert disc.feret_min_px == pytest.approx(2 * radius, rel=0.02)
    assert disc.feret_max_px == pytest.approx(2 * radius, rel=0.04)  # noise roughens the edge
    ell = max(frame.shapes, key=lambda s: s.x_px)
    assert ell.ellipse_major_px == pytest.approx(2 * radius * 1.3, rel=0.02)
    assert ell.ellipse_minor_px == pytest.approx(2 * radius / 1.3, rel=0.02)


def test_sigma_formula_is_sensible() -> None:
    # Sharp edge: one pixel of quantisation per edge, two edges.
    assert diameter_sigma_um(0.1, 0.0) == pytest.approx(0.1 * math.sqrt(2 / 12))
    # Proportional to the pixel size, growing with blur, ~linear for a blurred edge.
    assert diameter_sigma_um(0.2, 1.0) == pytest.approx(2 * diameter_sigma_um(0.1, 1.0))
    s = diameter_sigma_um(0.1, [0.0, 1.0, 2.0, 4.0, 8.0])
    assert np.all(np.diff(s) > 0)
    assert s[4] / s[3] == pytest.approx(2.0, rel=0.02)
    # A 2 px blur at 0.1 µm/px: ~1 % of a 15 µm cell, the lab's hand-measured order.
    assert 0.005 * 15 < diameter_sigma_um(0.1, 2.0) < 0.02 * 15
