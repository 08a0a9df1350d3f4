"""``confiner simulate`` with a piston program in time: --history, --chart, --vtu, --json."""

from __future__ import annotations

import csv
import json
import xml.etree.ElementTree as ET
from typing import Any

import pytest

from confiner.cli import main
from confiner.results import HISTORY_COLUMNS

#: The small model of tests/verification/test_program_in_time.py: ramp to 0.15 D0 in
#: 0.5, hold 1 (t_s = 3 s).
PROGRAM = [
    *("--set", "mesh.preset=coarse", "--set", "mesh.refinement=0.5"),
    *("--set", "geometry.gel_height=4", "--set", "geometry.gel_radius=4"),
    *("--set", "solver.initial_step=0.25", "--set", "solver.max_step=0.5"),
    *("--set", "load.program=[[0.5, 0.15], [1.5, 0.15]]", "--set", "load.time_scale_s=3"),
]


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    folder = tmp_path_factory.mktemp("program")
    paths = {k: folder / name for k, name in (("csv", "h.csv"), ("png", "h.png"), ("vtu", "s"))}
    argv = [
        "simulate",
        *PROGRAM,
        "--json",
        *("--history", str(paths["csv"]), "--chart", str(paths["png"])),
        *("--vtu", str(paths["vtu"]), "-q"),
    ]
    with pytest.MonkeyPatch.context() as mp:
        import io
        import sys

        out = io.StringIO()
        mp.setattr(sys, "stdout", out)
        code = main(argv)
    return {"code": code, "json": json.loads(out.getvalue()), "argv": argv, **paths}


def test_the_history_file_has_the_columns_and_times(run: dict[str, Any]) -> None:
    assert run["code"] == 0
    data = run["json"]
    assert isinstance(data, dict) and data["converged"] is True
    with open(run["csv"], newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == list(HISTORY_COLUMNS)
    assert len(rows) == len(data["history"])
    times = [float(r["time"]) for r in rows]
    assert times == sorted(times) and times[-1] == pytest.approx(1.5, abs=1e-12)
    assert 0.5 in times  # the breakpoint is a step
    for row, entry in zip(rows, data["history"], strict=True):
        assert float(row["time_s"]) == pytest.approx(3.0 * float(row["time"]), rel=1e-15)
        assert float(row["lambda_d"]) == entry["lambda_d"]  # full precision in both
    side = json.loads(run["csv"].with_name("h.csv.provenance.json").read_text())
    assert side["time_scale_s"] == 3 and side["status"] == "converged"
    assert set(side["columns"]) == set(HISTORY_COLUMNS)
    assert side["config"]["load"]["program"] == [[0.0, 0.0], [0.5, 0.15], [1.5, 0.15]]


def test_the_chart_and_the_paraview_times_in_seconds(run: dict[str, Any]) -> None:
    assert run["png"].stat().st_size > 10_000
    pvd = ET.parse(run["vtu"].with_suffix(".pvd"))
    steps = [float(d.get("timestep", "nan")) for d in pvd.iter("DataSet")]
    history = run["json"]["history"]
    assert steps == pytest.approx([h["time_s"] for h in history], rel=1e-8)
    assert "time in seconds" in run["vtu"].with_suffix(".pvd").read_text()


def test_existing_outputs_are_refused_before_the_solve(
    run: dict[str, Any], capsys: pytest.CaptureFixture[str]
) -> None:
    before = run["csv"].read_bytes()
    argv = ["simulate", *PROGRAM, "--history", str(run["csv"])]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "h.csv exists; use --force" in err and len(err.strip().splitlines()) == 1
    assert run["csv"].read_bytes() == before
    chart = ["simulate", *PROGRAM, "--chart", str(run["png"])]
    assert main(chart) == 2
    assert "h.png exists" in capsys.readouterr().err
    wrong = ["simulate", "--history", str(run["csv"].with_suffix(".xlsx"))]
    assert main(wrong) == 2
    assert "must end in .csv, .tsv, .txt" in capsys.readouterr().err


def test_a_bad_program_is_a_one_line_configuration_error(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["simulate", "--set", "load.program=[[2, 0.3], [1, 0.3]]"]) == 2
    err = capsys.readouterr().err
    assert "load.program times must increase: 1.0 follows 2.0" in err
    assert len(err.strip().splitlines()) == 1
