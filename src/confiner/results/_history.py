"""The outputs over time as a table: CSV/TSV with one header line and a provenance sidecar.

A history row holds the measures of one converged step of the piston program
(:func:`confiner.model.history_rows`); the columns every model has are
:data:`HISTORY_COLUMNS`, a model may add more (an interior pressure). The file is
plain text (one header line of column names); its units, the configuration and the
software are in ``<file>.provenance.json`` beside it. Both are written atomically.
"""

from __future__ import annotations

import csv
import datetime as dt
import io
import json
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from confiner._files import check_output, write_atomic

if TYPE_CHECKING:
    from confiner.results._result import Result

#: The columns of every history row, with their meaning and unit.
HISTORY_COLUMNS: dict[str, str] = {
    "time": "time / t_s (the program's time; t_s = load.time_scale_s seconds)",
    "time_s": "time in seconds (time x load.time_scale_s)",
    "displacement": "piston travel / D0",
    "lambda_d": "largest lateral cell diameter / D0",
    "height": "cell height / D0",
    "piston_force": "force on the piston / (E_gel D0^2) (plane strain: per unit depth, half model)",
    "piston_pressure": "piston force / piston area, / E_gel",
    "energy": "total potential energy / (E_gel D0^3)",
    "newton_iterations": "Newton iterations of the step",
}

#: What a column a model adds means, where it is known.
EXTRA_COLUMNS: dict[str, str] = {
    "interior_pressure": "pressure of the cell interior / E_gel",
}

#: History file types: comma-separated, or tab-separated for these endings.
HISTORY_SUFFIXES = (".csv", ".tsv", ".txt")


def history_columns(rows: Sequence[Mapping[str, float]]) -> list[str]:
    """The column names of ``rows``: :data:`HISTORY_COLUMNS` order, then the others as met.

    Examples
    --------
    >>> history_columns([{"lambda_d": 1.0, "time": 0.5, "interior_pressure": 0.1}])
    ['time', 'lambda_d', 'interior_pressure']
    """
    names = [n for n in HISTORY_COLUMNS if any(n in row for row in rows)]
    for row in rows:
        names += [k for k in row if k not in names]
    return names


def _cell(value: Any) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def history_text(rows: Sequence[Mapping[str, float]], sep: str = ",") -> str:
    """The rows as CSV (or ``sep``-separated) text with one header line; full precision."""
    names = history_columns(rows)
    buf = io.StringIO()
    writer = csv.writer(buf, delimiter=sep, lineterminator="\n")
    writer.writerow(names)
    for row in rows:
        writer.writerow([_cell(row.get(n)) for n in names])
    return buf.getvalue()


def history_sidecar(path: str | os.PathLike[str]) -> Path:
    """``<file>.provenance.json`` next to a history file."""
    p = Path(path)
    return p.with_name(p.name + ".provenance.json")


def check_history_output(path: str | os.PathLike[str], *, force: bool = False) -> Path:
    """Apply the output rule to a history file and its sidecar before the solve.

    Raises
    ------
    OutputFileError
        The file (or its sidecar) exists without ``force``, or has another suffix than
        :data:`HISTORY_SUFFIXES`.
    """
    out = check_output(path, force=force, suffixes=HISTORY_SUFFIXES, what="history table")
    check_output(history_sidecar(out), force=force, what="provenance file")
    return out


def history_provenance(result: Result) -> dict[str, Any]:
    """What the sidecar of ``result``'s history holds: software, the run, units, columns."""
    from confiner._provenance import git_commit
    from confiner._version import __version__

    rows = result.history
    names = history_columns(rows)
    described = {**HISTORY_COLUMNS, **EXTRA_COLUMNS}
    return {
        "software": "confiner",
        "version": __version__,
        "commit": git_commit(),
        "command": "simulate",
        "created": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        "status": result.status,
        "reason": result.reason,
        "time_scale_s": result.config.load.time_scale_s,
        "units": "dimensionless: lengths in D0, stresses in E_gel, time in t_s; time_s in s",
        "columns": {n: described.get(n, "a column the model adds (dimensionless)") for n in names},
        "config_hash": result.config.digest(),
        "config": result.config.to_dict(),
    }


def write_history(result: Result, path: str | os.PathLike[str]) -> tuple[Path, Path]:
    """Write ``result``'s outputs over time and the provenance sidecar, atomically.

    Parameters
    ----------
    result : Result
        A solved result (its ``history``: one row per converged step).
    path : path
        ``.csv`` (comma-separated) or ``.tsv``/``.txt`` (tab-separated). Check it
        with :func:`check_history_output` before the solve.

    Returns
    -------
    (Path, Path)
        The table and its sidecar ``<file>.provenance.json``.
    """
    if not result.history:
        raise ValueError("the result holds no converged step to write")
    p = Path(path)
    sep = "\t" if p.suffix.lower() in (".tsv", ".txt") else ","
    table = write_atomic(p, history_text(result.history, sep))
    meta = json.dumps(history_provenance(result), indent=2, ensure_ascii=False) + "\n"
    return table, write_atomic(history_sidecar(p), meta)
