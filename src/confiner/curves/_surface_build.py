"""Build a master surface: one independent load-ramp solve per (ratio, second-axis value).

A surface is a stack of master curves, one per value of its second axis: each
column is :func:`confiner.curves._build.curve_tasks` of the configuration with that
value, so its points are curve points (same keys, same aliases). All columns run
as one sweep (:func:`confiner.sweep.run_tasks`: local processes or Dask), every
finished point is written to the checkpoint at once, and a rerun resumes. A
surface's checkpoint is therefore also the checkpoint of each of its curves.
"""

from __future__ import annotations

import datetime as dt
import os
import platform
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from confiner._errors import ConfigError
from confiner._provenance import git_commit
from confiner._version import __version__
from confiner.config import Config
from confiner.curves._build import curve_base_config, curve_tasks, run_points
from confiner.curves._curve import curve_label
from confiner.curves._grid import log_ratio_grid
from confiner.curves._surface_error import surface_leave_one_out
from confiner.curves._surface_interpolate import SurfaceInterpolant
from confiner.curves._surface_table import (
    AXIS_DESCRIPTIONS,
    FORMAT,
    FORMAT_VERSION,
    MasterSurface,
    surface_columns,
)
from confiner.curves._table import COLUMNS

RATIO_KEY = "cell.modulus_ratio"


def check_axis(config: Config, axis: str, values: Sequence[float]) -> list[float]:
    """The second axis' values, checked: a numeric configuration key other than the
    ratio, at least two distinct finite values, each one a valid configuration.

    Raises
    ------
    ConfigError
        Naming the key or the value and what to give instead.
    """
    if axis == RATIO_KEY or axis in ("cell.E_pa", "gel.E_pa"):
        raise ConfigError(
            f"the second axis cannot be {axis} (the first axis is E_cell/E_gel); give "
            "another numeric key, e.g. load.pressure_ratio"
        )
    if not _is_numeric_key(config, axis):
        raise ConfigError(
            f"the second axis {axis!r} is not a numeric configuration key (e.g. "
            "load.pressure_ratio, geometry.gel_height)"
        )
    out = sorted(dict.fromkeys(float(v) for v in values))
    if len(out) < 2 or not all(np.isfinite(out)):
        raise ConfigError(
            f"the second axis {axis} needs at least two distinct finite values, got "
            f"{list(values)!r}"
        )
    for v in out:
        config.with_updates({axis: v})  # ConfigError names the key, value and range
    return out


def _is_numeric_key(config: Config, key: str) -> bool:
    """Whether ``key`` (``section.name``) is a numeric setting of ``config``."""
    section, _, name = key.partition(".")
    current = getattr(getattr(config, section, None), name, None) if name else None
    return isinstance(current, int | float) and not isinstance(current, bool)


def check_tied(config: Config, axis: str, tied: Sequence[str]) -> list[str]:
    """The keys set equal to the second axis at every point (``[tied]`` in a spec),
    checked: numeric configuration keys other than the axis and the ratio.

    Raises
    ------
    ConfigError
        Naming the key.
    """
    out = []
    for key in tied:
        if key in (axis, RATIO_KEY):
            raise ConfigError(f"[tied] {key} is a swept axis; a tied key follows {axis}")
        if not _is_numeric_key(config, key):
            raise ConfigError(f"[tied] {key!r} is not a numeric configuration key")
        out.append(key)
    return out


def column_updates(axis: str, value: float, tied: Sequence[str] = ()) -> dict[str, float]:
    """The configuration updates of one column: the axis and every tied key at ``value``."""
    return {axis: value, **dict.fromkeys(tied, value)}


def surface_tasks(
    config: Config,
    axis: str,
    values: Sequence[float],
    ratios: Iterable[float],
    tied: Sequence[str] = (),
) -> list[Any]:
    """The sweep tasks of a surface: the curve tasks of each column, the axis value
    recorded with each point (``axis`` and ``axis_value``).

    ``tied`` keys take the axis' value at every point, e.g. ``load.displacement``
    with ``geometry.cell_height``: each cap pressed until the far-field gel reaches
    the glass.
    """
    ratio_list = [float(r) for r in ratios]
    tied = check_tied(config, axis, tied)
    tasks = []
    for v in check_axis(config, axis, values):
        for task in curve_tasks(config.with_updates(column_updates(axis, v, tied)), ratio_list):
            fields = {**task.fields, "axis": axis, "axis_value": v}
            tasks.append(
                type(task)(
                    task.config,
                    fields=fields,
                    solve=task.solve,
                    alias=task.alias,
                    priority=(task.fields["ratio"], -v),
                )
            )
    return tasks


def compute_surface_points(
    config: Config,
    axis: str,
    values: Sequence[float],
    ratios: Iterable[float],
    *,
    checkpoint: str | os.PathLike[str] | None = None,
    workers: int = 1,
    executor: Any = None,
    progress: Callable[[dict[str, Any]], None] | None = None,
    bar: bool = False,
    tied: Sequence[str] = (),
) -> list[dict[str, Any]]:
    """Solve the surface points not yet in the checkpoint; return every point.

    Parameters are those of :func:`build_surface`. Returns one record per grid point
    with its ``ratio`` and ``axis_value`` (a point that raised has status ``error``).
    """
    tasks = surface_tasks(config, axis, values, ratios, tied)
    result = run_points(
        tasks,
        "surface",
        checkpoint=checkpoint,
        workers=workers,
        executor=executor,
        progress=progress,
        bar=bar,
    )
    points = []
    for task, entry in zip(result.tasks, result.entries, strict=True):
        if entry is None:  # pragma: no cover - run_tasks returns every point or raises
            raise RuntimeError(f"no point computed for {task.fields}")
        points.append(
            {**entry, "ratio": task.fields["ratio"], "axis_value": task.fields["axis_value"]}
        )
    return points


def surface_label(config: Config, axis: str, tied: Sequence[str] = ()) -> str:
    """Readable name of a surface, e.g. ``axisymmetric-bonded-hemisphere-pressure_ratio``,
    ``axisymmetric-sliding-cap-dh0-cell_height`` (caps pressed by their height)."""
    label, load = curve_label(config), config.load
    if axis == "geometry.cell_height":
        label = label.replace("-hemisphere-", "-cap-", 1)
        if "load.displacement" in tied:
            label = label.replace(f"-d{load.displacement:g}", "-dh0", 1)
    if axis == "load.pressure_ratio" and load.mode == "pressure":
        return label.replace(f"-p{load.pressure_ratio:g}", "-pressure_ratio", 1)
    if axis == "load.displacement" and load.mode == "displacement":
        return label.replace(f"-d{load.displacement:g}", "-displacement", 1)
    return f"{label}-{axis.split('.')[-1]}"


def surface_from_points(
    config: Config, axis: str, points: list[dict[str, Any]], tied: Sequence[str] = ()
) -> MasterSurface:
    """A :class:`MasterSurface` (metadata, valid region, leave-one-out error) from points."""
    base = curve_base_config(config)
    names = surface_columns(axis)
    columns: dict[str, np.ndarray] = {}
    for name in names:
        if name == axis:
            columns[name] = np.array([float(p["axis_value"]) for p in points])
            continue
        values = [p.get(name, "" if name in ("status", "reason") else np.nan) for p in points]
        if name in ("status", "reason"):
            columns[name] = np.array([str(v) for v in values], dtype=object)
        elif name == "newton_iterations":
            columns[name] = np.array(
                [int(v) if isinstance(v, int | float) and np.isfinite(v) else 0 for v in values]
            )
        else:
            columns[name] = np.array(
                [float(v) if isinstance(v, int | float) else np.nan for v in values]
            )
    surface = MasterSurface(axis, _order(columns, axis), {})
    statuses, counts = np.unique(surface.points["status"].astype(str), return_counts=True)
    values = sorted({float(p["axis_value"]) for p in points})
    metadata: dict[str, Any] = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "table_id": "",
        "label": surface_label(base, axis, tied),
        "description": (
            f"lambda_d = Df/D0 over E_cell/E_gel and {axis}; every point is an independent "
            "load-ramp solve from the undeformed state (the physical load path)"
        ),
        "second_axis": {
            "key": axis,
            "description": AXIS_DESCRIPTIONS.get(axis, f"the configuration value {axis}"),
            "values": values,
            "interpolation": "log10" if all(v > 0 for v in values) else "linear",
        },
        "confiner_version": __version__,
        "git_commit": git_commit(),
        "point_git_commits": sorted({str(p.get("git_commit", "not recorded")) for p in points}),
        "created_utc": dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "platform": f"python {platform.python_version()}, numpy {np.__version__}",
        "config_hash": base.digest(),
        "config": base.to_dict(),
        "config_note": f"{axis} in config is not used: the surface's points sweep it"
        + (f" ({', '.join(tied)} follow it)" if tied else ""),
        **({"tied_keys": list(tied)} if tied else {}),
        "mesh_preset": base.mesh.preset,
        "mesh_refinement": base.mesh.refinement,
        "units": {"ratio": COLUMNS["ratio"], axis: metadata_axis_unit(axis), **COLUMNS},
        "status_counts": {str(s): int(c) for s, c in zip(statuses, counts, strict=True)},
        "interpolation": (
            "at a second-axis value, PCHIP along that axis (in log10 when every value is "
            "positive) through each ratio's row, then the 1D curve's PCHIP in log10(ratio) "
            "forward and in lambda_d inverse, over the largest block of converged points; "
            "NaN outside the second axis' range (never extrapolated), opt-in linear "
            "extrapolation along the ratio"
        ),
    }
    metadata.update(_valid_region(surface, metadata))
    surface = MasterSurface(axis, surface.points, metadata)
    metadata["table_id"] = f"{metadata['label']}-{base.digest()[:8]}-{surface.content_hash()[:8]}"
    return surface


def metadata_axis_unit(axis: str) -> str:
    """The unit line of the second axis' column."""
    return AXIS_DESCRIPTIONS.get(axis, f"{axis} (configuration value)")


def _order(columns: dict[str, np.ndarray], axis: str) -> dict[str, np.ndarray]:
    order = np.lexsort((columns[axis], -columns["ratio"]))
    return {k: v[order] for k, v in columns.items()}


def _valid_region(surface: MasterSurface, metadata: Mapping[str, Any]) -> dict[str, Any]:
    """The valid block, the points left out and its effect, the leave-one-out error."""
    ratios, values, _, status = surface.grid()
    try:
        interp = SurfaceInterpolant(MasterSurface(surface.axis, surface.points, dict(metadata)))
    except ValueError as exc:
        return {"valid_region": None, "not_interpolable": str(exc)}
    rows, cols = interp.rows_used, interp.cols_used
    left_out = [
        {"ratio": float(ratios[i]), "axis_value": float(values[j]), "status": str(status[i, j])}
        for i in range(len(ratios))
        for j in range(len(values))
        if not (rows.start <= i < rows.stop and cols.start <= j < cols.stop)
    ]
    bad = [p for p in left_out if p["status"] != "converged"]
    effect = (
        "every point is used"
        if not left_out
        else f"{len(left_out)} point(s) outside the largest block of converged points "
        f"({len(bad)} not converged) are left out: the surface is valid for E_cell/E_gel "
        f"{ratios[rows.stop - 1]:g}..{ratios[rows.start]:g} and {surface.axis} "
        f"{values[cols.start]:g}..{values[cols.stop - 1]:g} only"
    )
    region = {
        "ratio_min": float(ratios[rows.stop - 1]),
        "ratio_max": float(ratios[rows.start]),
        "axis_min": float(values[cols.start]),
        "axis_max": float(values[cols.stop - 1]),
        "lambda_d_min": interp.lambda_range[0],
        "lambda_d_max": interp.lambda_range[1],
        "left_out": left_out,
        "effect": effect,
    }
    out: dict[str, Any] = {"valid_region": region}
    if rows.stop - rows.start >= 3 or cols.stop - cols.start >= 3:
        out["interpolation_error"] = surface_leave_one_out(interp)
    return out


def build_surface(
    config: Config | None = None,
    axis: str = "load.pressure_ratio",
    values: Sequence[float] = (0.01, 0.02, 0.05),
    ratios: Iterable[float] | None = None,
    *,
    checkpoint: str | os.PathLike[str] | None = None,
    workers: int = 1,
    executor: Any = None,
    progress: Callable[[dict[str, Any]], None] | None = None,
    bar: bool = False,
    tied: Sequence[str] = (),
) -> MasterSurface:
    """Compute a master surface lambda_d(E_cell/E_gel, second axis) for one configuration.

    Parameters
    ----------
    config : Config, optional
        Everything but the moduli and the second axis (load mode, shape, base,
        kinematics, nu, mesh, solver). Default: ``Config()``.
    axis : str
        The second axis, a numeric configuration key: ``load.pressure_ratio``
        (P/E_gel, with ``load.mode = "pressure"``) or, e.g., a geometry value.
    values : sequence of float
        The second axis' values (at least two; dimensionless, as the key is).
    ratios : iterable of float, optional
        Modulus ratios E_cell/E_gel; default :func:`log_ratio_grid`.
    checkpoint : path, optional
        Sweep store (JSON lines): points in it are not recomputed (resume).
    workers : int
        Parallel worker processes (ignored when ``executor`` is given).
    executor : optional
        A Dask ``Client``, any :class:`concurrent.futures.Executor`, or a sweep executor.
    progress : callable, optional
        Called with each newly finished point (a dict).
    bar : bool
        Show a progress bar on stderr.
    tied : sequence of str
        Configuration keys set to the second axis' value at every point, e.g.
        ``("load.displacement",)`` with ``axis = "geometry.cell_height"``.

    Returns
    -------
    MasterSurface
        Every grid point with its status; points outside the largest block of
        converged points are kept and left out of the interpolation (the header's
        ``valid_region`` names them and the effect).
    """
    config = config or Config()
    grid = log_ratio_grid() if ratios is None else np.asarray(list(ratios), dtype=float)
    points = compute_surface_points(
        config,
        axis,
        values,
        grid,
        checkpoint=checkpoint,
        workers=workers,
        executor=executor,
        progress=progress,
        bar=bar,
        tied=tied,
    )
    return surface_from_points(config, axis, points, tied)
