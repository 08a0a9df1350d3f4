"""The sweep store loses nothing: checksums catch damage, concurrent writers never
interleave, old checkpoints still read."""

from __future__ import annotations

import json
import multiprocessing

from confiner.sweep import Store
from confiner.sweep._store import checksum


def _write_many(path: str, writer: int, count: int) -> None:
    store = Store(path)
    for i in range(count):
        # Records of 0.1 to ~12 kB: beyond PIPE_BUF (4 kB) and a page.
        store.append({"key": f"{writer}-{i}", "status": "converged", "pad": "x" * (97 * i)})


def test_sweep_store_concurrent_writers_never_corrupt(tmp_path) -> None:
    path = tmp_path / "store.jsonl"
    context = multiprocessing.get_context("fork")
    writers = [context.Process(target=_write_many, args=(str(path), w, 120)) for w in range(4)]
    for p in writers:
        p.start()
    for p in writers:
        p.join(timeout=60)
        assert p.exitcode == 0
    scan = Store(path).scan()
    assert scan.corrupt == [] and scan.legacy == 0
    keys = [row["key"] for row in scan.rows]
    assert sorted(keys) == sorted(f"{w}-{i}" for w in range(4) for i in range(120))
    assert all(row["pad"] == "x" * (97 * int(row["key"].split("-")[1])) for row in scan.rows)


def test_sweep_store_detects_cut_and_altered_lines(tmp_path) -> None:
    path = tmp_path / "store.jsonl"
    store = Store(path)
    store.append({"key": "a", "status": "converged", "lambda_d": 1.25})
    store.append({"key": "b", "status": "converged", "lambda_d": 1.5})
    lines = path.read_text().splitlines()
    altered = lines[1].replace("1.5", "1.6")  # still valid JSON, checksum no longer matches
    path.write_text(lines[0] + "\n" + altered + "\n" + lines[1][: len(lines[1]) // 2])
    scan = store.scan()
    assert [r["key"] for r in scan.rows] == ["a"]
    assert scan.corrupt == [2, 3]
    # The next record starts on a line of its own after the cut one.
    store.append({"key": "c", "status": "converged"})
    scan = store.scan()
    assert [r["key"] for r in scan.rows] == ["a", "c"] and scan.corrupt == [2, 3]


def test_sweep_store_reads_old_checkpoint_lines(tmp_path) -> None:
    path = tmp_path / "old.jsonl"
    old = {"ratio": 0.1, "status": "converged", "lambda_d": 1.4, "config_hash": "abc"}
    path.write_text(json.dumps(old) + "\n" + "[1, 2]\n")
    scan = Store(path).scan()
    assert scan.rows == [old] and scan.legacy == 1 and scan.corrupt == [2]


def test_sweep_store_checksum_is_canonical_and_keeps_nan() -> None:
    row = {"b": float("nan"), "a": [1, 2.5], "sha": "ignored"}
    assert checksum(row) == checksum({"a": [1, 2.5], "b": float("nan")})
    assert checksum(row) != checksum({"a": [1, 2.5], "b": 0.0})
