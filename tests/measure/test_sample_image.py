"""scikit-image's shipped ``cell`` image: a documented expected diameter."""

from __future__ import annotations

import pytest

data = pytest.importorskip("skimage.data")

from confiner.measure import MeasureOptions, as_micrograph, measure_frame  # noqa: E402

#: skimage.data.cell(): a quantitative-phase image of one cell in saline, 0.107 µm/px
#: (its docstring). Our area-equivalent diameter, measured once and documented in
#: docs/measuring_images.md: 125.0 px = 13.37 µm, Feret 123.2-127.1 px, edge blur 4.8 px.
EXPECTED_D_UM = 13.37
PIXEL_UM = 0.107


def test_sample_cell_diameter() -> None:
    try:
        image = data.cell()
    except Exception as exc:  # pragma: no cover - only without the bundled file
        pytest.skip(f"skimage.data.cell() not available offline: {exc}")
    frame = measure_frame(as_micrograph(image, PIXEL_UM).frames[0], MeasureOptions())
    assert len(frame.shapes) == 1  # the banding background gives no false cell
    cell = frame.shapes[0]
    # Regression at 0.5 %: a change of method that moves it must update the docs.
    assert cell.diameter_px * PIXEL_UM == pytest.approx(EXPECTED_D_UM, rel=5e-3)
    # Independent checks: round (Feret ratio), and a plain Otsu on the smoothed image
    # (pixel count) within 3 % (Otsu sits higher on the edge: 121.6 px).
    assert cell.feret_min_px / cell.feret_max_px > 0.95
    from scipy import ndimage as ndi
    from skimage.filters import gaussian, threshold_otsu

    smooth = gaussian(image.astype(float), 2)
    lab, _ = ndi.label(smooth > threshold_otsu(smooth))
    area = max((lab == k).sum() for k in range(1, lab.max() + 1))
    assert 2 * (area / 3.141592653589793) ** 0.5 == pytest.approx(cell.diameter_px, rel=0.03)
    assert not cell.touches_border and not cell.neighbours
