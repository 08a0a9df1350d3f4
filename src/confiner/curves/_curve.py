"""Assemble computed points into a :class:`MasterCurve` with full provenance."""

from __future__ import annotations

import datetime as dt
import os
import platform
from collections.abc import Callable, Iterable
from typing import Any

import numpy as np

from confiner._provenance import git_commit
from confiner._version import __version__
from confiner.config import CellConfig, Config, GelConfig
from confiner.curves._build import compute_points, curve_base_config, curve_hash
from confiner.curves._grid import log_ratio_grid
from confiner.curves._interpolate import leave_one_out_error, valid_run
from confiner.curves._parameter import DEFAULT_PARAMETER, curve_parameter
from confiner.curves._table import COLUMNS, FORMAT, FORMAT_VERSION, MasterCurve


def curve_label(config: Config, parameter: str = DEFAULT_PARAMETER) -> str:
    """Readable name of a curve configuration, e.g. ``axisymmetric-bonded-hemisphere-d0.5``;
    a curve over another parameter ends in it, after the cell model, e.g.
    ``axisymmetric-bonded-hemisphere-d0.5-cortex_shell-fluid-cortex_tension``."""
    label = _configuration_label(config)
    spec = curve_parameter(parameter)
    if spec.key == DEFAULT_PARAMETER:
        return label
    cell = config.cell
    model = f"-{cell.model}-{cell.interior}" if cell.model == "cortex_shell" else ""
    return f"{label}{model}-{spec.name}"


def _configuration_label(config: Config) -> str:
    g, m, load = config.geometry, config.model, config.load
    if g.cell_shape != "attached_hemisphere":
        shape = "sphere"
    elif g.cell_height != 0.5:
        shape = f"{g.cell_base}-cap{g.cell_height:g}"
    else:
        shape = f"{g.cell_base}-hemisphere"
    load_part = (
        f"d{load.displacement:g}" if load.mode == "displacement" else f"p{load.pressure_ratio:g}"
    )
    laws = "".join(
        f"-{name}-{_law_tag(section)}"
        for name, section in (("cell", config.cell), ("gel", config.gel))
        if section.material != "neo_hooke"
    )
    return f"{m.kinematics}-{shape}-{load_part}{laws}"


def _law_tag(section: CellConfig | GelConfig) -> str:
    """Short name of a non-default material law, e.g. ``mooney_rivlin0.5``, ``ogden5``."""
    if section.material == "mooney_rivlin":
        return f"mooney_rivlin{section.mooney_rivlin_c01_fraction:g}"
    if section.material == "ogden":
        terms = "_".join(
            f"{a:g}" if f == 1.0 else f"{a:g}x{f:g}"
            for a, f in zip(section.ogden_alpha, section.ogden_mu_fractions, strict=True)
        )
        return f"ogden{terms}"
    return section.material


def curve_from_points(
    config: Config, points: list[dict[str, Any]], parameter: str = DEFAULT_PARAMETER
) -> MasterCurve:
    """A :class:`MasterCurve` (with metadata and interpolation error) from computed points.

    ``parameter`` is the configuration key the curve runs over (each point's value
    under ``"ratio"``); the modulus ratio by default.
    """
    spec = curve_parameter(parameter)
    base = curve_base_config(config, spec.key)
    columns: dict[str, np.ndarray] = {}
    for name in COLUMNS:
        values = [p.get(name, "" if name in ("status", "reason") else np.nan) for p in points]
        if name in ("status", "reason"):
            columns[name] = np.array(values, dtype=object)
        elif name == "newton_iterations":
            columns[name] = np.array([int(v) if np.isfinite(v) else 0 for v in values])
        else:
            columns[name] = np.array(values, dtype=float)
    extra: dict[str, Any] = {} if spec.key == DEFAULT_PARAMETER else {"parameter": spec.key}
    curve = MasterCurve(columns, dict(extra))
    idx = valid_run(curve)
    statuses, counts = np.unique(columns["status"].astype(str), return_counts=True)
    metadata: dict[str, Any] = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "table_id": "",
        **extra,
        "label": curve_label(base, spec.key),
        "description": (
            f"lambda_d = Df/D0 against {spec.symbol}; every point is an independent "
            "load-ramp solve from the undeformed state (the physical load path)"
        ),
        "confiner_version": __version__,
        "git_commit": git_commit(),
        "point_git_commits": sorted({str(p.get("git_commit", "not recorded")) for p in points}),
        "created_utc": dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "platform": f"python {platform.python_version()}, numpy {np.__version__}",
        "config_hash": curve_hash(base, spec.key),
        "config": base.to_dict(),
        "mesh_preset": base.mesh.preset,
        "mesh_refinement": base.mesh.refinement,
        "units": _units(spec.key),
        "status_counts": {str(s): int(c) for s, c in zip(statuses, counts, strict=True)},
        "interpolation": (
            f"PCHIP (monotone cubic Hermite) in log10({spec.column}) over the longest run of "
            "converged points; NaN outside unless extrapolation is asked for"
        ),
    }
    if len(idx) >= 2:
        metadata["valid_region"] = {
            "ratio_min": float(columns["ratio"][idx].min()),
            "ratio_max": float(columns["ratio"][idx].max()),
            "lambda_d_min": float(columns["lambda_d"][idx].min()),
            "lambda_d_max": float(columns["lambda_d"][idx].max()),
        }
    if len(idx) >= 3:
        metadata["interpolation_error"] = leave_one_out_error(curve)
    curve = MasterCurve(columns, metadata)
    metadata["table_id"] = f"{metadata['label']}-{base.digest()[:8]}-{curve.content_hash()[:8]}"
    return curve


def _units(parameter: str) -> dict[str, str]:
    """The columns' units in file order; the first is the parameter's own column."""
    spec = curve_parameter(parameter)
    if spec.key == DEFAULT_PARAMETER:
        return dict(COLUMNS)
    return {
        (spec.column if k == "ratio" else k): (spec.unit if k == "ratio" else v)
        for k, v in COLUMNS.items()
    }


def build_curve(
    config: Config | None = None,
    ratios: Iterable[float] | None = None,
    *,
    checkpoint: str | os.PathLike[str] | None = None,
    workers: int = 1,
    executor: Any = None,
    progress: Callable[[dict[str, Any]], None] | None = None,
    bar: bool = False,
    parameter: str = DEFAULT_PARAMETER,
) -> MasterCurve:
    """Compute a master curve lambda_d(E_cell/E_gel), or lambda_d against another
    ``parameter``, for one configuration.

    Parameters
    ----------
    config : Config, optional
        Everything but the moduli (load, shape, base, kinematics, nu, mesh,
        solver); for a curve over another parameter, everything but that one.
        Default: ``Config()``.
    ratios : iterable of float, optional
        Modulus ratios (or values of ``parameter``); default :func:`log_ratio_grid`
        (100 to 0.01, 6 per decade; the cortical tension: 1 to 1e-3).
    checkpoint : path, optional
        Sweep store (JSON lines): reused points are not recomputed (resume).
    workers : int
        Parallel worker processes (ignored when ``executor`` is given).
    executor : optional
        A Dask ``Client`` to scale out (its workers get the worker settings), any
        :class:`concurrent.futures.Executor`, or a :mod:`confiner.sweep` executor.
    progress : callable, optional
        Called with each finished point (a dict).
    bar : bool
        Show a progress bar (points, failures, ETA) on stderr.
    parameter : str
        The configuration key the curve runs over: ``"cell.modulus_ratio"``
        (default) or ``"cell.cortex_tension"`` (T/(E_gel D0), a cortex-shell cell).

    Returns
    -------
    MasterCurve
        Every point with its status; non-converged points are kept (NaN values,
        status and reason) and excluded from interpolation.
    """
    config = config or Config()
    spec = curve_parameter(parameter)
    if ratios is None:
        grid = log_ratio_grid(spec.high, spec.low)
    else:
        grid = np.asarray(list(ratios), dtype=float)
    points = compute_points(
        config,
        grid,
        checkpoint=checkpoint,
        workers=workers,
        executor=executor,
        progress=progress,
        bar=bar,
        parameter=spec.key,
    )
    return curve_from_points(config, points, spec.key)


def curves_from_store(store: str | os.PathLike[str]) -> list[MasterCurve]:
    """The master curves in a finished sweep store, one per configuration.

    The points of the store are grouped by their configuration without moduli
    (:func:`curve_base_config`); each group is one curve over its modulus ratios.
    A sweep over further axes (say ``cell.nu`` and ``model.kinematics``) gives one
    curve per combination of them. The latest record of each point counts;
    points with status ``"error"`` are left out.

    Parameters
    ----------
    store : path
        A store written by :func:`confiner.sweep.run_sweep` (``confiner sweep``).

    Returns
    -------
    list of MasterCurve
        In the order of their first point in the store.

    Raises
    ------
    ValueError
        If no point of the store records its configuration.
    """
    from confiner.sweep import Store, select_rows

    rows = select_rows(Store(store).rows(), None, None)
    groups: dict[str, tuple[Config, list[dict[str, Any]]]] = {}
    for row in rows.values():
        if not isinstance(row.get("config"), dict):
            continue
        config = Config.from_dict(row["config"])
        base = curve_base_config(config)
        point = {**row, "ratio": float(config.modulus_ratio)}
        groups.setdefault(base.digest(), (base, []))[1].append(point)
    if not groups:
        raise ValueError(
            f"no point in {os.fspath(store)!r} records its configuration (a sweep store "
            "from `confiner sweep` does; for a curve checkpoint use --checkpoint)"
        )
    return [
        curve_from_points(base, sorted(points, key=lambda p: -p["ratio"]))
        for base, points in groups.values()
    ]
