"""Sweeps: grids of independent forward solves, on local processes or Dask, in a store
that loses nothing.

Every grid of solves in confiner runs here: the master curves
(:func:`confiner.curves.build_curve`), the verification studies (``make verify``)
and a user's own grids (``confiner sweep SPEC.toml --out STORE``). See
``docs/sweeps.md``.

Examples
--------
>>> from confiner.sweep import Grid
>>> grid = Grid(axes={"cell.modulus_ratio": [1.0, 0.1]}, fixed={"mesh.preset": "coarse"})
>>> len(grid)
2
"""

from typing import Any

from confiner.sweep._executors import FuturesExecutor, LocalExecutor, SweepExecutor
from confiner.sweep._grid import Grid
from confiner.sweep._run import (
    SweepResult,
    Task,
    commit_id,
    resolve_executor,
    run_sweep,
    run_tasks,
    select_rows,
)
from confiner.sweep._store import Store, StoreScan
from confiner.sweep._worker import (
    RESULT_FIELDS,
    STATUS_ERROR,
    WORKER_ENV,
    execute,
    simulate_point,
    worker_environment,
)

#: The Dask side, imported on first use (it needs the ``dask`` extra).
_DASK = ("DaskExecutor", "WorkerEnvironment", "jobqueue_cluster", "local_cluster")


def __getattr__(name: str) -> Any:
    if name in _DASK:
        from confiner.sweep._run import _dask_module

        return getattr(_dask_module(), name)
    raise AttributeError(f"module 'confiner.sweep' has no attribute {name!r}")


__all__ = [
    "RESULT_FIELDS",
    "STATUS_ERROR",
    "WORKER_ENV",
    "DaskExecutor",
    "FuturesExecutor",
    "Grid",
    "LocalExecutor",
    "Store",
    "StoreScan",
    "SweepExecutor",
    "SweepResult",
    "Task",
    "WorkerEnvironment",
    "commit_id",
    "execute",
    "jobqueue_cluster",
    "local_cluster",
    "resolve_executor",
    "run_sweep",
    "run_tasks",
    "select_rows",
    "simulate_point",
    "worker_environment",
]
