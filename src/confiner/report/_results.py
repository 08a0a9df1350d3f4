"""Reading a results file written by ``confiner identify``, with its provenance.

Plain CSV/TSV with one header line, the provenance in the sidecar
``<results file name>.provenance.json``; or an .xlsx workbook with the sheets
``results`` and ``provenance`` (columns key, value as JSON text). Files of
confiner <= 0.3 (``# key: value`` lines above the header) are read too.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pandas as pd

from confiner._errors import MeasurementTableError

TEXT_COLUMNS = ("cell_id", "group", "dish", "experiment", "status", "note")
"""Read as text, never as numbers or missing values (a cell id ``NA`` stays ``NA``)."""


def sidecar_path(path: str | os.PathLike[str]) -> Path:
    """``results.csv`` -> ``results.csv.provenance.json``."""
    path = Path(path)
    return path.with_name(path.name + ".provenance.json")


def read_results(path: str | os.PathLike[str]) -> tuple[pd.DataFrame, dict[str, Any]]:
    """A results table and its provenance (empty dict when none is found).

    Raises
    ------
    MeasurementTableError
        Missing or unreadable file, or a table without the ``e_cell_pa`` and
        ``status`` columns of identification results.
    """
    path = Path(path)
    if not path.is_file():
        raise MeasurementTableError(
            f"{path}: no such file" if not path.exists() else f"{path}: not a file"
        )
    suffix = path.suffix.lower()
    provenance: dict[str, Any] = {}
    try:
        if suffix in (".xlsx", ".xlsm"):
            sheets = pd.read_excel(path, sheet_name=None, dtype={c: str for c in TEXT_COLUMNS})
            if "results" not in sheets:
                raise MeasurementTableError(
                    f"{path}: no 'results' sheet (it has {', '.join(map(repr, sheets))})"
                )
            frame = sheets["results"]
            prov = sheets.get("provenance")
            if prov is not None and {"key", "value"} <= set(prov.columns):
                for key, value in zip(prov["key"], prov["value"], strict=True):
                    provenance[str(key)] = _json_or_text(value)
        else:
            sep = "\t" if suffix in (".tsv", ".tab", ".txt") else ","
            with open(path, encoding="utf-8-sig") as fh:
                lines = fh.read().splitlines()
            skip = 0
            while skip < len(lines) and lines[skip].startswith("# "):  # confiner <= 0.3
                key, _, value = lines[skip][2:].partition(": ")
                provenance[key] = _json_or_text(value)
                skip += 1
            frame = pd.read_csv(
                path,
                sep=sep,
                skiprows=skip,
                dtype={c: str for c in TEXT_COLUMNS},
                keep_default_na=False,
                na_values=[""],
                encoding="utf-8-sig",
            )
            side = sidecar_path(path)
            if side.is_file():
                provenance.update(json.loads(side.read_text(encoding="utf-8")))
    except MeasurementTableError:
        raise
    except (ValueError, OSError, ImportError, UnicodeDecodeError) as exc:
        raise MeasurementTableError(f"{path}: cannot be read as a results table ({exc})") from exc
    missing = [c for c in ("e_cell_pa", "status") if c not in frame.columns]
    if missing:
        raise MeasurementTableError(
            f"{path}: not identification results (no {', '.join(missing)} column); "
            "make one with `confiner identify MEASUREMENTS --out results.csv`"
        )
    if "note" in frame.columns:
        frame["note"] = frame["note"].fillna("")
    return frame, provenance


def _json_or_text(value: Any) -> Any:
    try:
        return json.loads(value) if isinstance(value, str) else value
    except json.JSONDecodeError:
        return value
