"""CLI: identify (one cell, table), curve show, chart, adaptation."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from confiner.cli import main
from tests.identification._analytic import analytic_curve, lam


@pytest.fixture(scope="module")
def curve_file(tmp_path_factory):
    return analytic_curve(per_decade=12).save(tmp_path_factory.mktemp("c") / "curve.tsv")


def test_identify_one_cell_json(curve_file, capsys):
    df = 15.0 * float(lam(0.25))
    code = main(
        [
            "identify",
            "--d0-um",
            "15",
            "--df-um",
            str(df),
            "--e-gel-kpa",
            "4",
            "--sigma-d-um",
            "0.2",
            "--curve",
            str(curve_file),
            "--json",
        ]
    )
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["status"] == "ok"
    assert data["e_cell_pa"] == pytest.approx(1000.0, rel=3e-3)
    assert data["e_cell_low_pa"] < 1000.0 < data["e_cell_high_pa"]


def test_identify_out_of_range_exits_1(curve_file, capsys):
    code = main(
        [
            "identify",
            "--d0-um",
            "15",
            "--df-um",
            "14",
            "--e-gel-kpa",
            "4",
            "--curve",
            str(curve_file),
        ]
    )
    assert code == 1 and "out_of_range" in capsys.readouterr().out


def test_identify_table_and_charts(curve_file, tmp_path, capsys):
    rows = [
        {"cell_id": i, "d0_um": 15.0, "df_um": 15.0 * float(lam(r)), "e_gel_kpa": g, "group": grp}
        for i, (r, g, grp) in enumerate(
            [(0.2, 5, "a"), (0.1, 10, "a"), (0.05, 20, "a"), (0.3, 5, "b"), (0.2, 10, "b")]
        )
    ]
    src = tmp_path / "m.csv"
    pd.DataFrame(rows).to_csv(src, index=False)
    out = tmp_path / "r.csv"
    assert main(["identify", str(src), "--out", str(out), "--curve", str(curve_file)]) == 0
    assert "5 rows: 5 ok" in capsys.readouterr().out
    for kind, extra in (
        ("abacus", ["--results", str(out)]),
        ("gel-sweep", ["--e-cell-pa", "1000"]),
        ("population", ["--results", str(out)]),
        ("curve", []),
    ):
        img = tmp_path / f"{kind}.png"
        assert main(["chart", kind, "--out", str(img), "--curve", str(curve_file), *extra]) == 0
        assert img.stat().st_size > 1000
    assert main(["adaptation", str(out), "--json"]) == 0
    reports = json.loads(capsys.readouterr().out.splitlines()[-1])
    assert [r["group"] for r in reports] == ["a", "b"]


def test_missing_columns_exit_2(tmp_path, curve_file, capsys):
    src = tmp_path / "m.csv"
    src.write_text("a,b\n1,2\n")
    assert main(["identify", str(src), "--curve", str(curve_file)]) == 2
    assert "required column" in capsys.readouterr().err


def test_curve_show(curve_file, capsys):
    assert main(["curve", "show", str(curve_file)]) == 0
    out = capsys.readouterr().out
    assert "table" in out and "interp. err" in out and "converged" in out
