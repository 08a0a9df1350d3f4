"""Examples double as tests: import each and check its key numbers."""

import importlib.util
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_basic_simulation() -> None:
    ex = _load("basic_simulation")
    assert ex.result.status == "converged"
    # softer than the gel: wider than the E_cell = E_gel case (1.091), narrower than 0.3 (~1.25)
    assert 1.11 < ex.result.lambda_d < 1.25
    assert ex.result.lambda_d == pytest.approx(
        float(ex.summary.split("lambda_d = ")[1][:6]), abs=1e-4
    )


def test_identify_experiment() -> None:
    ex = _load("identify_experiment")
    status = dict(zip(ex.results["cell_id"], ex.results["status"], strict=True))
    assert status["t5"] == "invalid_input: df_um missing or not a number"
    assert all(s == "ok" for k, s in status.items() if k != "t5")
    ok = ex.results[ex.results["status"] == "ok"]
    # Same gel, wider cell -> softer; E_cell scales with E_gel at fixed lambda_d.
    e = dict(zip(ok["cell_id"], ok["e_cell_pa"], strict=True))
    assert e["t1"] < e["c1"] and e["t2"] < e["c2"]
    assert (ok["e_cell_low_pa"] < ok["e_cell_pa"]).all()
    assert (ok["e_cell_pa"] < ok["e_cell_high_pa"]).all()
    assert {r.group for r in ex.adaptation} == {"control", "treated"}


def test_measure_images() -> None:
    pytest.importorskip("skimage")
    ex = _load("measure_images")
    flags = dict(zip(ex.results["cell_id"], ex.results["measure_flag"], strict=True))
    assert flags == {"1": "ok", "2": "elongated", "3": "touching", "4": "touching", "5": "border"}
    ok = ex.results[ex.results["measure_flag"] != "border"]
    for cid, (cell, lam) in zip(["1", "2", "3", "4"], ex.CELLS, strict=False):
        row = ok[ok["cell_id"] == cid].iloc[0]
        # Issue 19's acceptance: within 1 % of the drawn diameters.
        assert row["d0_um"] == pytest.approx(cell.diameter_px * ex.PIXEL_UM, rel=0.01)
        assert row["df_um"] == pytest.approx(cell.diameter_px * lam * ex.PIXEL_UM, rel=0.01)
    assert (ok["status"] == "ok").all()
    assert ex.results.loc[ex.results["cell_id"] == "5", "status"].item().startswith("invalid")
    # By its axes the oval cell is corrected for its elongation: a smaller round-cell
    # widening, so a stiffer cell than its one-diameter reading; the round ones agree.
    by_id = ex.axes_results.set_index("cell_id")
    one = ex.results.set_index("cell_id")
    assert by_id.loc["2", "status"] == "ok" and by_id.loc["2", "elongation_factor"] > 1.0
    assert by_id.loc["2", "e_cell_pa"] > one.loc["2", "e_cell_pa"]
    assert by_id.loc["1", "e_cell_pa"] == pytest.approx(one.loc["1", "e_cell_pa"], rel=0.01)


def test_two_region_cell() -> None:
    ex = _load("two_region_cell")
    assert ex.result.status == "converged", ex.result.reason
    assert set(ex.mesh.cell_regions) == {"cortex", "interior"}
    assert len(ex.mesh.regions["cortex"]) > 0 and len(ex.mesh.regions["interior"]) > 0
    # A 0.2 E_gel interior widens more than a homogeneous cell of E_gel (1.09 on this
    # model) even inside a 5 E_gel cortex ring. It loses some volume: at nu = 0.49 its
    # bulk modulus is only 3.3 E_gel (measured V/V0 = 0.93).
    assert 1.1 < ex.result.lambda_d < 1.3
    assert 0.85 < ex.result.volume_ratio < 1.0
    assert ex.result.lambda_d == pytest.approx(float(ex.summary.split("= ")[1][:6]), abs=1e-4)
