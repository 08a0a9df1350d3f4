"""Segmentation and pairing options: dark cells, local threshold, user labels, focus flag."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("skimage")

from confiner._errors import ConfigError
from confiner.measure import (
    MeasureOptions,
    SegmentOptions,
    SyntheticCell,
    as_micrograph,
    measure_frame,
    measure_pair,
    synthetic_image,
)

CELLS = [SyntheticCell(60, 60, 20), SyntheticCell(170, 75, 22, 15, 0.3)]


@pytest.mark.parametrize("polarity", ["auto", "dark"])
def test_dark_cells_on_bright_background(polarity) -> None:
    # Bright field: cells darker than the background.
    img = synthetic_image(CELLS, (140, 240), background=0.8, cell_level=0.3, noise=0.02)
    frame = measure_frame(img, MeasureOptions(segment=SegmentOptions(polarity=polarity)))
    assert frame.segmentation.sign == -1
    got = sorted(s.diameter_px for s in frame.shapes)
    assert got == pytest.approx(sorted(c.diameter_px for c in CELLS), rel=5e-3)


def test_local_threshold_under_strong_uneven_illumination() -> None:
    img = synthetic_image(CELLS, (140, 240), noise=0.02, illumination=1.2)
    opts = MeasureOptions(segment=SegmentOptions(threshold="local", local_block_px=81))
    got = sorted(s.diameter_px for s in measure_frame(img, opts).shapes)
    assert got == pytest.approx(sorted(c.diameter_px for c in CELLS), rel=5e-3)


def test_user_labels_decide_cells_and_pairs() -> None:
    before = synthetic_image(CELLS, (140, 240), noise=0.02)
    moved = [CELLS[0].shifted(4, 2, 1.2), CELLS[1].shifted(4, 2, 1.1)]
    after = synthetic_image(moved, (140, 240), noise=0.02, seed=5)

    def labels(cells, order):
        lab = np.zeros((140, 240), np.int64)
        yy, xx = np.mgrid[:140, :240]
        for value, c in zip(order, cells, strict=True):  # a generous hand-drawn mask
            lab[(xx - c.x) ** 2 + (yy - c.y) ** 2 < (c.a + 4) ** 2] = value
        return lab

    # The user numbered the cells 7 and 3; the same number pairs them.
    res = measure_pair(
        as_micrograph(before, 0.1), as_micrograph(after, 0.1),
        labels=(labels(CELLS, [7, 3]), labels(moved, [7, 3])),
    )  # fmt: skip
    by_x = sorted(res.rows, key=lambda r: r["x0_um"])
    assert [r["measure_flag"] for r in by_x] == ["ok", "elongated"]  # the 22 x 15 px oval
    assert [r["cell_id"] for r in by_x] == ["7", "3"]  # the user's numbers are the ids
    for row, c, m in zip(by_x, CELLS, moved, strict=True):
        # The edge is still found on the image inside the user's (larger) mask.
        assert row["d0_um"] == pytest.approx(c.diameter_px * 0.1, rel=0.01)
        assert row["df_um"] == pytest.approx(m.diameter_px * 0.1, rel=0.01)
    assert res.drifts_px[0] == pytest.approx((4.0, 2.0), abs=0.3)
    # A label missing in the after frame: unpaired, saying so.
    lost = measure_pair(
        as_micrograph(before, 0.1), as_micrograph(after, 0.1),
        labels=(labels(CELLS, [7, 3]), labels(moved[:1], [7])),
    )  # fmt: skip
    row = next(r for r in lost.rows if r["cell_id"] == "3")
    assert row["measure_flag"] == "unpaired;elongated"  # the oval, as above
    assert row["measure_note"].endswith("; label 3 missing in the after labels")


def test_blurred_cell_flagged_out_of_focus() -> None:
    sharp = synthetic_image(CELLS, (140, 240), blur_px=1.5, noise=0.02)
    soft = synthetic_image(CELLS, (140, 240), blur_px=5.0, noise=0.02, seed=3)
    res = measure_pair(as_micrograph(sharp, 0.1), as_micrograph(soft, 0.1))
    assert {r["measure_flag"] for r in res.rows} == {"out_of_focus", "out_of_focus;elongated"}
    assert all("in the after frame" in r["measure_note"] for r in res.rows)
    # Out of focus is a warning: the curvature-corrected diameters are still given.
    assert all(r["df_um"] == pytest.approx(r["d0_um"], rel=0.02) for r in res.rows)


def test_options_validated() -> None:
    with pytest.raises(ConfigError, match="polarity 'grey'"):
        SegmentOptions(polarity="grey")  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="local_block_px 10: must be odd"):
        SegmentOptions(local_block_px=10)
    with pytest.raises(ConfigError, match="diameter 'mean'"):
        MeasureOptions(diameter="mean")  # type: ignore[arg-type]
