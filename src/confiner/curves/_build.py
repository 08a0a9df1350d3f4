"""Build a master curve: one independent load-ramp solve per modulus ratio.

Every point is its own :func:`confiner.simulate` run from the undeformed state
along the piston ramp, so each lies on the physical load-path branch (no
continuation in the modulus ratio, which can end on metastable branches).
Points are independent: they run as a sweep (:mod:`confiner.sweep`: local
processes by default, or a Dask cluster), and every finished point is written to
the checkpoint (a sweep store) at once, so an interrupted build resumes.
"""

from __future__ import annotations

import functools
import hashlib
import os
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from confiner.config import Config
from confiner.curves._parameter import (
    DEFAULT_PARAMETER,
    check_parameter_config,
    curve_parameter,
    normalised_for,
)
from confiner.sweep import Store, SweepResult, Task, run_tasks, simulate_point


def curve_base_config(config: Config, parameter: str = DEFAULT_PARAMETER) -> Config:
    """The configuration of a curve: ``config`` without the curve's own parameter.

    A curve over the modulus ratio (the default) drops the cell and gel moduli; a
    curve over another ``parameter`` (``"cell.cortex_tension"``) sets that one to its
    default and keeps the rest. Settings the model ignores are normalised too (the
    base condition of a suspended sphere), so that equivalent configurations share
    one curve.
    """
    spec = curve_parameter(parameter)
    check_parameter_config(config, spec)
    config = normalised_for(config, spec)
    if config.geometry.cell_shape == "suspended_sphere":
        config = config.with_updates({"geometry.cell_base": "bonded"})
    return config


def curve_hash(config: Config, parameter: str = DEFAULT_PARAMETER) -> str:
    """The hash of a curve's configuration: its digest, with the parameter's name
    mixed in for a curve over anything but the modulus ratio (whose hashes are
    today's), so that two curves over different parameters never share points."""
    digest = curve_base_config(config, parameter).digest()
    return _with_parameter(digest, parameter)


def _with_parameter(digest: str, parameter: str) -> str:
    key = curve_parameter(parameter).key
    if key == DEFAULT_PARAMETER:
        return digest
    return hashlib.sha256(f"{digest}|{key}".encode()).hexdigest()[:16]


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


def curve_key(config: Config, parameter: str = DEFAULT_PARAMETER) -> str:
    """The key a master curve is looked up by: its configuration without moduli (or
    without its ``parameter``) and with the :data:`PATH_CONTROLS` at their defaults.

    A table therefore stays the table of the default configuration when a solver
    default such as the iteration budget changes, and serves a run whose steps were
    set differently; tolerances, penalties, mesh and physics stay in the key.
    """
    defaults = Config()
    updates = {
        f"{section}.{name}": getattr(getattr(defaults, section), name)
        for section, name in PATH_CONTROLS
    }
    digest = curve_base_config(config, parameter).with_updates(updates).digest()
    return _with_parameter(digest, parameter)


def solve_point(config_data: dict[str, Any], ratio: float) -> dict[str, Any]:
    """One curve point (runs in a worker): a full load-ramp solve at ``ratio``.

    Returns the ratio and :data:`confiner.sweep.RESULT_FIELDS`; the sweep engine
    adds the key, commit, timings and provenance (and turns an exception into a
    point with status ``"error"``, so one bad point cannot stop a build).
    """
    config = Config.from_dict(config_data).with_updates({"cell.modulus_ratio": ratio})
    return {"ratio": ratio, **simulate_point(config.to_dict())}


def _solve_task(config_data: dict[str, Any]) -> dict[str, Any]:
    """The sweep's solve of a curve task (its configuration carries the ratio)."""
    return solve_point(config_data, float(config_data["cell"]["modulus_ratio"]))


def _solve_parameter_task(parameter: str, config_data: dict[str, Any]) -> dict[str, Any]:
    """The sweep's solve of a task of a curve over ``parameter`` (its configuration
    carries the value; recorded as the point's ``ratio``, the curve's axis value)."""
    section, _, name = parameter.partition(".")
    return {"ratio": float(config_data[section][name]), **simulate_point(config_data)}


def curve_tasks(
    config: Config, ratios: Iterable[float], parameter: str = DEFAULT_PARAMETER
) -> list[Task]:
    """The sweep tasks of a curve: one per value, on ``config`` without its moduli
    (or without its ``parameter``).

    Each records ``ratio`` (the curve's axis value: E_cell/E_gel, or the
    parameter's value), ``config_hash`` (of the curve's configuration, see
    :func:`curve_hash`) and ``curve_key``; its alias (``curve_key@ratio``) lets a
    point computed with other :data:`PATH_CONTROLS` stand in for it. A curve over
    another parameter records it as ``parameter`` too.
    """
    key_name = curve_parameter(parameter).key
    base = curve_base_config(config, key_name)
    config_hash, key = curve_hash(config, key_name), curve_key(config, key_name)
    default = key_name == DEFAULT_PARAMETER
    solve = _solve_task if default else functools.partial(_solve_parameter_task, key_name)
    extra = {} if default else {"parameter": key_name}
    return [
        Task(
            base.with_updates({key_name: r}),
            fields={"ratio": r, "config_hash": config_hash, "curve_key": key, **extra},
            solve=solve,
            alias=f"{key}@{r!r}",
            priority=(r,),
        )
        for r in dict.fromkeys(float(r) for r in ratios)
    ]


def _adopt_legacy(tasks: list[Task]) -> Callable[[dict[str, Any]], dict[str, Any]]:
    """Give the lines of confiner <= 0.3's curve checkpoints (no ``key``) the store's
    ``key`` (when they are points of these tasks' configuration) and ``alias``."""
    keys = {(t.fields["config_hash"], t.fields["ratio"]): t.key for t in tasks}

    def adopt(row: dict[str, Any]) -> dict[str, Any]:
        if "key" in row or "ratio" not in row:
            return row
        ratio, row = float(row["ratio"]), dict(row)
        key = keys.get((row.get("config_hash"), ratio))
        if key is not None:
            row["key"] = key
        if row.get("curve_key"):
            row["alias"] = f"{row['curve_key']}@{ratio!r}"
        return row

    return adopt


def read_checkpoint(
    path: Path, config_hash: str, key: str | None = None
) -> dict[float, dict[str, Any]]:
    """Points already computed for ``config_hash`` in a checkpoint (a sweep store).

    With ``key`` (the :func:`curve_key`), points whose configuration differed only
    in the :data:`PATH_CONTROLS` count too: a change of a step-control default then
    resumes the build instead of recomputing it (points written before the key was
    recorded match by ``config_hash`` only). Cut or altered lines are left out.
    """
    done: dict[float, dict[str, Any]] = {}
    for row in Store(path).rows():
        if "ratio" not in row:
            continue
        ratio = float(row["ratio"])
        same = row.get("config_hash") == config_hash
        # A point of this very configuration wins over one from other step controls.
        borrowed = key is not None and row.get("curve_key") == key and ratio not in done
        if same or borrowed:
            done[ratio] = row
    return done


def compute_points(
    config: Config,
    ratios: Iterable[float],
    *,
    checkpoint: str | os.PathLike[str] | None = None,
    workers: int = 1,
    executor: Any = None,
    progress: Callable[[dict[str, Any]], None] | None = None,
    bar: bool = False,
    parameter: str = DEFAULT_PARAMETER,
) -> list[dict[str, Any]]:
    """Solve the curve points not yet in the checkpoint; return all points, largest
    value (stiff) first.

    The points run through :func:`confiner.sweep.run_tasks`; the checkpoint is a
    sweep store, and points of any code commit are reused (a table is rebuilt from
    its checkpoint; delete the file to recompute).

    Parameters
    ----------
    config : Config
        Curve configuration; its modulus settings are ignored.
    ratios : iterable of float
        Modulus ratios E_cell/E_gel (or values of ``parameter``).
    checkpoint : path, optional
        JSON-lines store; existing points with the same configuration hash (or
        differing only in step controls) are reused and each new point is
        written as soon as it is done. Default: a temporary store.
    workers : int
        Worker processes when no ``executor`` is given (1: run in this process).
    executor : optional
        Where to run the points: a Dask ``Client``, any
        :class:`concurrent.futures.Executor`, or a sweep executor.
    progress : callable, optional
        Called with each newly finished point.
    bar : bool
        Show a progress bar on stderr.
    parameter : str
        The configuration key the curve runs over (``confiner.curves.PARAMETERS``); default
        ``"cell.modulus_ratio"``.
    """
    wanted = [float(r) for r in ratios]
    tasks = curve_tasks(config, wanted, parameter)
    result = run_points(
        tasks,
        "curve",
        checkpoint=checkpoint,
        workers=workers,
        executor=executor,
        progress=progress,
        bar=bar,
    )
    by_ratio = {t.fields["ratio"]: e for t, e in zip(result.tasks, result.entries, strict=True)}
    return sorted((_point(by_ratio[r], r) for r in wanted), key=lambda p: -p["ratio"])


def run_points(
    tasks: list[Task],
    label: str,
    *,
    checkpoint: str | os.PathLike[str] | None,
    workers: int,
    executor: Any,
    progress: Callable[[dict[str, Any]], None] | None,
    bar: bool,
) -> SweepResult:
    """Run a table's points (:func:`curve_tasks`, or a surface's) through
    :func:`confiner.sweep.run_tasks` over the ``checkpoint`` store (default: a
    temporary one), points of any code commit and of the legacy keys reused.

    ``label`` names the table in the progress bar (``curve``, ``surface``); the other
    parameters are :func:`compute_points`' (``progress``: the callback per point,
    ``bar``: the progress bar).
    """
    with tempfile.TemporaryDirectory() as tmp:
        store = Store(checkpoint if checkpoint is not None else Path(tmp) / "points.jsonl")
        return run_tasks(
            tasks,
            store,
            executor=executor,
            workers=workers,
            any_commit=True,
            adopt=_adopt_legacy(tasks),
            progress=bar,
            label=label,
            callback=progress,
        )


def _point(entry: dict[str, Any] | None, ratio: float) -> dict[str, Any]:
    """A curve point from its store record (the record as it is, with its ratio)."""
    if entry is None:  # pragma: no cover - run_tasks returns every point or raises
        raise RuntimeError(f"no point computed at {ratio:g}")
    return {**entry, "ratio": float(entry.get("ratio", ratio))}
