"""The sweep engine: resume after an interrupt, a killed worker or a damaged line
loses and duplicates nothing; commits decide what is reused."""

from __future__ import annotations

from collections import Counter

import pytest

from confiner.sweep import WORKER_ENV, Grid, LocalExecutor, Store, run_sweep
from tests.sweep import _stubs

GRID = Grid(
    axes={"cell.modulus_ratio": [1.0, 0.3, 0.1], "cell.nu": [0.45, 0.49]},
    fixed={"load.displacement": 0.05},
)


@pytest.fixture
def markers(tmp_path, monkeypatch):
    folder = tmp_path / "markers"
    folder.mkdir()
    monkeypatch.setenv(_stubs.MARKERS, str(folder))
    return folder


def _keys(store: Store) -> Counter[str]:
    return Counter(row["key"] for row in store.rows())


def _expected(grid: Grid) -> list[float]:
    return [_stubs.fake_solve(c.to_dict())["lambda_d"] for c in grid.configs()]


def test_sweep_resume_after_interrupt(tmp_path) -> None:
    store = Store(tmp_path / "s.jsonl")
    seen: list[str] = []

    def interrupt(entry):
        seen.append(entry["key"])
        if len(seen) == 2:
            raise KeyboardInterrupt  # as Ctrl-C in the middle of the sweep

    with pytest.raises(KeyboardInterrupt):
        run_sweep(GRID, store, solve=_stubs.fake_solve, progress=False, callback=interrupt)
    assert list(_keys(store)) == seen  # both finished points were written at once

    again: list[str] = []
    result = run_sweep(
        GRID,
        store,
        solve=_stubs.fake_solve,
        progress=False,
        callback=lambda e: again.append(e["key"]),
    )
    assert (result.reused, result.computed) == (2, 4)
    assert not set(again) & set(seen)  # nothing finished is computed twice
    assert set(_keys(store).values()) == {1} and len(_keys(store)) == len(GRID)
    assert [e["lambda_d"] for e in result.entries] == _expected(GRID)


def test_sweep_interrupt_of_worker_processes_then_resume(tmp_path) -> None:
    store = Store(tmp_path / "s.jsonl")

    def interrupt(entry):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(
            GRID, store, workers=2, solve=_stubs.fake_solve, progress=False, callback=interrupt
        )
    assert sum(_keys(store).values()) == 1
    result = run_sweep(GRID, store, workers=2, solve=_stubs.fake_solve, progress=False)
    assert (result.reused, result.computed) == (1, 5)
    assert set(_keys(store).values()) == {1} and len(_keys(store)) == len(GRID)


def test_sweep_kill_worker_mid_task_then_resume(tmp_path, markers) -> None:
    store = Store(tmp_path / "s.jsonl")
    result = run_sweep(GRID, store, workers=2, solve=_stubs.dying_solve, progress=False)
    died = sorted(p.name for p in markers.iterdir())
    assert died == ["died-0.1"]  # the worker really died, on its first ratio-0.1 point
    assert result.status_counts() == {"converged": len(GRID)}
    # The dead worker's task alone was tried again.
    attempts = sorted(e["provenance"]["attempts"] for e in result.entries)  # type: ignore[index]
    assert attempts == [1] * (len(GRID) - 1) + [2]
    assert [e["lambda_d"] for e in result.entries] == _expected(GRID)
    assert set(_keys(store).values()) == {1}
    again = run_sweep(GRID, store, workers=2, solve=_stubs.dying_solve, progress=False)
    assert (again.reused, again.computed) == (len(GRID), 0)
    assert set(_keys(store).values()) == {1}


def test_sweep_kill_every_attempt_records_an_error_then_resume(tmp_path) -> None:
    grid = Grid(axes={"cell.modulus_ratio": [1.0]})
    store = Store(tmp_path / "s.jsonl")
    executor = LocalExecutor(1, processes=True, max_attempts=2)
    result = run_sweep(grid, store, executor=executor, solve=_stubs.always_dying_solve,
                       progress=False)  # fmt: skip
    (entry,) = result.entries
    assert entry is not None and entry["status"] == "error"
    assert "died 2 times" in entry["reason"]
    # An error is not a result: the rerun computes the point again.
    again = run_sweep(grid, store, solve=_stubs.fake_solve, progress=False)
    assert (again.reused, again.computed) == (0, 1)
    assert again.entries[0] is not None and again.entries[0]["status"] == "converged"


def test_sweep_resume_recomputes_corrupt_entry(tmp_path) -> None:
    store = Store(tmp_path / "s.jsonl")
    run_sweep(GRID, store, solve=_stubs.fake_solve, progress=False)
    lines = store.path.read_text().splitlines()
    lines[1] = lines[1].replace('"converged"', '"convergeD"')  # altered after writing
    lines[4] = lines[4][:100]  # cut by a crash
    store.path.write_text("\n".join(lines) + "\n")
    result = run_sweep(GRID, store, solve=_stubs.fake_solve, progress=False)
    assert (result.corrupt, result.reused, result.computed) == (2, 4, 2)
    assert [e["lambda_d"] for e in result.entries] == _expected(GRID)
    assert set(_keys(store).values()) == {1} and len(_keys(store)) == len(GRID)


def test_sweep_resume_needs_the_same_commit(tmp_path, markers) -> None:
    store = Store(tmp_path / "s.jsonl")
    grid = Grid(axes={"cell.modulus_ratio": [1.0, 0.1]})
    run_sweep(grid, store, solve=_stubs.fake_solve, progress=False)
    commit = store.rows()[0]["git_commit"]
    from confiner.sweep import Task, run_tasks

    tasks = [Task(c, solve=_stubs.fake_solve) for c in grid.configs()]
    same = run_tasks(tasks, store, commit=commit, progress=False)
    assert (same.reused, same.computed) == (2, 0)
    new = run_tasks(tasks, store, commit="0123456", progress=False)
    assert (new.reused, new.computed) == (0, 2)
    anyone = run_tasks(tasks, store, commit="fedcba9", any_commit=True, progress=False)
    assert (anyone.reused, anyone.computed) == (2, 0)
    # A point that raised is recorded as an error and computed again by the rerun.
    raising = [Task(c, solve=_stubs.raising_solve) for c in grid.configs()]
    first = run_tasks(raising, store, commit="1111111", progress=False)
    assert first.status_counts() == {"error": 2}
    assert "first attempt" in str(first.entries[0]["reason"])  # type: ignore[index]
    second = run_tasks(raising, store, commit="1111111", progress=False)
    assert (second.reused, second.computed) == (0, 2)
    assert second.status_counts() == {"converged": 2}


def test_sweep_worker_processes_get_the_worker_environment(tmp_path) -> None:
    grid = Grid(axes={"cell.modulus_ratio": [1.0, 0.1]})
    result = run_sweep(grid, tmp_path / "s.jsonl", workers=2, solve=_stubs.environment_solve,
                       progress=False)  # fmt: skip
    for entry in result.entries:
        assert entry is not None
        assert entry["env"] == WORKER_ENV and entry["kernel_threads"] == 1
        assert entry["provenance"]["executor"] == "local, 2 processes"
        for name in ("key", "git_commit", "status", "timings", "config", "confiner_version"):
            assert name in entry


def test_sweep_without_dask_says_how_to_install(monkeypatch) -> None:
    import importlib.util

    from confiner import ConfigError
    from confiner.sweep import resolve_executor

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "distributed" else real(name)
    )
    with pytest.raises(ConfigError, match=r"pip install 'confiner\[dask\]'"):
        resolve_executor(scheduler="tcp://127.0.0.1:8786")
    executor, owned = resolve_executor(workers=2)  # the local path needs no Dask
    assert isinstance(executor, LocalExecutor) and owned


def test_sweep_progress_bar_counts_points_and_failures(tmp_path, capsys) -> None:
    grid = Grid(axes={"cell.modulus_ratio": [1.0, 0.1]})
    store = tmp_path / "s.jsonl"
    run_sweep(Grid(axes={"cell.modulus_ratio": [1.0]}), store, solve=_stubs.fake_solve,
              progress=False)  # fmt: skip
    run_sweep(grid, store, solve=_stubs.always_raising_solve, progress=True)
    err = capsys.readouterr().err
    assert "sweep" in err and "2/2" in err and "failed=1" in err  # 1 from the store, 1 failed
    run_sweep(grid, store, solve=_stubs.fake_solve, progress=False)
    assert capsys.readouterr().err == ""  # --quiet: nothing on stderr
