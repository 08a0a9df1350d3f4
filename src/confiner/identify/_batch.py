"""Batch identification: a measurement table in, the same table with moduli out.

Input: CSV, TSV or Excel with the columns ``cell_id, d0_um, df_um, e_gel_kpa``
and optionally ``pressure_kpa, group, sigma_d_um, sigma_e_gel_rel``; other
columns are carried through. A column mapping renames a lab's own columns
(e.g. ImageJ/Fiji ``Feret`` exports) onto these names. Every row is validated
on its own: a bad row gets ``status = "invalid_input: <reason>"`` and the others
are still computed. Outputs are written atomically and carry provenance (input
file hash, table identifier, package version).
"""

from __future__ import annotations

import datetime as dt
import hashlib
import io
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from confiner._errors import MeasurementTableError
from confiner._version import __version__
from confiner.curves import CurveInterpolant, MasterCurve, write_atomic
from confiner.identify._lookup import identify_cells

REQUIRED = ("d0_um", "df_um", "e_gel_kpa")
OPTIONAL = ("cell_id", "pressure_kpa", "group", "sigma_d_um", "sigma_e_gel_rel")
OUTPUT = ("lambda_d", "e_cell_pa", "e_cell_low_pa", "e_cell_high_pa", "status", "note")

IMAGEJ_MAPPING: dict[str, str] = {"Label": "cell_id", "Feret_0": "d0_um", "Feret_f": "df_um"}
"""Documented mapping for ImageJ/Fiji Results exports of two frames (see docs/identification.md)."""


@dataclass
class BatchReport:
    """Summary of a batch identification."""

    n_rows: int
    counts: dict[str, int]
    output: Path | None
    provenance: dict[str, Any] = field(default_factory=dict)


def file_sha256(path: str | os.PathLike[str]) -> str:
    """SHA-256 of a file's bytes (provenance of inputs)."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def read_measurements(
    path: str | os.PathLike[str],
    *,
    column_map: Mapping[str, str] | None = None,
    sheet: str | int = 0,
) -> pd.DataFrame:
    """Read a CSV/TSV/Excel measurement table and rename mapped columns.

    Parameters
    ----------
    path : path
        ``.csv``, ``.tsv``/``.txt`` or ``.xlsx``/``.xls``; lines starting with
        ``#`` in text files are comments.
    column_map : mapping, optional
        ``{source_column: canonical_name}``, e.g. ``{"Feret_0": "d0_um"}``.
    sheet : str or int
        Excel sheet.

    Raises
    ------
    MeasurementTableError
        If the file cannot be read or a required column is missing (the
        message lists the columns found).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    try:
        if suffix in (".xlsx", ".xlsm", ".xls"):
            frame = pd.read_excel(path, sheet_name=sheet, dtype=object)
        else:
            sep = "\t" if suffix in (".tsv", ".tab", ".txt") else ","
            frame = pd.read_csv(path, sep=sep, comment="#", dtype=str, skipinitialspace=True)
    except FileNotFoundError:
        raise MeasurementTableError(f"{path}: no such file") from None
    except (ValueError, OSError, ImportError) as exc:
        raise MeasurementTableError(f"{path}: cannot be read as a table ({exc})") from exc
    frame.columns = [str(c).strip() for c in frame.columns]
    if column_map:
        unknown = [c for c in column_map if c not in frame.columns]
        if unknown:
            raise MeasurementTableError(
                f"{path}: mapped column(s) {', '.join(map(repr, unknown))} not in the file; "
                f"it has {', '.join(map(repr, frame.columns))}"
            )
        frame = frame.rename(columns=dict(column_map))
    missing = [c for c in REQUIRED if c not in frame.columns]
    if missing:
        raise MeasurementTableError(
            f"{path}: required column(s) {', '.join(missing)} missing; the file has "
            f"{', '.join(map(repr, frame.columns))} (rename with a column mapping, "
            "e.g. --map Feret_0=d0_um)"
        )
    if "cell_id" not in frame.columns:
        frame.insert(0, "cell_id", [str(i + 1) for i in range(len(frame))])
    return frame


def _numeric(frame: pd.DataFrame, name: str, default: float) -> np.ndarray:
    if name not in frame.columns:
        return np.full(len(frame), default)
    col = frame[name]
    empty = col.isna() | (col.astype(str).str.strip() == "")
    values = pd.to_numeric(col, errors="coerce").to_numpy(dtype=float)
    # An empty optional cell means "not given"; text that is not a number stays NaN (invalid).
    if name in OPTIONAL:
        values = np.where(empty.to_numpy(), default, values)
    return values


def identify_frame(
    frame: pd.DataFrame,
    curve: MasterCurve | CurveInterpolant | None = None,
    *,
    diameter_scale: float = 1.0,
    **options: Any,
) -> pd.DataFrame:
    """Identify every row of a measurement frame (see :func:`identify_cells` for options).

    ``diameter_scale`` converts the diameter columns to µm (e.g. µm per pixel).
    Returns the input columns followed by :data:`OUTPUT`.
    """
    ident = identify_cells(
        _numeric(frame, "d0_um", np.nan) * diameter_scale,
        _numeric(frame, "df_um", np.nan) * diameter_scale,
        _numeric(frame, "e_gel_kpa", np.nan),
        sigma_d_um=_numeric(frame, "sigma_d_um", 0.0) * diameter_scale,
        sigma_e_gel_rel=_numeric(frame, "sigma_e_gel_rel", 0.0),
        curve=curve,
        **options,
    )
    out = frame.copy()
    for name, values in ident.columns().items():
        out[name] = values
    out.attrs["identification"] = ident.metadata
    return out


def _write_table(frame: pd.DataFrame, path: Path, provenance: dict[str, Any]) -> Path:
    suffix = path.suffix.lower()
    if suffix in (".xlsx", ".xlsm"):
        buf = io.BytesIO()
        prov = pd.DataFrame(
            {"key": list(provenance), "value": [json.dumps(v) for v in provenance.values()]}
        )
        with pd.ExcelWriter(buf, engine="openpyxl") as writer:
            frame.to_excel(writer, sheet_name="results", index=False)
            prov.to_excel(writer, sheet_name="provenance", index=False)
        tmp = path.with_name(f".{path.name}.tmp")
        tmp.write_bytes(buf.getvalue())
        os.replace(tmp, path)
        return path
    sep = "\t" if suffix in (".tsv", ".tab", ".txt") else ","
    header = "".join(f"# {k}: {json.dumps(v)}\n" for k, v in provenance.items())
    return write_atomic(path, header + frame.to_csv(sep=sep, index=False, float_format="%.6g"))


def identify_file(
    path: str | os.PathLike[str],
    out: str | os.PathLike[str] | None = None,
    *,
    curve: MasterCurve | None = None,
    column_map: Mapping[str, str] | None = None,
    sheet: str | int = 0,
    diameter_scale: float = 1.0,
    **options: Any,
) -> tuple[pd.DataFrame, BatchReport]:
    """Identify a whole measurement file; write the results if ``out`` is given.

    The output has every input column plus ``lambda_d, e_cell_pa,
    e_cell_low_pa, e_cell_high_pa, status, note``; text outputs start with
    ``# key: value`` provenance lines (read back with ``pandas.read_csv(...,
    comment="#")``), Excel outputs have a ``provenance`` sheet.
    """
    from confiner.curves import default_curve

    curve = curve if curve is not None else default_curve()
    frame = read_measurements(path, column_map=column_map, sheet=sheet)
    result = identify_frame(frame, curve, diameter_scale=diameter_scale, **options)
    status = result["status"].astype(str)
    kinds = status.str.split(":").str[0]
    counts = {str(k): int(v) for k, v in kinds.value_counts().items()}
    provenance: dict[str, Any] = {
        "generator": f"confiner {__version__} identify",
        "created_utc": dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "input_file": Path(path).name,
        "input_sha256": file_sha256(path),
        "table_id": curve.table_id,
        "table_content_hash": curve.content_hash(),
        "table_git_commit": curve.metadata.get("git_commit"),
        "column_map": dict(column_map or {}),
        "diameter_scale_um": diameter_scale,
        **result.attrs.get("identification", {}),
        "counts": counts,
        "units": {"d0_um": "µm", "df_um": "µm", "e_gel_kpa": "kPa", "e_cell_pa": "Pa"},
    }
    if (
        "pressure_kpa" in result.columns
        and curve.metadata.get("config", {}).get("load", {}).get("mode") == "displacement"
    ):
        provenance["pressure_kpa"] = (
            "carried through, not used: the table is for a fixed piston travel"
        )
    written = _write_table(result, Path(out), provenance) if out is not None else None
    return result, BatchReport(len(result), counts, written, provenance)
