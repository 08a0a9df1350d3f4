"""Sweeps on Dask distributed: a local cluster, a scheduler address or a batch system.

Needs the ``dask`` extra (``pip install "confiner[dask]"``). The code path is the
same for every cluster: a ``distributed.Client``; only the cluster object behind it
differs (:func:`local_cluster`, a ``tcp://host:port`` address, or
:func:`jobqueue_cluster` for SLURM/PBS). Every worker gets :data:`WORKER_ENV` from
a worker plugin (also workers that join later), and should run one task at a time
(one thread per worker process): the solves use every core they are given.

A worker that dies mid-task costs that task only: the scheduler reschedules it on
another worker (up to ``distributed.scheduler.allowed-failures`` times, 3 by
default), after which the point is recorded with status ``"error"``.
"""

from __future__ import annotations

import os
from collections.abc import Generator, Sequence
from typing import Any

from confiner.sweep._executors import Call, lost_row
from confiner.sweep._worker import WORKER_ENV, execute

try:
    from distributed import WorkerPlugin
except ImportError:  # pragma: no cover - without the dask extra (only imported with it)
    WorkerPlugin = object  # type: ignore[assignment,misc]


class WorkerEnvironment(WorkerPlugin):
    """Set :data:`WORKER_ENV` on a Dask worker and cap BLAS libraries already loaded."""

    name = "confiner-worker-environment"

    def setup(self, worker: Any) -> None:
        """Called by the worker when the plugin is registered or the worker starts."""
        os.environ.update(WORKER_ENV)
        try:
            from threadpoolctl import threadpool_limits
        except ImportError:  # pragma: no cover - threadpoolctl comes with the fast extra
            return
        threadpool_limits(1)


def worker_environment_of(client: Any) -> dict[str, dict[str, str | None]]:
    """:data:`WORKER_ENV`'s variables as every worker of ``client`` sees them (by address)."""

    def read() -> dict[str, str | None]:
        return {name: os.environ.get(name) for name in WORKER_ENV}

    return dict(client.run(read))


class DaskExecutor:
    """Points on the workers of a Dask ``Client``.

    Parameters
    ----------
    client : distributed.Client
        Connected client (of a local cluster, a scheduler or a batch-system cluster).
    own : bool
        Close the client with the executor.
    cluster : distributed.deploy.Cluster, optional
        A cluster the executor made for itself, closed with it.
    """

    def __init__(self, client: Any, *, own: bool = False, cluster: Any = None) -> None:
        self.client = client
        self.own = own
        self.cluster = cluster
        client.register_plugin(WorkerEnvironment())
        self.dashboard: str | None = getattr(client, "dashboard_link", None)
        workers = len(client.scheduler_info().get("workers", {}))
        self.description = f"dask {client.scheduler.address}, {workers} workers"

    @classmethod
    def connect(cls, address: str) -> DaskExecutor:
        """An executor on the running scheduler at ``address`` (``tcp://host:port``)."""
        from distributed import Client

        return cls(Client(address), own=True)

    @classmethod
    def local(cls, workers: int) -> DaskExecutor:
        """An executor on a fresh :func:`local_cluster` of ``workers`` processes."""
        from distributed import Client

        cluster = local_cluster(workers)
        return cls(Client(cluster), own=True, cluster=cluster)

    def close(self) -> None:
        """Close the client (and the cluster) if the executor opened them."""
        if self.own:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()

    def run(self, calls: Sequence[Call]) -> Generator[tuple[int, dict[str, Any]], None, None]:
        """Submit every call (first ones first); yield rows as they finish."""
        from distributed import as_completed

        futures = {
            self.client.submit(execute, solve, data, pure=False, priority=len(calls) - i): i
            for i, (solve, data) in enumerate(calls)
        }
        pending = set(futures)
        try:
            for future in as_completed(list(futures)):
                index = futures[future]
                pending.discard(future)
                try:
                    row = future.result()
                except Exception as exc:  # KilledWorker: its workers died too often
                    row = lost_row(f"error: {type(exc).__name__}: {exc}")
                future.release()
                yield index, row
        finally:
            if pending:  # interrupted: the cluster stops working on this sweep
                self.client.cancel(list(pending))


def local_cluster(workers: int, **kwargs: Any) -> Any:
    """A ``LocalCluster`` of ``workers`` single-threaded processes with :data:`WORKER_ENV`.

    Keyword arguments go to ``LocalCluster`` (e.g. ``dashboard_address=":8787"``).
    """
    from distributed import LocalCluster

    options: dict[str, Any] = {
        "n_workers": workers,
        "threads_per_worker": 1,
        "processes": True,
        "env": dict(WORKER_ENV),
        "dashboard_address": ":0",
    }
    return LocalCluster(**{**options, **kwargs})


def jobqueue_cluster(system: str = "slurm", **kwargs: Any) -> Any:
    """A dask-jobqueue cluster whose worker jobs run confiner's point solves.

    Each job runs ``processes`` single-threaded worker processes (default: one per
    core of the job) and exports :data:`WORKER_ENV` before starting them. Scale it
    with ``cluster.scale(jobs=N)`` and pass ``Client(cluster)`` to the sweep.

    Parameters
    ----------
    system : {"slurm", "pbs"}
        The batch system (``SLURMCluster`` or ``PBSCluster`` of dask-jobqueue).
    **kwargs
        Passed on, e.g. ``cores=8, memory="16GB", walltime="02:00:00", queue="short",
        account="lab"``.
    """
    import dask_jobqueue

    classes = {"slurm": dask_jobqueue.SLURMCluster, "pbs": dask_jobqueue.PBSCluster}
    if system not in classes:
        raise ValueError(f"system must be one of {', '.join(classes)}, got {system!r}")
    cores = int(kwargs.setdefault("cores", 1))
    kwargs.setdefault("processes", cores)
    prologue = [f"export {name}={value}" for name, value in WORKER_ENV.items()]
    kwargs["job_script_prologue"] = [*prologue, *kwargs.get("job_script_prologue", [])]
    kwargs.setdefault("scheduler_options", {"dashboard_address": ":0"})
    return classes[system](**kwargs)
