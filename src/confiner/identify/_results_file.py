"""The results file of ``confiner identify``: written so any program opens it, read back whole.

- ``.csv`` (comma) and ``.tsv``/``.txt``/``.tab`` (tab): one header line and one
  row per cell, UTF-8, so Excel, R ``read.csv`` and pandas open it without options.
  The provenance (inputs and their hashes, the master curve, method, version) is a
  JSON file beside it, named ``<results file name>.provenance.json``.
- ``.xlsx``: a ``results`` sheet and a ``provenance`` sheet (``key``, ``value`` as
  JSON text).

The file type follows the name; any other ending is refused rather than written
as mislabelled text.
"""

from __future__ import annotations

import io
import json
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from confiner._errors import MeasurementTableError, OutputFileError
from confiner._files import check_output, write_atomic
from confiner.identify._read import EXCEL_SUFFIXES, read_table

RESULT_SUFFIXES = (".csv", ".tsv", ".txt", ".tab", ".xlsx")
TEXT_COLUMNS = ("cell_id", "group", "dish", "experiment", "label", "status", "note", "pairing")
"""Columns kept as text when a results file is read back (ids such as ``007`` stay ids)."""


def provenance_path(path: str | os.PathLike[str]) -> Path:
    """The sidecar provenance file of a text results file."""
    path = Path(path)
    return path.with_name(path.name + ".provenance.json")


def check_results_path(
    path: str | os.PathLike[str], *, inputs: Iterable[str | os.PathLike[str]] = (), force: bool
) -> Path:
    """Validate a results path (suffix, overwrite rule, not an input) before computing."""
    out = check_output(
        path, inputs=inputs, force=force, suffixes=RESULT_SUFFIXES, what="results table"
    )
    if out.suffix.lower() not in EXCEL_SUFFIXES:  # an earlier run's sidecar is kept too
        check_output(provenance_path(out), inputs=inputs, force=force, what="provenance file")
    if out.suffix.lower() == ".xlsx":
        try:
            import openpyxl  # noqa: F401
        except ImportError:
            raise OutputFileError(
                f"{out}: writing Excel needs openpyxl: pip install 'confiner[excel]' "
                "(or write .csv)"
            ) from None
    return out


def write_results(frame: pd.DataFrame, path: Path, provenance: Mapping[str, Any]) -> Path:
    """Write a results table (format from the suffix) and its provenance; atomically."""
    suffix = path.suffix.lower()
    if suffix in EXCEL_SUFFIXES:
        buf = io.BytesIO()
        prov = pd.DataFrame(
            {"key": list(provenance), "value": [json.dumps(v) for v in provenance.values()]}
        )
        with pd.ExcelWriter(buf, engine="openpyxl") as writer:
            frame.to_excel(writer, sheet_name="results", index=False)
            prov.to_excel(writer, sheet_name="provenance", index=False)
        return write_atomic(path, buf.getvalue())
    sep = "," if suffix == ".csv" else "\t"
    write_atomic(
        provenance_path(path), json.dumps(dict(provenance), indent=2, ensure_ascii=False) + "\n"
    )
    return write_atomic(path, frame.to_csv(sep=sep, index=False, float_format="%.6g"))


def _typed(frame: pd.DataFrame) -> pd.DataFrame:
    """Text columns that are all numbers (or empty) become floats; ids stay text."""
    out = frame.copy()
    for col in out.columns:
        if col in TEXT_COLUMNS or col.startswith("input_"):
            out[col] = out[col].map(lambda v: "" if v is None else str(v))
            continue
        text = out[col].map(lambda v: v.strip() if isinstance(v, str) else v)
        empty = text.isna() | (text.astype(str) == "")
        values = pd.to_numeric(text.where(~empty), errors="coerce")
        if not (values.isna() & ~empty).any():
            out[col] = values.astype(float)
    return out


def read_results(path: str | os.PathLike[str]) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Read a results file of ``confiner identify`` and its provenance.

    Parameters
    ----------
    path : path
        ``.csv``/``.tsv``/``.txt`` (provenance from the sidecar
        ``<name>.provenance.json``, or from the ``# key: value`` lines that
        confiner 0.3 wrote at the top) or ``.xlsx`` (sheets ``results`` and
        ``provenance``).

    Returns
    -------
    frame : pandas.DataFrame
        Numeric columns as floats, ids, groups, statuses and notes as text.
    provenance : dict
        Empty when none is found.

    Raises
    ------
    MeasurementTableError
        Missing or unreadable file, or no ``status`` column (not a results file).
    """
    path = Path(path)
    provenance: dict[str, Any] = {}
    if path.suffix.lower() in EXCEL_SUFFIXES:
        frame = read_table(path, sheet="results" if _has_sheet(path, "results") else 0)
        if _has_sheet(path, "provenance"):
            prov = read_table(path, sheet="provenance")
            for key, value in zip(prov["key"], prov["value"], strict=True):
                provenance[str(key)] = _json_or_text(value)
    else:
        frame = read_table(path)
        side = provenance_path(path)
        if side.exists():
            try:
                provenance = json.loads(side.read_text(encoding="utf-8"))
            except (OSError, ValueError) as exc:
                raise MeasurementTableError(f"{side}: unreadable provenance ({exc})") from None
        else:
            provenance = _legacy_header(path)
    if "status" not in frame.columns:
        raise MeasurementTableError(
            f"{path}: not a results table of `confiner identify` (no status column); "
            f"it has {', '.join(map(repr, frame.columns))}"
        )
    return _typed(frame), provenance


def _has_sheet(path: Path, name: str) -> bool:
    try:
        with pd.ExcelFile(path, engine="openpyxl") as book:
            return name in book.sheet_names
    except (ValueError, OSError, ImportError, KeyError):
        return False


def _json_or_text(value: Any) -> Any:
    try:
        return json.loads(str(value))
    except ValueError:
        return value


def _legacy_header(path: Path) -> dict[str, Any]:
    out: dict[str, Any] = {}
    try:
        with open(path, encoding="utf-8", errors="replace") as fh:
            for line in fh:
                if not line.startswith("# ") or ": " not in line:
                    break
                key, _, value = line[2:].rstrip("\n").partition(": ")
                out[key] = _json_or_text(value)
    except OSError:
        return {}
    return out


def usable(frame: pd.DataFrame) -> np.ndarray:
    """Rows whose modulus may be used as it is (status ``ok``)."""
    return (frame["status"].astype(str) == "ok").to_numpy()
