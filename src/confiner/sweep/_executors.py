"""Where the points run: this process, local worker processes, any ``concurrent.futures``
executor, or a Dask cluster (:mod:`confiner.sweep._dask`).

Every executor takes a list of calls ``(solve, config_data)`` and yields
``(index, row)`` as the points finish, in any order; each call runs
:func:`~confiner.sweep._worker.execute`, so a row always comes back (an exception
in a solve is a row with status ``"error"``). A worker process that dies costs its
own task only: the task is retried on a fresh process, up to ``max_attempts``
times, and only then recorded as an error.
"""

from __future__ import annotations

import concurrent.futures as cf
import os
from collections import deque
from collections.abc import Generator, Sequence
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol

from confiner.sweep._worker import (
    STATUS_ERROR,
    Solve,
    execute,
    set_worker_environment,
    worker_environment,
)

#: One point to run: the solve function and its configuration (plain data).
Call = tuple[Solve, dict[str, Any]]

#: Tries of a task whose worker died before it is recorded as an error.
MAX_ATTEMPTS = 3


class SweepExecutor(Protocol):
    """The interface the sweep engine drives."""

    #: Short description for the provenance of each point, e.g. ``"local, 2 processes"``.
    description: str
    #: Address of a live dashboard (Dask), or None.
    dashboard: str | None

    def run(self, calls: Sequence[Call]) -> Generator[tuple[int, dict[str, Any]], None, None]:
        """Run every call; yield ``(index into calls, row)`` as each finishes."""
        ...  # pragma: no cover

    def close(self) -> None:
        """Release what the executor owns (processes, a client)."""
        ...  # pragma: no cover


def lost_row(reason: str) -> dict[str, Any]:
    """The row of a task that never came back."""
    return {"status": STATUS_ERROR, "reason": reason}


class LocalExecutor:
    """Points on this machine: in this process (1 worker) or in worker processes.

    Each worker process runs one point at a time with :data:`WORKER_ENV` (one
    BLAS/MKL thread, serial element kernels; a forked worker runs serial kernels
    anyway), the settings of confiner <= 0.3's pool. Every worker slot is its own
    one-process pool, so a worker that dies breaks only its slot: its task is
    retried on a new process while the other workers carry on.

    Parameters
    ----------
    workers : int
        Worker processes (>= 1).
    processes : bool, optional
        Run in worker processes even with one worker (default: only for >= 2;
        one worker then solves in this process, with threaded kernels).
    max_attempts : int
        Tries of a task whose worker process died.
    """

    def __init__(
        self, workers: int = 1, *, processes: bool | None = None, max_attempts: int = MAX_ATTEMPTS
    ) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers!r}")
        self.workers = workers
        self.processes = workers > 1 if processes is None else processes
        self.max_attempts = max_attempts
        self.dashboard: str | None = None
        self.description = (
            f"local, {workers} process{'es' if workers > 1 else ''}"
            if self.processes
            else "local, in process"
        )

    def close(self) -> None:
        """Nothing stays open between runs."""

    def run(self, calls: Sequence[Call]) -> Generator[tuple[int, dict[str, Any]], None, None]:
        """Run the calls; see the class docstring."""
        if not self.processes:
            for index, (solve, data) in enumerate(calls):
                yield index, execute(solve, data)
            return
        with worker_environment():
            yield from self._run_pools(calls)

    def _run_pools(
        self, calls: Sequence[Call]
    ) -> Generator[tuple[int, dict[str, Any]], None, None]:
        queue = deque(range(len(calls)))
        attempts = [0] * len(calls)
        pools: list[cf.ProcessPoolExecutor | None] = [None] * min(self.workers, len(calls))
        running: dict[cf.Future[dict[str, Any]], tuple[int, int]] = {}  # future -> (slot, index)
        finished = False
        try:
            while queue or running:
                busy = {slot for slot, _ in running.values()}
                for slot in range(len(pools)):
                    if slot in busy or not queue:
                        continue
                    pool = pools[slot]
                    if pool is None:
                        pool = pools[slot] = cf.ProcessPoolExecutor(
                            max_workers=1, initializer=set_worker_environment
                        )
                    index = queue.popleft()
                    attempts[index] += 1
                    solve, data = calls[index]
                    running[pool.submit(execute, solve, data)] = (slot, index)
                done, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
                for future in done:
                    slot, index = running.pop(future)
                    try:
                        row = future.result()
                    except BrokenProcessPool:
                        _terminate(pools[slot])
                        pools[slot] = None  # a fresh process for the slot's next task
                        if attempts[index] < self.max_attempts:
                            queue.appendleft(index)
                            continue
                        row = lost_row(
                            f"error: the worker process died {attempts[index]} times on this point"
                        )
                    except Exception as exc:  # e.g. the call could not be pickled
                        row = lost_row(f"error: {type(exc).__name__}: {exc}")
                    row["attempts"] = attempts[index]
                    yield index, row
            finished = True
        finally:
            for pool in pools:
                if pool is not None:
                    if not finished:  # interrupted: no solve keeps running behind the user
                        _terminate(pool)
                    pool.shutdown(wait=finished, cancel_futures=True)


def _terminate(pool: cf.ProcessPoolExecutor | None) -> None:
    """End a pool's worker processes now (their running task is lost)."""
    processes = getattr(pool, "_processes", None) or {}
    for process in list(processes.values()):
        if process.is_alive():
            process.terminate()
    for process in list(processes.values()):
        process.join(timeout=5)


class FuturesExecutor:
    """Points on any :class:`concurrent.futures.Executor` the caller owns.

    The environment of its workers is the caller's business (for Dask, pass the
    ``Client`` itself instead of ``client.get_executor()``: the Dask executor sets
    :data:`WORKER_ENV` on every worker). A task that raises in the executor (not in
    the solve: a lost worker) is resubmitted up to ``max_attempts`` times.
    """

    def __init__(self, executor: cf.Executor, *, max_attempts: int = MAX_ATTEMPTS) -> None:
        self.executor = executor
        self.max_attempts = max_attempts
        self.dashboard: str | None = None
        self.description = f"executor {type(executor).__name__}"

    def close(self) -> None:
        """The executor belongs to the caller: left open."""

    def run(self, calls: Sequence[Call]) -> Generator[tuple[int, dict[str, Any]], None, None]:
        """Submit every call; yield rows as they finish."""
        attempts = [1] * len(calls)
        futures = {self.executor.submit(execute, *call): i for i, call in enumerate(calls)}
        try:
            while futures:
                done, _ = cf.wait(futures, return_when=cf.FIRST_COMPLETED)
                for future in done:
                    index = futures.pop(future)
                    try:
                        row = future.result()
                    except Exception as exc:
                        if attempts[index] < self.max_attempts:
                            attempts[index] += 1
                            futures[self.executor.submit(execute, *calls[index])] = index
                            continue
                        row = lost_row(f"error: {type(exc).__name__}: {exc}")
                    row["attempts"] = attempts[index]
                    yield index, row
        finally:
            for future in futures:
                future.cancel()


def default_workers() -> int:
    """Worker processes when none are asked for: the machine's cores (at least 1)."""
    return max(1, os.cpu_count() or 1)
