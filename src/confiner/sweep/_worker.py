"""What runs on a worker: the environment it needs and one never-raising point solve."""

from __future__ import annotations

import os
import platform
import socket
import time
import traceback
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

#: Status of a point whose solve raised or whose worker was lost (not a solver
#: outcome: such points are computed again when the sweep is rerun).
STATUS_ERROR = "error"

#: The environment of a worker process: one BLAS/MKL/OpenMP thread and serial
#: element kernels, because the workers already share the cores.
WORKER_ENV = {
    "OMP_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "CONFINER_KERNEL_THREADS": "1",
}

#: Everything a point records of its :class:`confiner.Result` (dimensionless: D0, E_gel).
RESULT_FIELDS = (
    "status",
    "reason",
    "lambda_d",
    "height",
    "contact_radius",
    "piston_force",
    "piston_pressure",
    "displacement",
    "volume_ratio",
    "energy",
    "min_jacobian",
    "max_penetration",
    "self_intersections",
    "newton_iterations",
    "load_steps",
    "augmentations",
    "wall_time_s",
    "n_nodes",
)

#: A point solve: configuration (nested plain data) -> row of plain data.
Solve = Callable[[dict[str, Any]], dict[str, Any]]


def set_worker_environment() -> None:
    """Set :data:`WORKER_ENV` in this process (a worker's initializer)."""
    os.environ.update(WORKER_ENV)


@contextmanager
def worker_environment() -> Iterator[None]:
    """:data:`WORKER_ENV` in this process while worker processes are started from it."""
    saved = {name: os.environ.get(name) for name in WORKER_ENV}
    os.environ.update(WORKER_ENV)
    try:
        yield
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


def simulate_point(config_data: dict[str, Any]) -> dict[str, Any]:
    """One forward solve of ``config_data`` on its own load ramp from the undeformed state.

    Parameters
    ----------
    config_data : dict
        A configuration as :meth:`confiner.Config.to_dict` gives it.

    Returns
    -------
    dict
        The :data:`RESULT_FIELDS` of the result (dimensionless).
    """
    from confiner.config import Config
    from confiner.model import simulate  # imported in the worker

    result = simulate(Config.from_dict(config_data))
    return {name: getattr(result, name) for name in RESULT_FIELDS}


def execute(solve: Solve, config_data: dict[str, Any]) -> dict[str, Any]:
    """Run ``solve(config_data)`` and time it; never raises.

    An exception becomes status ``"error"`` with the exception in the reason and a
    short traceback, so that one bad point cannot stop a sweep. The row gets
    ``timings`` (``started``/``finished``: UTC; ``task_s``: the task's wall time in
    s, the solve's own is ``wall_time_s``) and ``provenance`` (host, process id,
    confiner and Python versions of the worker).
    """
    from confiner._version import __version__

    started, clock = _utc(), time.perf_counter()
    try:
        row = dict(solve(config_data))
    except Exception as exc:
        row = {
            "status": STATUS_ERROR,
            "reason": f"error: {type(exc).__name__}: {exc}",
            "traceback": traceback.format_exc(limit=5),
        }
    row["timings"] = {"started": started, "finished": _utc(), "task_s": time.perf_counter() - clock}
    row["provenance"] = {
        "host": socket.gethostname(),
        "pid": os.getpid(),
        "confiner_version": __version__,
        "python": platform.python_version(),
    }
    return row


def _utc() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
