"""The master-surface file: lambda_d over (E_cell/E_gel, a second axis), self-describing.

The layout is the master curve's (:mod:`confiner.curves._table`): ``# `` lines with
one JSON object (identifier, provenance, configuration, units, the two axes, the
valid region and the leave-one-out error), then one tab-separated header row and
one row per grid point. The second axis is a numeric configuration key (e.g.
``load.pressure_ratio``, P/E_gel); its column carries that key as its name. Every
point of the product grid has a row, failed ones too (NaN values, their status
and the solver's reason).
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from confiner._files import write_atomic
from confiner.curves._table import COLUMNS

FORMAT = "confiner-master-surface"
FORMAT_VERSION = 1

AXIS_DESCRIPTIONS: dict[str, str] = {
    "load.pressure_ratio": "P/E_gel: piston pressure / gel Young's modulus (dimensionless)",
    "geometry.cell_height": "h0/D0: initial cell height / initial diameter (dimensionless)",
}
"""What the second axes known today mean (any numeric configuration key may be one)."""

_TEXT = ("status", "reason")


def surface_columns(axis: str) -> list[str]:
    """The columns of a surface file: ratio, the second axis, then the curve's columns."""
    return ["ratio", axis, *(c for c in COLUMNS if c != "ratio")]


def is_surface_text(text: str) -> bool:
    """Whether a table's text is a master surface (its JSON header says so)."""
    head = [ln[2:] for ln in text.splitlines() if ln.startswith("#")]
    try:
        return bool(json.loads("\n".join(head)).get("format") == FORMAT)
    except (json.JSONDecodeError, AttributeError):
        return False


def is_surface_file(path: str | os.PathLike[str]) -> bool:
    """Whether the file at ``path`` is a master surface (reads only its header).

    Raises
    ------
    OSError
        If the file cannot be read (``FileNotFoundError`` when it is missing).
    """
    head: list[str] = []
    with open(path, encoding="utf-8", errors="replace") as fh:
        for line in fh:
            if not line.startswith("#"):
                break
            head.append(line)
    return is_surface_text("".join(head))


@dataclass(frozen=True)
class MasterSurface:
    """lambda_d over a product grid of E_cell/E_gel and a second axis.

    Attributes
    ----------
    axis : str
        The second axis: a numeric configuration key, e.g. ``load.pressure_ratio``.
    points : dict of str to numpy.ndarray
        One array per column of :func:`surface_columns`, one entry per grid point,
        ordered by ratio (stiff to soft), then by the second axis (ascending).
    metadata : dict
        Identifier, provenance, configuration, units, valid region, interpolation
        error (leave-one-out).

    Examples
    --------
    >>> s = MasterSurface.from_grid("load.pressure_ratio", [1.0, 0.1], [0.01, 0.02],
    ...                             [[1.1, 1.2], [1.3, 1.4]])
    >>> s.grid()[2].tolist()
    [[1.1, 1.2], [1.3, 1.4]]
    """

    axis: str
    points: dict[str, np.ndarray]
    metadata: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_grid(
        cls,
        axis: str,
        ratios: Any,
        values: Any,
        lambda_d: Any,
        status: Any = None,
        metadata: dict[str, Any] | None = None,
    ) -> MasterSurface:
        """A surface from its grid: ``lambda_d[i, j]`` at ``ratios[i]``, ``values[j]``.

        ``status`` (same shape) defaults to ``converged`` where lambda_d is finite.
        Columns other than lambda_d are NaN (a synthetic or hand-made table); the
        metadata gets the format and the second axis unless ``metadata`` sets them.
        """
        r, v = np.asarray(ratios, dtype=float), np.asarray(values, dtype=float)
        lam = np.asarray(lambda_d, dtype=float).reshape(len(r), len(v))
        if status is None:
            status = np.where(np.isfinite(lam), "converged", "failed")
        st = np.asarray(status, dtype=object).reshape(lam.shape)
        rr, vv = np.meshgrid(r, v, indexing="ij")
        n = lam.size
        points: dict[str, np.ndarray] = {}
        for name in surface_columns(axis):
            if name == "ratio":
                points[name] = rr.ravel()
            elif name == axis:
                points[name] = vv.ravel()
            elif name == "lambda_d":
                points[name] = lam.ravel().copy()
            elif name == "status":
                points[name] = st.ravel().copy()
            elif name == "reason":
                points[name] = np.array(["" for _ in range(n)], dtype=object)
            elif name == "newton_iterations":
                points[name] = np.zeros(n, dtype=int)
            else:
                points[name] = np.full(n, math.nan)
        meta: dict[str, Any] = {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "second_axis": {
                "key": axis,
                "description": AXIS_DESCRIPTIONS.get(axis, f"the configuration value {axis}"),
                "values": [float(x) for x in sorted(v)],
                "interpolation": "log10" if bool(np.all(v > 0)) else "linear",
            },
            **(metadata or {}),
        }
        return cls(axis, _sorted(points, axis), meta)

    @property
    def table_id(self) -> str:
        """Identifier of the table (configuration and content)."""
        return str(self.metadata.get("table_id", ""))

    @property
    def converged(self) -> np.ndarray:
        """Mask of valid, converged points (long format)."""
        return (self.points["status"] == "converged") & np.isfinite(self.points["lambda_d"])

    def __len__(self) -> int:
        return len(self.points["ratio"])

    def grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(ratios, values, lambda_d, status)``: ratios stiff to soft, second axis
        ascending, and the (n_ratio, n_value) arrays; a combination without a row
        has status ``missing`` and NaN."""
        ratios = np.unique(self.points["ratio"])[::-1]
        values = np.unique(self.points[self.axis])
        lam = np.full((len(ratios), len(values)), math.nan)
        status = np.full(lam.shape, "missing", dtype=object)
        i = np.searchsorted(-ratios, -self.points["ratio"])
        j = np.searchsorted(values, self.points[self.axis])
        lam[i, j] = self.points["lambda_d"]
        status[i, j] = self.points["status"]
        return ratios, values, lam, status

    def content_hash(self) -> str:
        """SHA-256 (16 hex) of the table body: identifies the numbers themselves."""
        return hashlib.sha256(_body_text(self.points, self.axis).encode()).hexdigest()[:16]

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the table atomically (temporary file + rename)."""
        header = "\n".join("# " + line for line in json.dumps(self.metadata, indent=1).split("\n"))
        return write_atomic(path, header + "\n" + _body_text(self.points, self.axis))

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> MasterSurface:
        """Read a table written by :meth:`save`."""
        return cls.from_text(Path(path).read_text(encoding="utf-8"), source=str(path))

    @classmethod
    def from_text(cls, text: str, source: str = "<text>") -> MasterSurface:
        """Parse the file format (see the module docstring)."""
        head = [ln[2:] for ln in text.splitlines() if ln.startswith("#")]
        body = [ln for ln in text.splitlines() if ln and not ln.startswith("#")]
        try:
            metadata = json.loads("\n".join(head))
        except json.JSONDecodeError as exc:
            raise ValueError(f"{source}: the JSON header cannot be read ({exc})") from exc
        if not isinstance(metadata, dict) or metadata.get("format") != FORMAT:
            raise ValueError(f"{source}: not a confiner master surface (format {FORMAT!r})")
        axis = metadata.get("second_axis", {}).get("key")
        if not isinstance(axis, str) or not axis:
            raise ValueError(f"{source}: the header does not name the second axis")
        rows = list(csv.DictReader(body, delimiter="\t"))
        if not rows:
            raise ValueError(f"{source}: the table has no points")
        if axis not in rows[0]:
            raise ValueError(f"{source}: no {axis!r} column for the second axis")
        points: dict[str, np.ndarray] = {}
        for name in surface_columns(axis):
            values = [row.get(name) or "" for row in rows]
            if name in _TEXT:
                points[name] = np.array(values, dtype=object)
            elif name == "newton_iterations":
                points[name] = np.array([int(v or 0) for v in values])
            else:
                try:
                    points[name] = np.array([float(v) if v else math.nan for v in values])
                except ValueError as exc:
                    raise ValueError(f"{source}: column {name!r}: {exc}") from None
        return cls(axis, points, metadata)


def _sorted(points: dict[str, np.ndarray], axis: str) -> dict[str, np.ndarray]:
    order = np.lexsort((points[axis], -points["ratio"]))
    return {k: v[order] for k, v in points.items()}


def _body_text(points: dict[str, np.ndarray], axis: str) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, delimiter="\t", lineterminator="\n")
    names = surface_columns(axis)
    writer.writerow(names)
    for i in range(len(points["ratio"])):
        row: list[str] = []
        for name in names:
            v = points[name][i]
            if name in _TEXT:
                row.append(str(v).replace("\t", " ").replace("\n", " "))
            elif name == "newton_iterations":
                row.append(str(int(v)))
            else:
                row.append(repr(float(v)))
        writer.writerow(row)
    return buf.getvalue()
