"""Batch identification from files: formats, bad rows, provenance, column mapping."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from confiner.identify import MeasurementTableError, identify_file, read_measurements, read_results
from confiner.identify._batch import file_sha256
from tests.identification._analytic import analytic_curve, lam

CSV = """cell_id,d0_um,df_um,e_gel_kpa,group,sigma_d_um,comment
a,15,{df_a},5,ctrl,0.2,fine
b,15,abc,5,ctrl,0.2,text in a number column
c,15,{df_c},10,drug,,empty sigma means none
d,0,18,5,drug,0.2,zero diameter
e,15,{df_soft},5,drug,0.2,too soft for the table
"""


@pytest.fixture(scope="module")
def curve():
    return analytic_curve(per_decade=12)


@pytest.fixture
def csv_file(tmp_path):
    path = tmp_path / "cells.csv"
    path.write_text(CSV.format(df_a=15 * lam(0.2), df_c=15 * lam(0.05), df_soft=15 * lam(0.001)))
    return path


def test_every_row_gets_a_status_and_input_columns_are_kept(csv_file, tmp_path, curve):
    out = tmp_path / "res.csv"
    frame, report = identify_file(csv_file, out, curve=curve)
    assert list(frame["status"]) == [
        "ok",
        "invalid_input: df_um missing or not a number",
        "ok",
        "invalid_input: d0_um must be > 0",
        "out_of_range",
    ]
    assert report.counts == {"ok": 2, "invalid_input": 2, "out_of_range": 1}
    back = pd.read_csv(out)  # one header line: opens without options
    assert list(back.columns[:7]) == [
        "cell_id",
        "d0_um",
        "df_um",
        "e_gel_kpa",
        "group",
        "sigma_d_um",
        "comment",
    ]
    for col in ("lambda_d", "e_cell_pa", "e_cell_low_pa", "e_cell_high_pa", "status"):
        assert col in back.columns
    assert back["e_cell_pa"][0] == pytest.approx(0.2 * 5e3, rel=2e-3)
    assert back["e_cell_pa"][2] == pytest.approx(0.05 * 10e3, rel=2e-3)
    # Without sigma the interval collapses onto the estimate.
    assert back["e_cell_low_pa"][2] == pytest.approx(back["e_cell_pa"][2])


def test_output_carries_provenance_in_a_sidecar(csv_file, tmp_path, curve):
    out = tmp_path / "res.tsv"
    _, report = identify_file(csv_file, out, curve=curve)
    assert not any(ln.startswith("#") for ln in out.read_text().splitlines())
    side = json.loads((tmp_path / "res.tsv.provenance.json").read_text())
    assert side["input_sha256"] == file_sha256(csv_file) == report.provenance["input_sha256"]
    assert side["table_id"] == curve.table_id and side["generator"].startswith("confiner")
    assert pd.read_csv(out, sep="\t").shape[0] == 5
    frame, provenance = read_results(out)
    assert provenance == side and list(frame["cell_id"]) == ["a", "b", "c", "d", "e"]


def test_excel_in_and_out(csv_file, tmp_path, curve):
    xlsx = tmp_path / "cells.xlsx"
    pd.read_csv(csv_file).to_excel(xlsx, index=False)
    out = tmp_path / "res.xlsx"
    frame, _ = identify_file(xlsx, out, curve=curve)
    assert frame["status"].iloc[0] == "ok"
    sheets = pd.read_excel(out, sheet_name=None)
    assert set(sheets) == {"results", "provenance"}
    assert sheets["results"]["e_cell_pa"][0] == pytest.approx(1000.0, rel=2e-3)


def test_imagej_columns_through_a_mapping(tmp_path, curve):
    path = tmp_path / "Results.csv"
    df = float(100 * lam(0.5))
    path.write_text(f" ,Label,Feret_0,Feret_f,e_gel_kpa\n1,cellA,100,{df!r},5\n")
    frame, _ = identify_file(
        path,
        curve=curve,
        column_map={"Label": "cell_id", "Feret_0": "d0_um", "Feret_f": "df_um"},
        diameter_scale=0.15,
    )
    assert frame["cell_id"][0] == "cellA" and frame["status"][0] == "ok"
    assert frame["e_cell_pa"][0] == pytest.approx(2500.0, rel=2e-3)


def test_missing_column_is_a_clear_error(tmp_path):
    path = tmp_path / "x.csv"
    path.write_text("id,D0,Df\n1,15,18\n")
    with pytest.raises(MeasurementTableError, match=r"required column.*d0_um.*--map"):
        read_measurements(path)
    with pytest.raises(MeasurementTableError, match="no such file"):
        read_measurements(tmp_path / "none.csv")


def test_cell_ids_are_made_when_absent(tmp_path, curve):
    path = tmp_path / "x.csv"
    path.write_text("d0_um,df_um,e_gel_kpa\n15,18,5\n15,19,5\n")
    frame, _ = identify_file(path, curve=curve)
    assert list(frame["cell_id"]) == ["1", "2"]


def test_throughput_path_handles_many_rows(tmp_path, curve):
    n = 20000
    rng = np.random.default_rng(1)
    ratios = 10 ** rng.uniform(-1.5, 1.5, n)
    frame = pd.DataFrame({"d0_um": 15.0, "df_um": 15 * lam(ratios), "e_gel_kpa": 5.0})
    path = tmp_path / "many.csv"
    frame.to_csv(path, index=False)
    out, report = identify_file(path, curve=curve)
    assert report.counts == {"ok": n}
    np.testing.assert_allclose(out["e_cell_pa"], ratios * 5e3, rtol=3e-3)
