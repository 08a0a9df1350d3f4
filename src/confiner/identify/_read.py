"""Reading lab tables as Excel, Fiji and spreadsheets write them, in any locale.

Text files are decoded by their byte-order mark (UTF-8, UTF-16 as Excel's "Unicode
text" export writes), else as UTF-8, else as Windows-1252 (an older Excel's "CSV"
on a European computer, with ``µ`` in a header). The separator is found from the
header line (comma, semicolon, tab); where it is not a comma, numbers written with
a decimal comma (``15,2``) are read as ``15.2``. Nothing is a comment: a cell id
``#1`` or a ``#`` inside a note is data. The only lines skipped are the ``# key:
value`` provenance header that confiner 0.3 wrote at the top of its results, so
old results still read.

Every value is read as text; columns become numbers only where the caller asks
(see :func:`numeric_column`), so that a bad cell spoils its own row and no other.
"""

from __future__ import annotations

import codecs
import io
import logging
import os
import re
from pathlib import Path

import numpy as np
import pandas as pd

from confiner._errors import MeasurementTableError

LOG = logging.getLogger("confiner.identify")

EXCEL_SUFFIXES = (".xlsx", ".xlsm")
TEXT_SUFFIXES = (".csv", ".tsv", ".tab", ".txt")
_LEGACY_HEADER = re.compile(r"^# [A-Za-z_]+: ")
_DECIMAL_COMMA = re.compile(r"^\s*[-+]?\d+,\d+([eE][-+]?\d+)?\s*$")
_NUMBER = re.compile(r"^\s*[-+]?(\d+(\.\d*)?|\.\d+)([eE][-+]?\d+)?\s*$")


def decode_text(raw: bytes, path: Path) -> str:
    """Decode a text table's bytes (BOM, UTF-8, then Windows-1252)."""
    if b"\x00" in raw[:4096] and not raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        raise MeasurementTableError(
            f"{path}: this is not a text table (binary content); give a CSV, TSV or .xlsx file"
        )
    if raw.startswith(codecs.BOM_UTF8):
        return raw[len(codecs.BOM_UTF8) :].decode("utf-8", errors="replace")
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        return raw.decode("utf-16")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError:
        return raw.decode("cp1252", errors="replace")


def _separator(header: str, suffix: str) -> str:
    counts = {sep: header.count(sep) for sep in ("\t", ";", ",")}
    best = max(counts, key=lambda s: counts[s])
    if counts[best] == 0:
        return "\t" if suffix in (".tsv", ".tab") else ","
    return best


def _normalise(frame: pd.DataFrame, decimal_comma: bool) -> pd.DataFrame:
    """Strip headers, drop blank index columns and empty rows, fix decimal commas."""
    names = [str(c).strip() for c in frame.columns]
    frame.columns = names
    # Fiji/ImageJ and pandas write a row-number column with a blank header.
    drop = [
        c
        for c in frame.columns
        if (c == "" or c.startswith("Unnamed: "))
        and frame[c].map(lambda v: v is None or _NUMBER.match(str(v)) or str(v).strip() == "").all()
    ]
    frame = frame.drop(columns=drop)
    text = frame.map(
        lambda v: "" if v is None or (isinstance(v, float) and np.isnan(v)) else str(v)
    )
    frame = frame[~(text.apply(lambda col: col.str.strip() == "")).all(axis=1)]
    if decimal_comma:
        for col in frame.columns:
            values = frame[col].dropna().astype(str)
            values = values[values.str.strip() != ""]
            if len(values) and values.map(lambda v: bool(_DECIMAL_COMMA.match(v))).any():
                ok = values.map(lambda v: bool(_DECIMAL_COMMA.match(v) or _NUMBER.match(v)))
                if ok.all():
                    frame[col] = frame[col].map(
                        lambda v: v.replace(",", ".") if isinstance(v, str) else v
                    )
    return frame.reset_index(drop=True)


def read_table(path: str | os.PathLike[str], *, sheet: str | int | None = None) -> pd.DataFrame:
    """Read a CSV/TSV/text or Excel table, every value as text.

    Parameters
    ----------
    path : path
        ``.csv``, ``.tsv``, ``.tab``, ``.txt`` (separator found from the header) or
        ``.xlsx``/``.xlsm``.
    sheet : str or int, optional
        Excel sheet name or 0-based index (default: the first). Giving one for a
        text file is an error, not silently ignored.

    Raises
    ------
    MeasurementTableError
        Missing, unreadable, empty or binary file; a sheet for a text file; a sheet
        that does not exist (the message lists the sheets).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if not path.exists():
        raise MeasurementTableError(f"{path}: no such file")
    if path.is_dir():
        raise MeasurementTableError(f"{path} is a folder; give a table file")
    if suffix == ".xls":
        raise MeasurementTableError(
            f"{path}: the old Excel 97 format (.xls) is not read; save it as .xlsx or CSV"
        )
    if suffix in EXCEL_SUFFIXES:
        return _read_excel(path, 0 if sheet is None else sheet)
    if sheet is not None:
        raise MeasurementTableError(
            f"{path}: --sheet applies to Excel files only; this is a text table (drop --sheet)"
        )
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise MeasurementTableError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if raw.startswith(b"PK\x03\x04"):
        raise MeasurementTableError(
            f"{path}: this is an Excel workbook with a text-file name; rename it to .xlsx"
        )
    text = decode_text(raw, path)
    lines = text.splitlines(keepends=True)
    skip = 0
    while skip < len(lines) and _LEGACY_HEADER.match(lines[skip]):
        skip += 1
    body = "".join(lines[skip:])
    if not body.strip():
        raise MeasurementTableError(f"{path}: the file is empty (no header line)")
    header = body.splitlines()[0]
    sep = _separator(header, suffix)
    try:
        frame = pd.read_csv(
            io.StringIO(body),
            sep=sep,
            dtype=str,
            keep_default_na=False,
            skipinitialspace=True,
            skip_blank_lines=True,
        )
    except (ValueError, pd.errors.ParserError) as exc:
        first = str(exc).splitlines()[0]
        raise MeasurementTableError(f"{path}: cannot be read as a table ({first})") from None
    frame = _normalise(frame, decimal_comma=sep != ",")
    LOG.debug(
        "%s: %d rows, separator %r, %d legacy header line(s) skipped, columns %s",
        path,
        len(frame),
        sep,
        skip,
        list(frame.columns),
    )
    return frame


def _read_excel(path: Path, sheet: str | int) -> pd.DataFrame:
    try:
        book = pd.ExcelFile(path, engine="openpyxl")
    except ImportError:
        raise MeasurementTableError(
            f"{path}: reading Excel needs openpyxl: pip install 'confiner[excel]'"
        ) from None
    except (ValueError, OSError, KeyError) as exc:
        raise MeasurementTableError(f"{path}: cannot be read as a workbook ({exc})") from None
    with book:
        names = book.sheet_names
        if isinstance(sheet, str) and sheet.isdigit() and sheet not in names:
            sheet = int(sheet)
        if isinstance(sheet, int) and not 0 <= sheet < len(names):
            raise MeasurementTableError(
                f"{path}: no sheet number {sheet} (0-based); the sheets are "
                f"{', '.join(map(repr, names))}"
            )
        if isinstance(sheet, str) and sheet not in names:
            raise MeasurementTableError(
                f"{path}: no sheet {sheet!r}; the sheets are {', '.join(map(repr, names))}"
            )
        frame = pd.read_excel(book, sheet_name=sheet, dtype=object)
    if frame.empty and len(frame.columns) == 0:
        raise MeasurementTableError(f"{path}: sheet {sheet!r} is empty")
    return _normalise(frame, decimal_comma=True)


def numeric_column(frame: pd.DataFrame, name: str) -> np.ndarray:
    """A column as floats: empty cells and text that is not a number become NaN."""
    col = frame[name]
    text = col.map(lambda v: v.strip() if isinstance(v, str) else v)
    return pd.to_numeric(text, errors="coerce").to_numpy(dtype=float)


def empty_cells(frame: pd.DataFrame, name: str) -> np.ndarray:
    """Where a column's cells are empty (not given)."""
    col = frame[name]
    return (col.isna() | (col.astype(str).str.strip() == "")).to_numpy()
