"""The sweep engine: tasks not yet in the store run on an executor; each finished
point is written to the store at once.

A point is identified by its configuration hash (:meth:`confiner.Config.digest`,
the ``key`` of its record) and by the code that computed it (``git_commit``). By
default a rerun skips the points of the same commit and computes the rest, so new
code recomputes (as ``make verify`` does); ``any_commit=True`` reuses points of
any commit (the master curves: a table is rebuilt from its checkpoint).
Points with status ``"error"`` (an exception, a lost worker) count as not done.
"""

from __future__ import annotations

import concurrent.futures as cf
import time
from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from contextlib import closing
from dataclasses import dataclass, field
from typing import Any

from confiner._errors import ConfigError
from confiner._version import __version__
from confiner.config import Config
from confiner.sweep._executors import LocalExecutor, SweepExecutor
from confiner.sweep._grid import Grid
from confiner.sweep._progress import Progress
from confiner.sweep._store import Store
from confiner.sweep._worker import STATUS_ERROR, Solve, simulate_point


@dataclass(frozen=True)
class Task:
    """One point of a sweep: a configuration and how to solve and record it.

    Parameters
    ----------
    config : Config
        The point's full configuration; its digest is the point's ``key``.
    fields : mapping, optional
        Recorded with the point (e.g. its swept settings under ``"updates"``).
    solve : callable, optional
        ``solve(config_data) -> row``, picklable (a module-level function or a
        ``functools.partial`` of one); default one forward solve.
    alias : str, optional
        A second identity: a point of another configuration recorded with the same
        alias gives the same answer and is reused when none of this key exists
        (the master curves: configurations that differ only in step controls).
    priority : tuple, optional
        Sort key of the order of submission (default: softest cell first, the
        slowest solves, so that the workers stay busy to the end).
    """

    config: Config
    fields: Mapping[str, Any] = field(default_factory=dict)
    solve: Solve = simulate_point
    alias: str | None = None
    priority: tuple[Any, ...] | None = None
    key: str = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "key", self.config.digest())
        if self.priority is None:
            object.__setattr__(self, "priority", (self.config.modulus_ratio,))


@dataclass
class SweepResult:
    """What a sweep left in its store.

    Attributes
    ----------
    tasks : list of Task
        The points, in the order given (duplicates removed).
    entries : list of dict or None
        The store record of each task (None if it was interrupted before it).
    computed, reused : int
        Points solved in this run and points found in the store.
    corrupt : int
        Damaged store lines found (their points were computed again).
    """

    tasks: list[Task]
    entries: list[dict[str, Any] | None]
    computed: int
    reused: int
    corrupt: int

    def status_counts(self) -> dict[str, int]:
        """Points by status (``"missing"`` for points without a record)."""
        return dict(Counter(e["status"] if e else "missing" for e in self.entries))

    def frame(self) -> Any:
        """The records as a ``pandas.DataFrame``: the swept settings, then every field."""
        import pandas as pd

        rows = []
        for entry in self.entries:
            if entry is None:
                continue
            scalars = {k: v for k, v in entry.items() if not isinstance(v, dict | list)}
            rows.append({**dict(entry.get("updates", {})), **scalars})
        return pd.DataFrame(rows)


def commit_id(commit: str) -> tuple[str, bool]:
    """(short sha, dirty) of a commit label: ``abc1234-dirty`` and ``abc1234...+dirty`` match.

    Examples
    --------
    >>> commit_id("abc1234-dirty") == commit_id("abc1234ffff0000+dirty")
    True
    """
    dirty = commit.endswith(("-dirty", "+dirty"))
    sha = commit[: -len("-dirty")] if dirty else commit
    return sha[:7], dirty


def select_rows(
    rows: Iterable[dict[str, Any]],
    tasks: Sequence[Task] | None,
    commit: str | None,
    *,
    reuse_converged: Sequence[str] = (),
) -> dict[str, dict[str, Any]]:
    """The finished record of each task among ``rows``, by key.

    Parameters
    ----------
    rows : iterable of dict
        Store records in file order.
    tasks : sequence of Task, optional
        The tasks asked for (None: every key found).
    commit : str, optional
        Records of this commit count (None: of any commit).
    reuse_converged : sequence of str
        Also the converged records of these commits (later ones, and then
        ``commit``, win).

    Notes
    -----
    Precedence: a record of the key itself over one of the task's alias; then
    ``commit`` over ``reuse_converged`` (in their order); then the later line.
    """
    keys = None if tasks is None else {t.key for t in tasks}
    aliases = {} if tasks is None else {t.alias: t.key for t in tasks if t.alias is not None}
    wanted = None if commit is None else commit_id(commit)
    reuse = [commit_id(c) for c in reuse_converged]
    best: dict[str, tuple[tuple[int, int, int], dict[str, Any]]] = {}
    for order, row in enumerate(rows):
        if row.get("status") == STATUS_ERROR:
            continue
        made = commit_id(str(row.get("git_commit", "")))
        if wanted is None or made == wanted:
            rank = len(reuse)
        elif made in reuse and row.get("status") == "converged":
            rank = max(i for i, c in enumerate(reuse) if c == made)
        else:
            continue
        key = row.get("key")
        if key is not None and (keys is None or key in keys):
            score = (1, rank, order)
        elif row.get("alias") in aliases:
            key, score = aliases[row["alias"]], (0, rank, order)
        else:
            continue
        if key not in best or score > best[key][0]:
            best[key] = (score, row)
    return {key: row for key, (_, row) in best.items()}


def resolve_executor(
    executor: Any = None, *, workers: int = 1, scheduler: str | None = None
) -> tuple[SweepExecutor, bool]:
    """The executor to run on, and whether the sweep owns (and closes) it.

    ``scheduler`` (a Dask address) wins; else ``executor``: None (local, ``workers``
    processes), a sweep executor, a ``distributed.Client`` or any
    :class:`concurrent.futures.Executor`.
    """
    if scheduler is not None:
        dask = _dask_module()
        return dask.DaskExecutor.connect(scheduler), True
    if executor is None:
        return LocalExecutor(workers), True
    if hasattr(executor, "run") and hasattr(executor, "description"):
        return executor, False
    if type(executor).__module__.startswith("distributed") and hasattr(executor, "gather"):
        return _dask_module().DaskExecutor(executor), False
    if isinstance(executor, cf.Executor):
        from confiner.sweep._executors import FuturesExecutor

        return FuturesExecutor(executor), False
    raise TypeError(
        f"executor must be a dask Client, a concurrent.futures.Executor or a sweep "
        f"executor, got {type(executor).__name__}"
    )


def _dask_module() -> Any:
    """:mod:`confiner.sweep._dask`, or a clear error without the dask extra."""
    import importlib.util

    if importlib.util.find_spec("distributed") is None:
        raise ConfigError("the Dask executor needs dask distributed: pip install 'confiner[dask]'")
    from confiner.sweep import _dask

    return _dask


def run_tasks(
    tasks: Iterable[Task],
    store: Store | str | Any,
    *,
    executor: Any = None,
    workers: int = 1,
    scheduler: str | None = None,
    commit: str | None = None,
    any_commit: bool = False,
    reuse_converged: Sequence[str] = (),
    adopt: Callable[[dict[str, Any]], dict[str, Any]] | None = None,
    progress: bool = True,
    label: str = "sweep",
    callback: Callable[[dict[str, Any]], None] | None = None,
) -> SweepResult:
    """Solve the tasks not yet in ``store``, writing each record as it finishes.

    Parameters
    ----------
    tasks : iterable of Task
        The points (duplicate keys run once).
    store : Store or path
        Where the records go (and where finished points are looked up).
    executor, workers, scheduler
        Where the points run (:func:`resolve_executor`).
    commit : str, optional
        Code commit recorded with each point (default: the source tree's).
    any_commit : bool
        Reuse records of any commit (default: only of ``commit``).
    reuse_converged : sequence of str
        Also reuse the converged records of these commits.
    adopt : callable, optional
        Maps each store row before matching (gives old checkpoints' lines a key).
    progress : bool
        Show the progress bar on stderr.
    label : str
        Description of the bar.
    callback : callable, optional
        Called with each new record after it is written.

    Returns
    -------
    SweepResult
    """
    from confiner._provenance import git_commit

    unique: dict[str, Task] = {}
    for task in tasks:
        unique.setdefault(task.key, task)
    todo_tasks = list(unique.values())
    store = store if isinstance(store, Store) else Store(store)
    commit = commit or git_commit()
    scan = store.scan()
    rows = [adopt(r) for r in scan.rows] if adopt is not None else scan.rows
    done = select_rows(
        rows, todo_tasks, None if any_commit else commit, reuse_converged=reuse_converged
    )
    reused = len(done)
    todo = sorted((t for t in todo_tasks if t.key not in done), key=lambda t: t.priority or ())
    computed = 0
    if todo:
        runner, owned = resolve_executor(executor, workers=workers, scheduler=scheduler)
        bar = Progress(
            len(todo_tasks), reused, enabled=progress, label=label, dashboard=runner.dashboard
        )
        try:
            calls = [(t.solve, t.config.to_dict()) for t in todo]
            with closing(runner.run(calls)) as results:
                for index, row in results:
                    task = todo[index]
                    entry = _entry(task, row, commit, runner.description)
                    store.append(entry)
                    done[task.key] = entry
                    computed += 1
                    bar.update(entry)
                    if callback is not None:
                        callback(entry)
        finally:
            bar.close()
            if owned:
                runner.close()
    return SweepResult(
        todo_tasks, [done.get(t.key) for t in todo_tasks], computed, reused, len(scan.corrupt)
    )


def _entry(task: Task, row: dict[str, Any], commit: str, executor: str) -> dict[str, Any]:
    """The store record of a finished task."""
    entry: dict[str, Any] = {"key": task.key}
    if task.alias is not None:
        entry["alias"] = task.alias
    entry.update(task.fields)
    entry.update(row)
    provenance = dict(entry.get("provenance", {}))
    provenance.update({"executor": executor, "attempts": entry.pop("attempts", 1)})
    entry.update(
        {
            "git_commit": commit,
            "confiner_version": __version__,
            "provenance": provenance,
            "config": task.config.to_dict(),
            "finished": time.strftime("%Y-%m-%d %H:%M:%S"),
        }
    )
    return entry


def run_sweep(
    grid: Grid,
    store: Store | str | Any,
    *,
    executor: Any = None,
    workers: int = 1,
    scheduler: str | None = None,
    any_commit: bool = False,
    progress: bool = True,
    callback: Callable[[dict[str, Any]], None] | None = None,
    solve: Solve = simulate_point,
) -> SweepResult:
    """Solve every point of ``grid`` not yet in ``store``; one load-ramp solve each.

    Parameters
    ----------
    grid : Grid
        The points.
    store : Store or path
        The JSON-lines store (created if missing; a rerun resumes).
    executor : optional
        A ``distributed.Client`` (a ``LocalCluster``'s, a batch system's), a
        :class:`concurrent.futures.Executor`, or a sweep executor. Default: local.
    workers : int
        Local worker processes when no executor is given (1: in this process).
    scheduler : str, optional
        Address of a running Dask scheduler (``tcp://host:port``).
    any_commit : bool
        Reuse points computed by other code commits too.
    progress : bool
        Progress bar on stderr.
    callback : callable, optional
        Called with each new record.
    solve : callable, optional
        ``solve(config_data) -> row`` of plain data, picklable; default one forward
        solve recording :data:`~confiner.sweep.RESULT_FIELDS`.

    Returns
    -------
    SweepResult
        Records in grid order; ``.frame()`` gives a table.
    """
    tasks = [
        Task(config, fields={"updates": updates}, solve=solve)
        for config, updates in zip(grid.configs(), grid.updates(), strict=True)
    ]
    return run_tasks(
        tasks,
        store,
        executor=executor,
        workers=workers,
        scheduler=scheduler,
        any_commit=any_commit,
        progress=progress,
        callback=callback,
    )
