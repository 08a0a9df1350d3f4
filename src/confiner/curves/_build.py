"""Build a master curve: one independent load-ramp solve per modulus ratio.

Every point is its own :func:`confiner.simulate` run from the undeformed state
along the piston ramp, so each lies on the physical load-path branch (no
continuation in the modulus ratio, which can end on metastable branches).
Points are independent, so they run in parallel on any
:class:`concurrent.futures.Executor` (processes by default; a Dask
``Client.get_executor()`` works the same), and every finished point is
appended to a JSON-lines checkpoint so an interrupted build resumes.
"""

from __future__ import annotations

import json
import os
import traceback
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from confiner.config import Config

POINT_FIELDS = (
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
    "newton_iterations",
    "wall_time_s",
)


def curve_base_config(config: Config) -> Config:
    """The configuration of a curve: ``config`` with the cell and gel moduli removed.

    Settings the model ignores are normalised too (the base condition of a suspended
    sphere), so that equivalent configurations share one curve.
    """
    updates: dict[str, object] = {"cell.modulus_ratio": None, "cell.E_pa": None, "gel.E_pa": None}
    if config.geometry.cell_shape == "suspended_sphere":
        updates["geometry.cell_base"] = "bonded"
    return config.with_updates(updates)


#: Solver controls that set the cost and the load-step path of a solve but not its
#: answer: halving or quartering the load steps moves lambda_d by < 5e-7
#: (docs/verification.md), the iteration budget and the augmentation limit only decide
#: where a step is cut back or whether a run fails, the linear solver only round-off,
#: the ramp penalty only the intermediate contact compliance (a 40-point curve at 1 and
#: at 0.3: lambda_d within 1.0e-6, energies within 3.4e-8).
PATH_CONTROLS = (
    ("solver", "linear_solver"),
    ("solver", "max_iterations"),
    ("solver", "initial_step"),
    ("solver", "min_step"),
    ("solver", "max_step"),
    ("contact", "max_augmentations"),
    ("contact", "ramp_penalty"),
)


def curve_key(config: Config) -> str:
    """The key a master curve is looked up by: its configuration without moduli and
    with the :data:`PATH_CONTROLS` at their defaults.

    A table therefore stays the table of the default configuration when a solver
    default such as the iteration budget changes, and serves a run whose steps were
    set differently; tolerances, penalties, mesh and physics stay in the key.
    """
    defaults = Config()
    updates = {
        f"{section}.{name}": getattr(getattr(defaults, section), name)
        for section, name in PATH_CONTROLS
    }
    return curve_base_config(config).with_updates(updates).digest()


def solve_point(config_data: dict[str, Any], ratio: float) -> dict[str, Any]:
    """One curve point (runs in a worker): a full load-ramp solve at ``ratio``.

    Never raises: an unexpected error becomes status ``"failed"`` with the
    exception in the reason, so one bad point cannot stop a build.
    """
    from confiner._version import __version__
    from confiner.curves._curve import git_commit
    from confiner.model import simulate  # imported in the worker

    # Provenance of the code that computed this point (a checkpoint may mix runs).
    point: dict[str, Any] = {"ratio": ratio, "confiner_version": __version__}
    point["git_commit"] = git_commit()
    try:
        config = Config.from_dict(config_data).with_updates({"cell.modulus_ratio": ratio})
        result = simulate(config)
        point["status"], point["reason"] = result.status, result.reason
        point.update({name: getattr(result, name) for name in POINT_FIELDS})
    except Exception as exc:  # pragma: no cover - defensive; reported, never hidden
        point["status"] = "failed"
        point["reason"] = f"error: {type(exc).__name__}: {exc}"
        point["traceback"] = traceback.format_exc(limit=5)
    return point


def read_checkpoint(
    path: Path, config_hash: str, key: str | None = None
) -> dict[float, dict[str, Any]]:
    """Points already computed for ``config_hash`` in a JSON-lines checkpoint.

    With ``key`` (the :func:`curve_key`), points whose configuration differed only
    in the :data:`PATH_CONTROLS` count too: a change of a step-control default then
    resumes the build instead of recomputing it (points written before the key was
    recorded match by ``config_hash`` only).
    """
    done: dict[float, dict[str, Any]] = {}
    if not path.exists():
        return done
    for line in path.read_text().splitlines():
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue  # a line cut by an interruption: recomputed
        ratio = float(row["ratio"])
        same = row.get("config_hash") == config_hash
        # A point of this very configuration wins over one from other step controls.
        borrowed = key is not None and row.get("curve_key") == key and ratio not in done
        if same or borrowed:
            done[ratio] = row
    return done


@contextmanager
def _single_threaded_workers() -> Iterator[None]:
    """Worker processes each use one BLAS/MKL thread and serial kernels (they share the cores)."""
    names = (
        "OMP_NUM_THREADS",
        "MKL_NUM_THREADS",
        "OPENBLAS_NUM_THREADS",
        "CONFINER_KERNEL_THREADS",
    )
    saved = {n: os.environ.get(n) for n in names}
    os.environ.update({n: "1" for n in names})
    try:
        yield
    finally:
        for n, v in saved.items():
            if v is None:
                os.environ.pop(n, None)
            else:
                os.environ[n] = v


def compute_points(
    config: Config,
    ratios: Iterable[float],
    *,
    checkpoint: str | os.PathLike[str] | None = None,
    workers: int = 1,
    executor: Executor | None = None,
    progress: Callable[[dict[str, Any]], None] | None = None,
) -> list[dict[str, Any]]:
    """Solve the curve points not yet in the checkpoint; return all points, stiff to soft.

    Parameters
    ----------
    config : Config
        Curve configuration; its modulus settings are ignored.
    ratios : iterable of float
        Modulus ratios E_cell/E_gel.
    checkpoint : path, optional
        JSON-lines file; existing points with the same configuration hash are
        reused and each new point is appended as soon as it is done.
    workers : int
        Worker processes when no ``executor`` is given (1: run in this process).
    executor : concurrent.futures.Executor, optional
        Where to run the points (e.g. ``dask.distributed.Client(...).get_executor()``).
    progress : callable, optional
        Called with each newly finished point.
    """
    base = curve_base_config(config)
    config_hash = base.digest()
    data = base.to_dict()
    wanted = [float(r) for r in ratios]
    path = Path(checkpoint) if checkpoint is not None else None
    key = curve_key(config)
    done = read_checkpoint(path, config_hash, key) if path is not None else {}
    todo = [r for r in wanted if r not in done]
    # Softest (slowest) first keeps the workers busy to the end.
    todo.sort()

    def record(point: dict[str, Any]) -> None:
        point["config_hash"] = config_hash
        point["curve_key"] = key
        done[point["ratio"]] = point
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            with path.open("a") as fh:
                fh.write(json.dumps(point) + "\n")
        if progress is not None:
            progress(point)

    if todo and executor is None and workers <= 1:
        for r in todo:
            record(solve_point(data, r))
    elif todo:
        with _single_threaded_workers():
            own = executor is None
            pool = executor or ProcessPoolExecutor(max_workers=workers)
            try:
                futures: list[Future[dict[str, Any]]] = [
                    pool.submit(solve_point, data, r) for r in todo
                ]
                for fut in as_completed(futures):
                    record(fut.result())
            finally:
                if own:
                    pool.shutdown(cancel_futures=True)
    return sorted((done[r] for r in wanted), key=lambda p: -p["ratio"])
