"""``confiner sweep`` and ``confiner curve build --from``; ``make tables`` through the
sweep engine reuses every checkpointed point and reproduces the shipped tables."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

import confiner.curves._build as build
from confiner import Config
from confiner.cli import main
from confiner.curves import MasterCurve, build_curve, log_ratio_grid
from confiner.sweep import Store

ROOT = Path(__file__).resolve().parents[2]
SPEC = """
[fixed]
"load.displacement" = 0.05
"mesh.preset" = "coarse"
"mesh.refinement" = 0.5

[axes]
"cell.nu" = [0.45, 0.49]
"cell.modulus_ratio" = [1.0, 0.1]
"""


def test_sweep_cli_store_resume_and_tables_from_store(tmp_path, capsys) -> None:
    spec, store = tmp_path / "spec.toml", tmp_path / "sweep.jsonl"
    spec.write_text(SPEC)
    args = ["sweep", str(spec), "--out", str(store), "--workers", "1", "--quiet"]
    assert main(args) == 0
    assert "4 points (4 computed, 0 from the store" in capsys.readouterr().out
    assert main(args) == 0  # the rerun resumes: nothing left to compute
    assert "4 points (0 computed, 4 from the store" in capsys.readouterr().out
    assert len(Store(store).rows()) == 4

    tables = tmp_path / "tables"
    assert main(["curve", "build", "--from", str(store), "--out", str(tables)]) == 0
    curves = [MasterCurve.load(p) for p in tables.iterdir()]
    curves.sort(key=lambda c: c.metadata["config"]["cell"]["nu"])
    assert [c.metadata["config"]["cell"]["nu"] for c in curves] == [0.45, 0.49]
    rows = Store(store).rows()
    for curve in curves:
        nu = curve.metadata["config"]["cell"]["nu"]
        assert curve.ratio.tolist() == [1.0, 0.1] and curve.converged.all()
        for ratio, lam in zip(curve.ratio, curve.lambda_d, strict=True):
            (row,) = [r for r in rows if r["config"]["cell"]["nu"] == nu
                      and r["config"]["cell"]["modulus_ratio"] == ratio]  # fmt: skip
            assert lam == row["lambda_d"]
    # One curve in the store, one file; several and a file name: a clear error.
    assert main(["curve", "build", "--from", str(store), "--out", str(tmp_path / "a.tsv")]) == 2
    assert "holds 2 curves; give a folder" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--workers", "0"], "--workers must be >= 1, got 0"),
        (["--spec", "missing.toml"], "grid spec"),
        (["--spec-text", '[axes]\n"cell.nu" = [0.7]\n'], "cell.nu"),
        (["--store-text", "a,b\n1,2\n"], "is not a sweep store"),
        (["--out-is-spec"], "is the grid spec itself"),
    ],
)
def test_sweep_cli_input_errors(tmp_path, capsys, argv, message) -> None:
    spec, store = tmp_path / "spec.toml", tmp_path / "s.jsonl"
    spec.write_text('[axes]\n"cell.modulus_ratio" = [1.0]\n')
    extra: list[str] = []
    if argv[0] == "--spec":
        spec = tmp_path / argv[1]
    elif argv[0] == "--spec-text":
        spec.write_text(argv[1])
    elif argv[0] == "--store-text":
        store.write_text(argv[1])
    elif argv[0] == "--out-is-spec":
        store = spec
    else:
        extra = argv
    before = store.read_text() if store.exists() else None
    assert main(["sweep", str(spec), "--out", str(store), "--quiet", *extra]) == 2
    assert message in capsys.readouterr().err
    assert (store.read_text() if store.exists() else None) == before  # nothing written


def test_curve_build_from_missing_or_old_store(tmp_path, capsys) -> None:
    out = str(tmp_path / "c.tsv")
    assert main(["curve", "build", "--from", str(tmp_path / "none.jsonl"), "--out", out]) == 2
    assert "not found" in capsys.readouterr().err
    # A curve checkpoint as confiner <= 0.3 wrote it (no key, no checksum): a line of the
    # shipped axisymmetric checkpoint before it was recomputed at 69fd0d6.
    old = tmp_path / "old.jsonl"
    line = {
        "ratio": 1.0,
        "confiner_version": "0.3.0",
        "status": "converged",
        "reason": "converged",
        "lambda_d": 1.092242471694977,
        "config_hash": "96275f7f5926e7d2",
        "git_commit": "b48bb4fc7738e8c97c5122f9b5ef24b60aa0f75a",
    }
    old.write_text(json.dumps(line) + "\n")
    assert main(["curve", "build", "--from", str(old), "--out", out]) == 2
    assert "for a curve checkpoint use --checkpoint" in capsys.readouterr().err


SHIPPED = [
    ("axisymmetric", {}, "axisymmetric-bonded-hemisphere-d0.5"),
    ("plane_strain", {"model.kinematics": "plane_strain"}, "plane_strain-bonded-hemisphere-d0.5"),
    (
        "axisymmetric-sphere",
        {"geometry.cell_shape": "suspended_sphere"},
        "axisymmetric-sphere-d0.5",
    ),
]


@pytest.mark.parametrize(("checkpoint", "updates", "table"), SHIPPED, ids=[s[0] for s in SHIPPED])
def test_sweep_make_tables_resume_from_shipped_checkpoints(
    tmp_path, monkeypatch, checkpoint, updates, table
) -> None:
    """``make tables``' grid on the shipped checkpoint: no point recomputed, and the
    table's numbers are the shipped table's (same content hash)."""

    def recompute(config_data, ratio):
        raise AssertionError(f"point {ratio} recomputed")

    monkeypatch.setattr(build, "solve_point", recompute)
    copy = tmp_path / "checkpoint.jsonl"
    shutil.copy(ROOT / "data" / "curves" / f"{checkpoint}.jsonl", copy)
    grid = log_ratio_grid(100.0, 0.0046, per_decade=6)  # the Makefile's TABLE_GRID
    curve = build_curve(Config().with_updates(updates), grid, checkpoint=copy, workers=2)
    shipped = MasterCurve.load(ROOT / "src" / "confiner" / "data" / "curves" / f"{table}.tsv")
    assert curve.content_hash() == shipped.content_hash()
    assert curve.table_id == shipped.table_id
    assert copy.read_bytes() == (ROOT / "data" / "curves" / f"{checkpoint}.jsonl").read_bytes()


@pytest.mark.slow  # starts a Dask cluster (~10 s on 2 busy cores)
def test_sweep_cli_on_a_local_dask_cluster(tmp_path, capsys) -> None:
    pytest.importorskip("distributed")
    spec, store = tmp_path / "spec.toml", tmp_path / "sweep.jsonl"
    spec.write_text(SPEC.replace("[0.45, 0.49]", "[0.45]"))
    assert main(["sweep", str(spec), "--out", str(store), "--workers", "2", "--dask"]) == 0
    captured = capsys.readouterr()
    assert "Dask dashboard at http" in captured.err
    assert "2 points (2 computed" in captured.out
    executors = {row["provenance"]["executor"] for row in Store(store).rows()}
    assert len(executors) == 1 and executors.pop().startswith("dask tcp://")
