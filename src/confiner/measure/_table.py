"""The measurement table: plain CSV/TSV written atomically, with a provenance sidecar."""

from __future__ import annotations

import datetime as dt
import hashlib
import json
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from confiner._files import check_output, write_atomic

#: Table file types: comma-separated, or tab-separated for these endings.
TABLE_SUFFIXES = (".csv", ".tsv", ".txt", ".tab")

#: Output columns, in order, with their meaning (units in the names).
COLUMNS: dict[str, str] = {
    "cell_id": "cell identifier (frame-0 numbering; '<image>-<n>' for a folder of pairs)",
    "d0_um": "initial diameter (µm; empty when truncated by the border or unpaired)",
    "df_um": "confined diameter (µm; same rule)",
    "d0_major_um": "major axis of the moment ellipse before (µm; --diameter axes, instead "
    "of d0_um: identify reads the four axes as an elongated cell's)",
    "d0_minor_um": "minor axis of the moment ellipse before (µm; --diameter axes)",
    "df_major_um": "major axis of the moment ellipse after (µm; --diameter axes)",
    "df_minor_um": "minor axis of the moment ellipse after (µm; --diameter axes)",
    "sigma_d_um": "standard uncertainty of each diameter (µm; the larger of the two frames')",
    "e_gel_kpa": "gel Young's modulus (kPa; from --e-gel-kpa)",
    "measure_flag": "ok, or ';'-joined codes: border, touching, out_of_focus, saturated, "
    "unpaired, elongated",
    "measure_note": "the reasons for the flags",
    "d0_feret_min_um": "smallest caliper width before (µm)",
    "d0_feret_max_um": "largest caliper width before (µm)",
    "d0_ellipse_major_um": "major axis of the moment ellipse before (µm)",
    "d0_ellipse_minor_um": "minor axis of the moment ellipse before (µm)",
    "df_feret_min_um": "smallest caliper width after (µm)",
    "df_feret_max_um": "largest caliper width after (µm)",
    "df_ellipse_major_um": "major axis of the moment ellipse after (µm)",
    "df_ellipse_minor_um": "minor axis of the moment ellipse after (µm)",
    "x0_um": "centroid x before (µm from the left edge)",
    "y0_um": "centroid y before (µm from the top edge)",
    "xf_um": "centroid x after (µm)",
    "yf_um": "centroid y after (µm)",
    "blur0_px": "edge blur before (Gaussian width, px)",
    "blurf_px": "edge blur after (px)",
    "image": "pair name in a folder of pairs",
    "frame": "frame index of a stack (df_um is measured there, d0_um in frame 0)",
    "time_s": "time of that frame (s, from the stack's metadata)",
}


def diameters_of(row: Mapping[str, Any]) -> tuple[float, float]:
    """A row's D0 and Df (µm): ``d0_um``, ``df_um``, or for a row of axes
    (``--diameter axes``) the area-equivalent sqrt(major x minor) of each frame.

    Examples
    --------
    >>> diameters_of({"d0_um": 15.0, "df_um": 16.5})
    (15.0, 16.5)
    >>> diameters_of({"d0_major_um": 18.0, "d0_minor_um": 8.0,
    ...               "df_major_um": 20.0, "df_minor_um": 5.0})
    (12.0, 10.0)
    """
    if "d0_um" in row:
        return float(row["d0_um"]), float(row["df_um"])
    return tuple(  # type: ignore[return-value]
        math.sqrt(float(row[f"{s}_major_um"]) * float(row[f"{s}_minor_um"])) for s in ("d0", "df")
    )


def sidecar_path(path: str | os.PathLike[str]) -> Path:
    """``<file>.provenance.json`` next to a results file."""
    p = Path(path)
    return p.with_name(p.name + ".provenance.json")


def check_outputs(
    table: str | os.PathLike[str] | None,
    figures: Iterable[str | os.PathLike[str]],
    inputs: Iterable[str | os.PathLike[str]],
    *,
    force: bool = False,
) -> None:
    """Apply the output rule to every file a run will write, before it writes any.

    An existing file is replaced only with ``force``; an input never (see
    :func:`confiner._files.check_output`).

    Raises
    ------
    OutputFileError
        Naming the file and the fix.
    """
    ins = list(inputs)
    if table is not None:
        check_output(table, inputs=ins, force=force, suffixes=TABLE_SUFFIXES, what="table")
        check_output(sidecar_path(table), inputs=ins, force=force, what="provenance file")
    for fig in figures:
        check_output(fig, inputs=ins, force=force, suffixes=(".png",), what="QC figure")


def _cell(value: Any) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def table_text(rows: Sequence[Mapping[str, Any]], sep: str = ",") -> str:
    """Rows as CSV/TSV text with one header line (columns in :data:`COLUMNS` order).

    Missing values are empty cells; text with the separator, quotes or newlines is quoted.
    """
    import csv
    import io

    present = {k for row in rows for k in row}
    names = [c for c in COLUMNS if c in present] + sorted(present - set(COLUMNS))
    buf = io.StringIO()
    writer = csv.writer(buf, delimiter=sep, lineterminator="\n")
    writer.writerow(names)
    for row in rows:
        writer.writerow([_cell(row.get(c)) for c in names])
    return buf.getvalue()


def file_sha256(path: str | os.PathLike[str]) -> str:
    """SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def provenance(
    inputs: Sequence[str | os.PathLike[str]], extra: Mapping[str, Any]
) -> dict[str, Any]:
    """The sidecar's content: software, version, time, inputs with their SHA-256, ``extra``."""
    from confiner._version import __version__

    return {
        "software": "confiner",
        "version": __version__,
        "command": "measure",
        "created": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
        "inputs": [{"path": str(p), "sha256": file_sha256(p)} for p in inputs],
        **extra,
    }


def write_table(
    rows: Sequence[Mapping[str, Any]],
    path: str | os.PathLike[str],
    prov: Mapping[str, Any],
) -> tuple[Path, Path]:
    """Write the table (``.tsv``/``.txt`` tab-separated, otherwise CSV) and its sidecar.

    Both are written atomically (temporary file and rename). Returns the table's
    and the sidecar's paths. The caller checks overwriting with
    :func:`check_outputs` first.
    """
    p = Path(path)
    sep = "\t" if p.suffix.lower() in (".tsv", ".tab", ".txt") else ","
    used = [c for c in COLUMNS if any(c in row for row in rows)]
    meta = {**prov, "columns": {c: COLUMNS[c] for c in used}}
    table = write_atomic(p, table_text(rows, sep))
    side = write_atomic(sidecar_path(p), json.dumps(meta, indent=2, ensure_ascii=False) + "\n")
    return table, side
