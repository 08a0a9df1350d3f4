"""Fiji/ImageJ Results exports: one row per object per frame, paired into cells.

Fiji's *Analyze > Measure* writes one row per measured object, with a blank-headed
row-number column, ``Label`` (with *Display label*), ``X``/``Y`` (*Centroid*),
``Feret``/``MinFeret`` (*Feret's diameter*), ``Major``/``Minor`` (*Fit ellipse*),
``Area`` and ``Slice`` (*Stack position*). A before/after pair is two slices of a
stack (or two frames): each cell appears once in each. Pairing:

- ``label``: the ROI names in ``Label`` (``image:roi``, or ``image:roi:slice`` in a
  stack) match between the two slices, as when each cell's ROI is named in the ROI
  Manager;
- ``centroid``: nearest centroids after removing the common drift (the median
  displacement of mutual nearest neighbours), one-to-one (Hungarian assignment),
  refusing pairs farther apart than ``max_drift`` after the drift is removed;
- ``auto`` (default): labels when they pair every object, else centroids.

Lengths are Fiji's calibrated unit (µm when the image is calibrated); otherwise
give the pixel size.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree

from confiner._errors import MeasurementTableError
from confiner.identify._read import numeric_column

DIAMETERS = ("Feret", "MinFeret", "ellipse", "area")
"""Diameter measures: max caliper, min caliper, the fitted ellipse's axes (an elongated
cell's, read through sqrt(Major*Minor) with the elongation's correction), 2 sqrt(Area/pi)."""

FRAME_COLUMNS = ("Slice", "Frame", "T")


def is_fiji_results(frame: pd.DataFrame) -> bool:
    """Whether a table looks like a Fiji Results export (one row per object)."""
    cols = set(frame.columns)
    return bool(cols & {"Feret", "MinFeret", "Major", "Area"}) and "d0_um" not in cols


def _diameter(frame: pd.DataFrame, measure: str) -> np.ndarray:
    need = {
        "Feret": ("Feret",),
        "MinFeret": ("MinFeret",),
        "ellipse": ("Major", "Minor"),
        "area": ("Area",),
    }
    if measure not in need:
        raise MeasurementTableError(
            f"Fiji diameter {measure!r} unknown; choose one of {', '.join(DIAMETERS)}"
        )
    missing = [c for c in need[measure] if c not in frame.columns]
    if missing:
        raise MeasurementTableError(
            f"the Fiji table has no {', '.join(missing)} column for --fiji-diameter {measure}; "
            "tick it in Analyze > Set Measurements, or choose another of "
            f"{', '.join(DIAMETERS)}"
        )
    if measure == "ellipse":
        return np.sqrt(numeric_column(frame, "Major") * numeric_column(frame, "Minor"))
    if measure == "area":
        return 2.0 * np.sqrt(numeric_column(frame, "Area") / np.pi)
    return numeric_column(frame, measure)


def roi_name(label: str) -> str:
    """The ROI name in a Fiji label: ``image:roi`` or, in a stack, ``image:roi:slice``.

    Examples
    --------
    >>> roi_name("plate1.tif:cell1:2"), roi_name("plate1.tif:cell1"), roi_name("plate1.tif")
    ('cell1', 'cell1', '')
    """
    parts = [p.strip() for p in str(label).split(":")]
    if len(parts) <= 1:
        return ""
    return ":".join(parts[1:-1] if len(parts) > 2 else parts[1:])


def _roi_names(labels: pd.Series) -> pd.Series:
    return labels.astype(str).map(roi_name)


def _pair_by_label(before: pd.DataFrame, after: pd.DataFrame) -> list[tuple[int, int]] | None:
    if "Label" not in before.columns:
        return None
    a, b = _roi_names(before["Label"]), _roi_names(after["Label"])
    if a.duplicated().any() or b.duplicated().any() or set(a) != set(b):
        return None
    where = {name: j for j, name in enumerate(b)}
    return [(i, where[name]) for i, name in enumerate(a)]


def _pair_by_centroid(
    p0: np.ndarray, p1: np.ndarray, max_drift: float
) -> tuple[list[tuple[int, int]], np.ndarray]:
    """One-to-one pairs of points after removing the common drift."""
    t0, t1 = cKDTree(p0), cKDTree(p1)
    _, j_of_i = t1.query(p0)
    _, i_of_j = t0.query(p1)
    mutual = [i for i, j in enumerate(j_of_i) if i_of_j[j] == i]
    drift = np.median(p1[j_of_i[mutual]] - p0[mutual], axis=0) if mutual else np.zeros(2)
    cost = np.linalg.norm(p0[:, None, :] + drift - p1[None, :, :], axis=2)
    rows, cols = linear_sum_assignment(cost)
    pairs = [(int(i), int(j)) for i, j in zip(rows, cols, strict=True) if cost[i, j] <= max_drift]
    return pairs, drift


def fiji_measurements(
    frame: pd.DataFrame,
    *,
    diameter: str = "Feret",
    frames: tuple[int, int] | None = None,
    pair_by: str = "auto",
    max_drift: float | None = None,
) -> pd.DataFrame:
    """Pair a Fiji Results table's before/after objects into ``cell_id, d0_um, df_um``.

    Parameters
    ----------
    frame : pandas.DataFrame
        The Results table as read (text values).
    diameter : {"Feret", "MinFeret", "ellipse", "area"}
        Which Fiji measure is the cell diameter.
    frames : (int, int), optional
        The before and after slice numbers; default: the two slices in the table.
    pair_by : {"auto", "label", "centroid"}
        How objects are paired between the slices (see the module notes).
    max_drift : float, optional
        Largest distance between a cell's two centroids after the common drift is
        removed (same unit as the table); default: half the median diameter.

    Returns
    -------
    pandas.DataFrame
        One row per cell: ``cell_id, d0_um, df_um`` (with ``diameter="ellipse"``
        the fitted ellipse's axes instead, ``d0_major_um, d0_minor_um, df_major_um,
        df_minor_um``, which are read as an elongated cell's: the area-equivalent
        diameter sqrt(Major x Minor) with the elongation's correction) then ``label``,
        ``pairing`` (how it was paired, or why not), ``pair_distance``, every other
        Fiji column of both slices as ``<column>_before``/``<column>_after``, and
        ``x0, y0, x1, y1``. Unpaired objects keep a row with the other diameter
        empty.

    Raises
    ------
    MeasurementTableError
        No frame column, not exactly two slices, missing measure or centroid columns.
    """
    if pair_by not in ("auto", "label", "centroid"):
        raise MeasurementTableError(f"pairing {pair_by!r} unknown; use auto, label or centroid")
    frame_col = next((c for c in FRAME_COLUMNS if c in frame.columns), None)
    if frame_col is None:
        raise MeasurementTableError(
            "a Fiji Results table needs a Slice column to tell the before and after frames "
            "apart (Analyze > Set Measurements > Stack position); or give a table with "
            "d0_um and df_um columns"
        )
    slices = numeric_column(frame, frame_col)
    present = sorted({int(s) for s in slices[np.isfinite(slices)]})
    if frames is None:
        if len(present) != 2:
            raise MeasurementTableError(
                f"the Fiji table has {len(present)} slices ({', '.join(map(str, present))}); "
                "say which two are before and after, e.g. --frames 1,2"
            )
        frames = (present[0], present[1])
    for f in frames:
        if f not in present:
            raise MeasurementTableError(
                f"slice {f} is not in the table; it has {', '.join(map(str, present))}"
            )
    d = _diameter(frame, diameter)
    parts = [frame[slices == f].reset_index(drop=True) for f in frames]
    dias = [d[slices == f] for f in frames]
    before, after = parts
    pairs = None if pair_by == "centroid" else _pair_by_label(before, after)
    if pairs is None and pair_by == "label":
        raise MeasurementTableError(
            "cannot pair by label: the ROI names in Label are not the same unique set in both "
            "slices; name each cell's ROI, or use --pair-by centroid"
        )
    how = "label"
    distance = np.full(len(before), np.nan)
    centroids = None
    if {"X", "Y"} <= set(frame.columns):
        centroids = [
            np.column_stack([numeric_column(p, "X"), numeric_column(p, "Y")]) for p in parts
        ]
    if pairs is None:
        if centroids is None:
            raise MeasurementTableError(
                "cannot pair the slices: no matching ROI names and no X, Y centroid columns "
                "(Analyze > Set Measurements > Centroid)"
            )
        limit = max_drift if max_drift is not None else 0.5 * float(np.nanmedian(dias[0]))
        pairs, drift = _pair_by_centroid(centroids[0], centroids[1], limit)
        how = f"centroid (drift {drift[0]:+.3g}, {drift[1]:+.3g})"
        for pi, pj in pairs:
            distance[pi] = float(np.linalg.norm(centroids[1][pj] - centroids[0][pi] - drift))
    rows: list[tuple[int | None, int | None, str]] = []
    matched_after = set()
    label_of = before["Label"].astype(str) if "Label" in before.columns else None
    for a, b in pairs:
        matched_after.add(b)
        rows.append((a, b, how))
    for a in sorted(set(range(len(before))) - {a for a, _ in pairs}):
        rows.append((a, None, f"unpaired: no object in slice {frames[1]} matches"))
    for b in sorted(set(range(len(after))) - matched_after):
        rows.append((None, b, f"unpaired: no object in slice {frames[0]} matches"))
    axes = (
        {
            f"{stage}_{axis}_um": numeric_column(part, axis.capitalize())
            for stage, part in (("d0", before), ("df", after))
            for axis in ("major", "minor")
        }
        if diameter == "ellipse"
        else {}
    )
    out = []
    for n, (i, j, note) in enumerate(rows, start=1):
        label = ""
        if label_of is not None:
            src = before if i is not None else after
            label = str(src["Label"].iloc[i if i is not None else j])
        rec: dict[str, object] = {
            "cell_id": _roi_names(pd.Series([label])).iloc[0]
            if label and how == "label"
            else str(n),
        }
        if axes:  # an oval cell's axes: read as an elongated cell
            for name, column in axes.items():
                k = i if name.startswith("d0") else j
                rec[name] = column[k] if k is not None else np.nan
        else:
            rec["d0_um"] = dias[0][i] if i is not None else np.nan
            rec["df_um"] = dias[1][j] if j is not None else np.nan
        rec |= {
            "label": label,
            "pairing": note,
            "pair_distance": distance[i] if i is not None else np.nan,
        }
        for col in before.columns:
            if col not in (frame_col, "Label"):
                rec[f"{col}_before"] = before[col].iloc[i] if i is not None else ""
                rec[f"{col}_after"] = after[col].iloc[j] if j is not None else ""
        if centroids is not None:
            rec.update(
                x0=centroids[0][i, 0] if i is not None else np.nan,
                y0=centroids[0][i, 1] if i is not None else np.nan,
                x1=centroids[1][j, 0] if j is not None else np.nan,
                y1=centroids[1][j, 1] if j is not None else np.nan,
            )
        out.append(rec)
    return pd.DataFrame(out)
