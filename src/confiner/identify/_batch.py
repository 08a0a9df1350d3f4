"""Batch identification: a measurement table in, the same table with moduli out.

Input: CSV, TSV or Excel with the columns ``cell_id, d0_um, df_um, e_gel_kpa``
and optionally ``pressure_kpa, h0_um, group, dish, sigma_d_um, sigma_e_gel_rel``; other
columns are carried through unchanged. A column mapping renames a lab's own
columns onto these names; a Fiji/ImageJ Results export (one row per object per
frame) is paired into cells (see :mod:`confiner.identify._fiji`). Every row is
validated on its own: a bad row gets ``status = "invalid_input: <reason>"``, an
implausible one ``implausible``, and the others are still computed. A user's
column is never replaced: an input column that carries an output's name
(``status``, ``lambda_d``, ...) is kept as ``input_<name>``. Outputs are written
atomically, never over an input, and carry provenance (input file hash, table
identifier, package version) in a sidecar file.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import logging
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from confiner._errors import MeasurementTableError, UsageError
from confiner._version import __version__
from confiner.curves import CurveInterpolant, MasterCurve, MasterSurface, SurfaceInterpolant
from confiner.identify._elongated import ELONGATED_COLUMNS, area_equivalent_columns, has_axes
from confiner.identify._fiji import fiji_measurements, is_fiji_results
from confiner.identify._lookup import _is_surface, identify_cells
from confiner.identify._read import empty_cells, numeric_column, read_table
from confiner.identify._results_file import check_results_path, write_results

LOG = logging.getLogger("confiner.identify")

REQUIRED = ("d0_um", "df_um", "e_gel_kpa")
OPTIONAL = (
    "cell_id",
    "pressure_kpa",
    "h0_um",
    "group",
    "sigma_d_um",
    "sigma_e_gel_rel",
    "sigma_h0_um",
    "sigma_pressure_kpa",
)
OUTPUT = ("lambda_d", "e_cell_pa", "e_cell_low_pa", "e_cell_high_pa", "status", "note")

IMAGEJ_MAPPING: dict[str, str] = {"Label": "cell_id", "Feret_0": "d0_um", "Feret_f": "df_um"}
"""Mapping for a *wide* table with one row per cell and Feret columns of two frames
named ``Feret_0``/``Feret_f``. Fiji's own Results export (one row per object per
frame) is recognised and paired without a mapping (:func:`fiji_measurements`)."""


@dataclass
class BatchReport:
    """Summary of a batch identification.

    Attributes
    ----------
    n_rows : int
        Cells in the table.
    counts : dict
        Rows per status kind (``ok``, ``implausible``, ...).
    output : pathlib.Path or None
        The results file written (None when none was asked for, or when no row
        could be computed: an earlier file is then left as it was).
    provenance : dict
        What the sidecar file holds.
    renamed : dict
        Input columns kept under a new name because an output has their name.
    """

    n_rows: int
    counts: dict[str, int]
    output: Path | None
    provenance: dict[str, Any] = field(default_factory=dict)
    renamed: dict[str, str] = field(default_factory=dict)

    @property
    def n_computed(self) -> int:
        """Rows with a modulus (``ok``, ``implausible`` or ``extrapolated``)."""
        return sum(v for k, v in self.counts.items() if k not in ("invalid_input", "out_of_range"))


def _surface_provenance(surface: MasterSurface) -> dict[str, Any]:
    """What the sidecar says of a master surface: its axes, region and interpolation error."""
    from confiner.identify._surface_lookup import axis_input

    spec = axis_input(surface)
    error = dict(surface.metadata.get("interpolation_error") or {})
    error.pop("per_point", None)
    return {
        "table_kind": "master surface",
        "second_axis": surface.metadata.get("second_axis", {}),
        spec.column: f"used: {spec.symbol} = {spec.column} / {spec.per}, the surface's second axis",
        "valid_region": {
            k: v for k, v in (surface.metadata.get("valid_region") or {}).items() if k != "left_out"
        },
        "interpolation_error_leave_one_out": error,
    }


def file_sha256(path: str | os.PathLike[str]) -> str:
    """SHA-256 of a file's bytes (provenance of inputs)."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _unique(name: str, taken: set[str]) -> str:
    candidate, k = f"input_{name}", 2
    while candidate in taken:
        candidate, k = f"input_{name}_{k}", k + 1
    return candidate


def read_measurements(
    path: str | os.PathLike[str],
    *,
    column_map: Mapping[str, str] | None = None,
    sheet: str | int | None = None,
    fiji: Mapping[str, Any] | None = None,
    supplied: tuple[str, ...] = (),
) -> pd.DataFrame:
    """Read a CSV/TSV/Excel measurement table and rename mapped columns.

    Parameters
    ----------
    path : path
        ``.csv``, ``.tsv``/``.txt`` or ``.xlsx``; encoding, separator and decimal
        comma are recognised (see :mod:`confiner.identify._read`). Nothing is a
        comment: ``#1`` is a cell id.
    column_map : mapping, optional
        ``{source_column: canonical_name}``, e.g. ``{"Feret_before": "d0_um"}``.
    sheet : str or int, optional
        Excel sheet (an error for a text file).
    fiji : mapping, optional
        Options of :func:`fiji_measurements` (``diameter``, ``frames``,
        ``pair_by``, ``max_drift``). A Fiji Results table (``Feret``/``Area``
        columns, no ``d0_um``) is recognised without it.
    supplied : tuple of str
        Required columns that the caller gives for the whole table (e.g.
        ``("e_gel_kpa",)`` from ``--e-gel-kpa``): not required in the file.

    Raises
    ------
    MeasurementTableError
        If the file cannot be read or a required column is missing (the
        message lists the columns found).
    """
    path = Path(path)
    frame = read_table(path, sheet=sheet)
    if column_map:
        unknown = [c for c in column_map if c not in frame.columns]
        if unknown:
            raise MeasurementTableError(
                f"{path}: mapped column(s) {', '.join(map(repr, unknown))} not in the file; "
                f"it has {', '.join(map(repr, frame.columns))}"
            )
        frame = frame.rename(columns=dict(column_map))
    if fiji is not None or is_fiji_results(frame):
        try:
            frame = fiji_measurements(frame, **dict(fiji or {}))
        except MeasurementTableError as exc:
            raise MeasurementTableError(f"{path}: {exc}") from None
    missing = [c for c in REQUIRED if c not in frame.columns and c not in supplied]
    if has_axes(frame.columns):  # an elongated cell's axes (some of them alone: refused)
        missing = [c for c in missing if c not in ("d0_um", "df_um")]
    if missing:
        raise MeasurementTableError(
            f"{path}: required column(s) {', '.join(missing)} missing; the file has "
            f"{', '.join(map(repr, frame.columns))} (rename with a column mapping, "
            "e.g. --map 'D before=d0_um', or give --e-gel-kpa for the whole file)"
        )
    if "cell_id" not in frame.columns:
        frame.insert(0, "cell_id", [str(i + 1) for i in range(len(frame))])
    return frame


def _numeric(frame: pd.DataFrame, name: str, default: float) -> np.ndarray:
    if name not in frame.columns:
        return np.full(len(frame), default)
    values = numeric_column(frame, name)
    # An empty optional cell means "not given"; text that is not a number stays NaN (invalid).
    if name in OPTIONAL:
        values = np.where(empty_cells(frame, name), default, values)
    return values


def _fill(frame: pd.DataFrame, name: str, value: float | None, option: str) -> pd.DataFrame:
    """A whole-file value given as an option becomes a column (never over the file's own)."""
    if value is None:
        return frame
    if name in frame.columns:
        raise UsageError(
            f"the table already has a {name} column; drop {option}, or remove the column"
        )
    out = frame.copy()
    out[name] = value
    return out


def identify_frame(
    frame: pd.DataFrame,
    curve: MasterCurve | CurveInterpolant | MasterSurface | SurfaceInterpolant | None = None,
    *,
    pixel_size_um: float | None = None,
    diameter_scale: float | None = None,
    e_gel_kpa: float | None = None,
    sigma_d_um: float | None = None,
    sigma_e_gel_rel: float | None = None,
    pressure_kpa: float | None = None,
    h0_um: float | None = None,
    sigma_h0_um: float | None = None,
    **options: Any,
) -> pd.DataFrame:
    """Identify every row of a measurement frame (see :func:`identify_cells` for options).

    Parameters
    ----------
    frame : pandas.DataFrame
        Columns ``d0_um, df_um, e_gel_kpa`` (or the options below) and any others.
    curve : MasterCurve, CurveInterpolant, MasterSurface or SurfaceInterpolant, optional
        Default: the shipped curve of the default configuration. A master surface
        takes each row's second input from its column (``pressure_kpa`` for a surface
        over P/E_gel, ``h0_um`` over h0/D0, see :data:`confiner.identify.AXIS_INPUTS`).
    pixel_size_um : float, optional
        The diameter columns hold pixels of this size (µm). They are kept as
        ``d0_px``/``df_px`` and ``d0_um``/``df_um`` hold µm; ``sigma_d_um`` is in
        µm already and is not scaled. ``diameter_scale`` is the older name.
    e_gel_kpa, sigma_d_um, sigma_e_gel_rel, pressure_kpa, h0_um, sigma_h0_um : float, optional
        One value for the whole table, where the table has no such column.
    **options
        ``method``, ``confidence``, ``n_samples``, ``extrapolate``, ...

    Returns
    -------
    pandas.DataFrame
        The input columns (any named as an output kept as ``input_<name>``,
        listed in ``attrs["renamed"]``) followed by :data:`OUTPUT`.
    """
    scale = pixel_size_um if pixel_size_um is not None else diameter_scale
    if scale is not None and not (np.isfinite(scale) and scale > 0):
        raise UsageError(f"the pixel size must be > 0 µm, got {scale!r}")
    from confiner.identify._tension import TENSION_OUTPUT, is_tension_curve

    tension = not _is_surface(curve) and curve is not None and is_tension_curve(curve)
    taken = set(frame.columns)
    outputs = TENSION_OUTPUT if tension else OUTPUT
    renamed = {c: _unique(c, taken) for c in outputs if c in frame.columns}
    work = frame.rename(columns=renamed)
    work = _fill(work, "e_gel_kpa", e_gel_kpa, "--e-gel-kpa")
    work = _fill(work, "sigma_d_um", sigma_d_um, "--sigma-d-um")
    work = _fill(work, "sigma_e_gel_rel", sigma_e_gel_rel, "--sigma-e-gel-rel")
    if scale is not None and scale != 1.0:
        lengths = ("d0", "df", *(c.removesuffix("_um") for c in ELONGATED_COLUMNS))
        for name in (n for n in lengths if f"{n}_um" in work.columns):
            if f"{name}_px" in work.columns:
                raise UsageError(f"the table has a {name}_px column already; rename it")
            px = work[f"{name}_um"]
            position = int(list(work.columns).index(f"{name}_um"))
            work = work.drop(columns=f"{name}_um")
            work.insert(position, f"{name}_px", px)
            work.insert(position + 1, f"{name}_um", _numeric(work, f"{name}_px", np.nan) * scale)
    work = _fill(work, "pressure_kpa", pressure_kpa, "--pressure-kpa")
    work = _fill(work, "h0_um", h0_um, "--h0-um")
    work = _fill(work, "sigma_h0_um", sigma_h0_um, "--sigma-h0-um")
    elongated = None
    if has_axes(work.columns):  # all four axes (some of them alone: a UsageError)
        both = [c for c in ("d0_um", "df_um") if c in work.columns]
        if both:
            raise UsageError(
                f"the table has both {' and '.join(both)} and an elongated cell's outline "
                f"axes ({', '.join(ELONGATED_COLUMNS)}); give either d0_um, df_um (a round "
                "cell's diameters) or the four axes, not both: drop or rename the others"
            )
        work, elongated = area_equivalent_columns(work, curve)
    ident: Any
    if _is_surface(curve):
        ident = _identify_on_surface(work, curve, **options)
    elif tension:
        from confiner.identify._tension import identify_tension

        ident = identify_tension(
            _numeric(work, "d0_um", np.nan),
            _numeric(work, "df_um", np.nan),
            _numeric(work, "e_gel_kpa", np.nan),
            sigma_d_um=_numeric(work, "sigma_d_um", 0.0),
            sigma_e_gel_rel=_numeric(work, "sigma_e_gel_rel", 0.0),
            curve=cast(MasterCurve, curve),
            **options,
        )
    else:
        df = _numeric(work, "df_um", np.nan)
        sigma_d = _numeric(work, "sigma_d_um", 0.0)
        if elongated is not None:  # the round-equivalent widening, the area's sigma
            df, sigma_d = elongated.df_lookup, sigma_d * elongated.sigma_scale
        ident = identify_cells(
            _numeric(work, "d0_um", np.nan),
            df,
            _numeric(work, "e_gel_kpa", np.nan),
            sigma_d_um=sigma_d,
            sigma_e_gel_rel=_numeric(work, "sigma_e_gel_rel", 0.0),
            curve=curve,
            **options,
        )
    out = work.copy()
    for name, values in ident.columns().items():
        out[name] = values
    if elongated is not None:
        out = elongated.finish(out)
    elif "measure_flag" in out.columns:
        out = _note_oval_cells(out)
    out.attrs["identification"] = ident.metadata
    out.attrs["renamed"] = renamed
    return out


def read_as_round_ovals(out: pd.DataFrame) -> NDArray[np.bool_]:
    """The rows identified with a number that ``confiner measure`` flagged
    ``elongated``: one diameter of an oval cell, read as a round cell's."""
    if "measure_flag" not in out.columns:
        return np.zeros(len(out), dtype=bool)
    oval = out["measure_flag"].astype(str).str.contains("elongated").to_numpy()
    computed = out["status"].astype(str).isin(["ok", "implausible", "extrapolated"]).to_numpy()
    return np.asarray(oval & computed)


def _note_oval_cells(out: pd.DataFrame) -> pd.DataFrame:
    """Say so where ``confiner measure`` flagged a cell ``elongated``: its one diameter
    is read as a round cell's, without the elongation's correction."""
    rows = read_as_round_ovals(out)
    if not np.any(rows):
        return out
    out = out.copy()
    text = (
        "measured oval (measure_flag elongated): read as a round cell of this diameter, "
        "without the elongation's correction; measure --diameter axes gives identify its axes"
    )
    notes = out["note"].astype(str).to_numpy(dtype=object)
    for i in np.flatnonzero(rows):
        notes[i] = f"{notes[i]}; {text}" if notes[i] else text
    out["note"] = notes
    return out


def _identify_on_surface(work: pd.DataFrame, surface: Any, **options: Any) -> Any:
    """The rows identified on a master surface, its second input from its column."""
    from confiner.identify._surface_lookup import axis_input, identify_on_surface

    spec = axis_input(surface)
    if spec.column not in work.columns:
        option = "--" + spec.column.replace("_", "-")
        raise MeasurementTableError(
            f"master surface {surface.table_id!r} is over {spec.symbol}: the table needs a "
            f"{spec.column} column, or give {option} for the whole file (the table has "
            f"{', '.join(map(repr, work.columns))})"
        )
    values = numeric_column(work, spec.column)  # an empty cell is missing, not 0
    return identify_on_surface(
        _numeric(work, "d0_um", np.nan),
        _numeric(work, "df_um", np.nan),
        _numeric(work, "e_gel_kpa", np.nan),
        values,
        surface=surface,
        sigma_d_um=_numeric(work, "sigma_d_um", 0.0),
        sigma_e_gel_rel=_numeric(work, "sigma_e_gel_rel", 0.0),
        sigma_axis=_numeric(work, spec.sigma_column, 0.0),
        **options,
    )


def status_counts(status: pd.Series) -> dict[str, int]:
    """Rows per status kind (the text before any ``:``)."""
    kinds = status.astype(str).str.split(":").str[0]
    return {str(k): int(v) for k, v in kinds.value_counts().items()}


def identify_file(
    path: str | os.PathLike[str],
    out: str | os.PathLike[str] | None = None,
    *,
    curve: MasterCurve | MasterSurface | None = None,
    column_map: Mapping[str, str] | None = None,
    sheet: str | int | None = None,
    fiji: Mapping[str, Any] | None = None,
    force: bool = False,
    **options: Any,
) -> tuple[pd.DataFrame, BatchReport]:
    """Identify a whole measurement file; write the results if ``out`` is given.

    Parameters
    ----------
    path : path
        The measurement table (see :func:`read_measurements`).
    out : path, optional
        ``.csv``, ``.tsv``/``.txt`` or ``.xlsx``: the input's columns plus
        ``lambda_d, e_cell_pa, e_cell_low_pa, e_cell_high_pa, status, note``. Text
        results have one header line; their provenance is the sidecar
        ``<out>.provenance.json``; Excel results have a ``provenance`` sheet.
    force : bool
        Replace an existing ``out`` (never the input).
    **options
        :func:`identify_frame` and :func:`identify_cells` options.

    Returns
    -------
    frame : pandas.DataFrame
    report : BatchReport
        ``report.output`` is None when no row could be computed: nothing is
        written then, and an earlier file at ``out`` is left as it was.

    Raises
    ------
    OutputFileError
        ``out`` is the input, exists without ``force``, or has another ending.
    MeasurementTableError
        The table cannot be read or lacks a required column.
    """
    from confiner.curves import default_curve

    target = check_results_path(out, inputs=[path], force=force) if out is not None else None
    curve = curve if curve is not None else default_curve()
    supplied = ("e_gel_kpa",) if options.get("e_gel_kpa") is not None else ()
    frame = read_measurements(
        path, column_map=column_map, sheet=sheet, fiji=fiji, supplied=supplied
    )
    result = identify_frame(frame, curve, **options)
    counts = status_counts(result["status"])
    scale = options.get("pixel_size_um", options.get("diameter_scale"))
    provenance: dict[str, Any] = {
        "generator": f"confiner {__version__} identify",
        "created_utc": dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "input_file": Path(path).name,
        "input_sha256": file_sha256(path),
        "table_id": curve.table_id,
        "table_content_hash": curve.content_hash(),
        "table_git_commit": curve.metadata.get("git_commit"),
        "curve_config": curve.metadata.get("config", {}),
        "column_map": dict(column_map or {}),
        "renamed_input_columns": result.attrs.get("renamed", {}),
        "pixel_size_um": scale,
        "e_gel_kpa_option": options.get("e_gel_kpa"),
        "sigma_d_um_option": options.get("sigma_d_um"),
        "sigma_e_gel_rel_option": options.get("sigma_e_gel_rel"),
        "pressure_kpa_option": options.get("pressure_kpa"),
        "h0_um_option": options.get("h0_um"),
        "sigma_h0_um_option": options.get("sigma_h0_um"),
        **result.attrs.get("identification", {}),
        "counts": counts,
        "statuses": {
            "ok": "use as it is",
            "implausible": "computed, but an input is outside what a lab measures (units?)",
            "extrapolated": "computed beyond the master curve, on request: not verified",
            "out_of_range": "outside the master curve: no number",
            "invalid_input": "a value is missing or impossible: no number",
        },
        "units": {
            "d0_um": "µm",
            "df_um": "µm",
            "e_gel_kpa": "kPa",
            "e_cell_pa": "Pa",
            "lambda_d": "Df/D0",
        },
    }
    if "elongation_factor" in result.columns:
        provenance["units"].update(
            {c: "µm" for c in ELONGATED_COLUMNS}, elongation_factor="1 (k, dimensionless)"
        )
    if _is_surface(curve):
        provenance.update(_surface_provenance(cast(MasterSurface, curve)))
    elif curve.metadata.get("parameter") == "cell.cortex_tension":
        from confiner.identify._tension import TENSION_UNITS

        provenance["units"] = {**provenance["units"], **TENSION_UNITS}
        del provenance["units"]["e_cell_pa"]
        provenance["parameter"] = "cell.cortex_tension"
    if not _is_surface(curve) and (
        "pressure_kpa" in result.columns
        and curve.metadata.get("config", {}).get("load", {}).get("mode") == "displacement"
    ):
        provenance["pressure_kpa"] = (
            "carried through, not used: the table is for a fixed piston travel"
        )
    if "elongation_factor" in result.columns:
        from confiner.identify._elongated import MAX_ASPECT, elongation_table

        provenance["elongated_cells"] = {
            "inputs": "d0_major_um, d0_minor_um, df_major_um, df_minor_um",
            "diameters": "area-equivalent, sqrt(major x minor): the added d0_um, df_um",
            "correction": "lambda_d - 1 divided by elongation_factor k(aspect, ratio) "
            "before the round curve is read",
            "max_aspect": MAX_ASPECT,
            "table": elongation_table().source,
        }
    if "h0_um" in result.columns and getattr(curve, "axis", None) != "geometry.cell_height":
        provenance["h0_um"] = (
            "carried through, not used: the table is not over the cell height h0/D0"
        )
    report = BatchReport(len(result), counts, None, provenance, result.attrs.get("renamed", {}))
    LOG.info("%s: %d cells identified with %s: %s", path, len(result), curve.table_id, counts)
    if target is not None and report.n_computed > 0:
        report.output = write_results(result, target, provenance)
        LOG.info("wrote %s", report.output)
    return result, report
