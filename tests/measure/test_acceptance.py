"""Issue 19's acceptance: a synthetic pair with known diameters, 5 px drift, a touching
pair and a border cell; every D0 and Df within 1 %, correct pairs, the right flags."""

from __future__ import annotations

import math

import numpy as np
import pytest

pytest.importorskip("skimage")

from confiner.measure import as_micrograph, measure_pair, measure_stack
from tests.measure import _scene


@pytest.fixture(scope="module")
def result():
    before, after = _scene.images()
    p = _scene.PIXEL_UM
    return measure_pair(as_micrograph(before, p), as_micrograph(after, p))


def _true_cell(row: dict) -> str:
    """The scene cell nearest to a row's before centroid."""
    x, y = row["x0_um"] / _scene.PIXEL_UM, row["y0_um"] / _scene.PIXEL_UM
    return min(
        _scene.BEFORE,
        key=lambda n: math.hypot(_scene.BEFORE[n][0].x - x, _scene.BEFORE[n][0].y - y),
    )


def test_every_cell_found_once_and_paired(result) -> None:
    names = [_true_cell(r) for r in result.rows]
    assert sorted(names) == sorted(_scene.BEFORE)  # one row per cell, no spurious ones
    after = _scene.after_cells()
    p = _scene.PIXEL_UM
    for row, name in zip(result.rows, names, strict=True):
        cell = _scene.BEFORE[name][0]
        # The row's after centroid is this cell's, moved by the drift (the border
        # cell's centroid is that of its visible part, the pair's is cut at the
        # watershed line, 0.4 px seen).
        tol = {"border": 6.0, "pair_left": 0.6, "pair_right": 0.6}.get(name, 0.3)
        assert row["x0_um"] / p == pytest.approx(cell.x, abs=tol)
        assert row["xf_um"] / p == pytest.approx(after[name].x, abs=tol)
        assert row["yf_um"] / p == pytest.approx(after[name].y, abs=tol)
    # Drift recovered to 0.1 px (median of the pairs' displacements).
    assert result.drifts_px[0] == pytest.approx(_scene.DRIFT, abs=0.1)


def test_diameters_within_one_percent(result) -> None:
    p = _scene.PIXEL_UM
    after = _scene.after_cells()
    worst = 0.0
    for row in result.rows:
        name = _true_cell(row)
        if name == "border":
            continue
        d0 = _scene.BEFORE[name][0].diameter_px * p
        df = after[name].diameter_px * p
        assert d0 >= 30 * p  # every cell of the scene is >= 30 px across
        err = max(abs(row["d0_um"] / d0 - 1), abs(row["df_um"] / df - 1))
        worst = max(worst, err)
        assert err < 0.01, (name, row["d0_um"], d0, row["df_um"], df)
        # The stated uncertainty covers the actual error (it is not an understatement).
        assert abs(row["d0_um"] - d0) < 2 * row["sigma_d_um"]
        assert abs(row["df_um"] - df) < 2 * row["sigma_d_um"]
    assert worst < 0.01


def test_touching_pair_and_border_cell_flagged(result) -> None:
    by_name = {_true_cell(r): r for r in result.rows}
    for name in ("pair_left", "pair_right"):
        assert by_name[name]["measure_flag"] == "touching"
        other = by_name["pair_right" if name == "pair_left" else "pair_left"]["cell_id"]
        assert f"touches cell {other} in the before frame" in by_name[name]["measure_note"]
    border = by_name["border"]
    assert border["measure_flag"] == "border"
    assert "image border" in border["measure_note"]
    # A truncated cell gives no diameters to identify (empty -> invalid_input there).
    assert math.isnan(border["d0_um"]) and math.isnan(border["df_um"])
    # The oval cell (26 x 16 px, aspect 1.63) is flagged: read by one diameter it
    # misses the elongation's correction (--diameter axes gives identify its axes).
    oval = by_name["ellipse"]
    assert oval["measure_flag"] == "elongated"
    assert (
        "moment-ellipse aspect 1.6" in oval["measure_note"]
        and "--diameter axes" in oval["measure_note"]
    )
    named = ("pair_left", "pair_right", "border", "ellipse")
    others = [r for n, r in by_name.items() if n not in named]
    assert all(r["measure_flag"] == "ok" and r["measure_note"] == "" for r in others)


def test_unpaired_cell_is_flagged() -> None:
    from confiner.measure import SyntheticCell, synthetic_image

    cells = [SyntheticCell(60, 60, 20), SyntheticCell(180, 80, 20)]
    before = synthetic_image(cells, (160, 260), noise=0.02)
    after = synthetic_image([cells[0].shifted(5, 0, 1.2)], (160, 260), noise=0.02, seed=3)
    res = measure_pair(as_micrograph(before, 0.1), as_micrograph(after, 0.1))
    flags = {r["cell_id"]: r["measure_flag"] for r in res.rows}
    assert flags == {"1": "ok", "2": "unpaired"}
    lost = res.rows[1]
    assert math.isnan(lost["df_um"]) and lost["d0_um"] == pytest.approx(4.0, rel=0.01)
    assert "no cell in the after frame" in lost["measure_note"]


def test_stack_gives_one_series_per_cell() -> None:
    from confiner.measure import SyntheticCell, synthetic_image

    cells = [SyntheticCell(60, 60, 18), SyntheticCell(170, 90, 22)]
    lams = [1.0, 1.1, 1.2, 1.3]
    frames = [
        synthetic_image([c.shifted(2 * k, -k, lam) for c in cells], (160, 260), noise=0.02, seed=k)
        for k, lam in enumerate(lams)
    ]
    res = measure_stack(as_micrograph(np.stack(frames), 0.1, frame_interval_s=30.0))
    assert [(r["cell_id"], r["frame"]) for r in res.rows] == [
        (c, k) for k in (1, 2, 3) for c in ("1", "2")
    ]
    for row in res.rows:
        cell = cells[int(row["cell_id"]) - 1]
        assert row["d0_um"] == pytest.approx(cell.diameter_px * 0.1, rel=0.01)
        assert row["df_um"] == pytest.approx(cell.diameter_px * 0.1 * lams[row["frame"]], rel=0.01)
        assert row["time_s"] == 30.0 * row["frame"]
