"""From micrographs to the identify table: segment, measure, pair, flag (one place)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from confiner._errors import ConfigError
from confiner.measure._errors import ImageError
from confiner.measure._flags import FLAGS, FlagOptions, Flags, flag_cell
from confiner.measure._io import Micrograph
from confiner.measure._pairing import pair_by_labels, pair_cells, phase_drift_px
from confiner.measure._segment import Segmentation, SegmentOptions, segment
from confiner.measure._shape import CellShape, measure_cells
from confiner.measure._uncertainty import diameter_sigma_um

Diameter = Literal["area", "feret_mean", "ellipse_mean", "axes"]
DIAMETERS = ("area", "feret_mean", "ellipse_mean", "axes")


@dataclass(frozen=True)
class MeasureOptions:
    """Everything that decides a measurement besides the images.

    Attributes
    ----------
    segment : SegmentOptions
    flags : FlagOptions
    diameter : {"area", "feret_mean", "ellipse_mean", "axes"}
        Which diameter goes into ``d0_um``/``df_um``: area-equivalent (default), the
        mean of the min and max Feret widths, or the mean of the ellipse axes; or
        ``"axes"``: the moment ellipse's axes as ``d0_major_um, d0_minor_um,
        df_major_um, df_minor_um`` instead of ``d0_um``/``df_um``, which ``confiner
        identify`` reads as an elongated cell's (the area-equivalent diameter with the
        elongation's correction).
    max_offset : float
        Pairing gate: centroids, drift removed, at most this many before-diameters apart.
    margin_px : int
        Neighbourhood of each cell for its edge and surroundings level (px).
    """

    segment: SegmentOptions = field(default_factory=SegmentOptions)
    flags: FlagOptions = field(default_factory=FlagOptions)
    diameter: Diameter = "area"
    max_offset: float = 0.5
    margin_px: int = 10

    def __post_init__(self) -> None:
        if self.diameter not in DIAMETERS:
            raise ConfigError(f"diameter {self.diameter!r}: choose {', '.join(DIAMETERS)}")
        if not 0 < self.max_offset <= 5:
            raise ConfigError(f"max_offset {self.max_offset}: allowed (0, 5] diameters")
        if not 2 <= self.margin_px <= 100:
            raise ConfigError(f"margin_px {self.margin_px}: allowed 2..100 px")


@dataclass(frozen=True)
class FrameMeasurement:
    """One frame: its image, segmentation and cells, with the id and flag of each label.

    ``name`` is the frame's role in the flag reasons (``"before"``, ``"frame 3"``),
    ``title`` names it on its QC overlay (file and role).
    """

    name: str
    title: str
    image: NDArray[np.float64]
    segmentation: Segmentation
    shapes: list[CellShape]
    ids: dict[int, str] = field(default_factory=dict)
    flags: dict[int, str] = field(default_factory=dict)


@dataclass
class Measurement:
    """The result of measuring a pair, a folder of pairs or a stack.

    Attributes
    ----------
    rows : list of dict
        One output row per cell (per cell and frame for a stack), see :data:`COLUMNS`.
    frames : list of FrameMeasurement
        Every frame measured (for the QC overlays).
    drifts_px : list of (float, float)
        Drift ``after - before`` of each pairing (px; x, y).
    """

    rows: list[dict[str, Any]] = field(default_factory=list)
    frames: list[FrameMeasurement] = field(default_factory=list)
    drifts_px: list[tuple[float, float]] = field(default_factory=list)

    def extend(self, other: Measurement) -> None:
        """Append another measurement's rows, frames and drifts."""
        self.rows += other.rows
        self.frames += other.frames
        self.drifts_px += other.drifts_px


def measure_frame(
    image: NDArray[np.float64],
    options: MeasureOptions,
    *,
    name: str = "frame",
    title: str = "",
    saturated: NDArray[np.bool_] | None = None,
    labels: NDArray[np.int64] | None = None,
) -> FrameMeasurement:
    """Segment (or take the user's ``labels``) and measure one frame."""
    seg = segment(image, options.segment)
    if labels is not None:
        if labels.shape != image.shape:
            raise ImageError(
                f"{name}: label image {labels.shape} and image {image.shape} differ in size"
            )
        seg = Segmentation(labels.astype(np.int64), seg.corrected, seg.threshold, seg.sign)
    shapes = measure_cells(seg.corrected, seg.labels, saturated, margin_px=options.margin_px)
    return FrameMeasurement(name, title or name, image, seg, shapes)


def _diameter(shape: CellShape, kind: Diameter) -> float:
    if kind == "feret_mean":
        return 0.5 * (shape.feret_min_px + shape.feret_max_px)
    if kind == "ellipse_mean":
        return 0.5 * (shape.ellipse_major_px + shape.ellipse_minor_px)
    return shape.diameter_px


def _side(shape: CellShape | None, tag: str, p: float) -> dict[str, float]:
    keys = ("feret_min", "feret_max", "ellipse_major", "ellipse_minor")
    if shape is None:
        out = {f"{tag}_{k}_um": math.nan for k in keys}
        out |= {f"x{tag[1:]}_um": math.nan, f"y{tag[1:]}_um": math.nan}
        return out | {f"blur{tag[1:]}_px": math.nan}
    out = {f"{tag}_{k}_um": getattr(shape, f"{k}_px") * p for k in keys}
    out |= {f"x{tag[1:]}_um": shape.x_px * p, f"y{tag[1:]}_um": shape.y_px * p}
    return out | {f"blur{tag[1:]}_px": shape.blur_px}


def _row(
    cell_id: str,
    s0: CellShape | None,
    s1: CellShape | None,
    flags: Flags,
    p: float,
    options: MeasureOptions,
) -> dict[str, Any]:
    truncated = "border" in flags.codes
    blurs = [s.blur_px for s in (s0, s1) if s is not None]
    sigma = float(np.max(diameter_sigma_um(p, blurs))) if blurs else math.nan
    row: dict[str, Any] = {"cell_id": cell_id}
    if options.diameter == "axes":
        for stage, shape in (("d0", s0), ("df", s1)):
            for axis in ("major", "minor"):
                value = getattr(shape, f"ellipse_{axis}_px") * p if shape else math.nan
                row[f"{stage}_{axis}_um"] = math.nan if truncated else value
    else:
        d0 = _diameter(s0, options.diameter) * p if s0 is not None and not truncated else math.nan
        df = _diameter(s1, options.diameter) * p if s1 is not None and not truncated else math.nan
        row |= {"d0_um": d0, "df_um": df}
    row["sigma_d_um"] = sigma
    row |= {"measure_flag": flags.flag, "measure_note": flags.note}
    return row | _side(s0, "d0", p) | _side(s1, "df", p)


def _pair_rows(
    f0: FrameMeasurement,
    f1: FrameMeasurement,
    pairs: list[tuple[int, int]],
    drift: tuple[float, float],
    p: float,
    options: MeasureOptions,
    prefix: str,
    by_labels: bool = False,
) -> list[dict[str, Any]]:
    partner = dict(pairs)
    taken = set(partner.values())
    extra = [j for j in range(len(f1.shapes)) if j not in taken]
    if by_labels:  # the user's numbers are the ids
        ids0 = {s.label: f"{prefix}{s.label}" for s in f0.shapes}
        ids1 = {s.label: f"{prefix}{s.label}" for s in f1.shapes}
    else:
        ids0 = {s.label: f"{prefix}{k + 1}" for k, s in enumerate(f0.shapes)}
        ids1 = {f1.shapes[j].label: ids0[f0.shapes[i].label] for i, j in pairs}
        n0 = len(f0.shapes)
        ids1 |= {f1.shapes[j].label: f"{prefix}{n0 + n + 1}" for n, j in enumerate(extra)}
    f0.ids.update(ids0)
    f1.ids.update(ids1)
    rows = []
    entries: list[tuple[int | None, int | None]] = [
        (i, partner.get(i)) for i in range(len(f0.shapes))
    ]
    entries += [(None, j) for j in extra]
    for i, j in entries:
        s0 = f0.shapes[i] if i is not None else None
        s1 = f1.shapes[j] if j is not None else None
        flags = Flags()
        round_read = options.diameter != "axes"  # one diameter: an oval cell is flagged
        if s0 is not None:
            flag_cell(s0, f0.name, flags, options.flags, ids0, aspect=round_read)
        if s1 is not None:
            flag_cell(s1, f1.name, flags, options.flags, ids1, aspect=round_read)
        if s1 is None:
            flags.add(
                "unpaired",
                f"label {s0.label} missing in the {f1.name} labels"  # type: ignore[union-attr]
                if by_labels
                else f"no cell in the {f1.name} frame within {options.max_offset:g} D0 of "
                f"its position after the drift ({drift[0]:+.1f}, {drift[1]:+.1f}) px",
            )
        if s0 is None:
            flags.add(
                "unpaired",
                f"label {s1.label} missing in the {f0.name} labels"  # type: ignore[union-attr]
                if by_labels
                else f"no cell in the {f0.name} frame at this position",
            )
        cell_id = ids0[s0.label] if s0 is not None else ids1[s1.label]  # type: ignore[union-attr]
        for frame, s in ((f0, s0), (f1, s1)):
            if s is not None:
                frame.flags[s.label] = flags.flag
        rows.append(_row(cell_id, s0, s1, flags, p, options))
    return rows


def _check_frames(before: Micrograph, after: Micrograph) -> None:
    if before.frames.shape[1:] != after.frames.shape[1:]:
        raise ImageError(
            f"frame sizes differ: {before.path or 'before'} is {before.frames.shape[1:]}, "
            f"{after.path or 'after'} is {after.frames.shape[1:]} (rows, cols); crop or "
            "export both at the same size"
        )
    if abs(before.pixel_size_um - after.pixel_size_um) > 1e-6 * before.pixel_size_um:
        raise ImageError(
            f"pixel sizes differ: {before.pixel_size_um:g} µm ({before.pixel_size_source}) "
            f"and {after.pixel_size_um:g} µm ({after.pixel_size_source}); give "
            "--pixel-size-um if they are the same optics"
        )
    for mg in (before, after):
        if len(mg.frames) != 1:
            raise ImageError(
                f"{mg.path}: {len(mg.frames)} frames; a before/after pair takes one frame "
                "each (give a stack alone for a time series)"
            )


def _pairs(
    f0: FrameMeasurement, f1: FrameMeasurement, options: MeasureOptions, by_labels: bool
) -> tuple[list[tuple[int, int]], tuple[float, float]]:
    if by_labels:
        pairs = pair_by_labels(f0.shapes, f1.shapes)
        if not pairs:
            return pairs, (0.0, 0.0)
        i, j = np.array(pairs).T
        d = [np.median([f1.shapes[b].x_px - f0.shapes[a].x_px for a, b in zip(i, j, strict=True)])]
        d += [np.median([f1.shapes[b].y_px - f0.shapes[a].y_px for a, b in zip(i, j, strict=True)])]
        return pairs, (float(d[0]), float(d[1]))
    guess = phase_drift_px(f0.segmentation.corrected, f1.segmentation.corrected)
    return pair_cells(f0.shapes, f1.shapes, guess, max_offset=options.max_offset)


def measure_pair(
    before: Micrograph,
    after: Micrograph,
    options: MeasureOptions | None = None,
    *,
    labels: tuple[NDArray[np.int64], NDArray[np.int64]] | None = None,
    prefix: str = "",
) -> Measurement:
    """Measure the cells of a before/after pair and pair them.

    Parameters
    ----------
    before, after : Micrograph
        One frame each, same size and pixel size.
    options : MeasureOptions, optional
    labels : (ndarray, ndarray), optional
        User label images (0 = background, the same value = the same cell in both
        frames): they replace the segmentation, decide the pairs and give the ids.
    prefix : str
        Prepended to the cell ids (``"img3-"`` for a folder of pairs).

    Returns
    -------
    Measurement
        Rows with ``cell_id, d0_um, df_um, sigma_d_um, measure_flag, measure_note``
        and the extra shape columns.
    """
    opts = options or MeasureOptions()
    _check_frames(before, after)
    sat = [m.saturated[0] if m.saturated is not None else None for m in (before, after)]
    lab = labels if labels is not None else (None, None)
    f0 = measure_frame(
        before.frames[0], opts, name="before", title=_title(before, "before"),
        saturated=sat[0], labels=lab[0],
    )  # fmt: skip
    f1 = measure_frame(
        after.frames[0], opts, name="after", title=_title(after, "after"),
        saturated=sat[1], labels=lab[1],
    )  # fmt: skip
    pairs, drift = _pairs(f0, f1, opts, labels is not None)
    rows = _pair_rows(
        f0, f1, pairs, drift, before.pixel_size_um, opts, prefix, by_labels=labels is not None
    )
    return Measurement(rows, [f0, f1], [drift])


def _title(mg: Micrograph, role: str) -> str:
    return f"{mg.path.name} ({role})" if mg.path is not None else role


def measure_stack(stack: Micrograph, options: MeasureOptions | None = None) -> Measurement:
    """Measure a time-lapse stack: one diameter series per cell of the first frame.

    Each frame is paired with the previous one (drift corrected), so a cell is
    followed through the stack; ``d0_um`` is its diameter in frame 0 and
    ``df_um`` the one in frame ``k`` of each row (columns ``frame`` and, when
    the metadata gives the interval, ``time_s``). Cells that appear after
    frame 0 are not reported; a cell lost in one frame is ``unpaired`` from
    then on.

    Raises
    ------
    ImageError
        If the stack has fewer than 2 frames.
    """
    opts = options or MeasureOptions()
    if opts.diameter == "axes":
        raise ConfigError(
            "diameter 'axes' is for a before/after pair or a folder of pairs: a stack's "
            "diameter series is read as a round cell's (choose area, feret_mean or "
            "ellipse_mean)"
        )
    n = len(stack.frames)
    if n < 2:
        raise ImageError(
            f"{stack.path or 'stack'}: 1 frame; a time-lapse needs >= 2 frames (for one "
            "before/after pair give BEFORE AFTER)"
        )
    from confiner._progress import progress

    frames = [
        measure_frame(
            stack.frames[k],
            opts,
            name=f"frame {k}",
            title=_title(stack, f"frame {k}"),
            saturated=stack.saturated[k] if stack.saturated is not None else None,
        )
        for k in progress(range(n), total=n, desc="frames", unit="frame")
    ]
    p = stack.pixel_size_um
    first = frames[0]
    first.ids.update({s.label: str(i + 1) for i, s in enumerate(first.shapes)})
    track: dict[int, int | None] = {i: i for i in range(len(first.shapes))}
    out = Measurement(frames=frames)
    for k in range(1, n):
        prev, cur = frames[k - 1], frames[k]
        pairs, drift = _pairs(prev, cur, opts, False)
        out.drifts_px.append(drift)
        step = dict(pairs)
        for i, j_prev in track.items():
            track[i] = step.get(j_prev) if j_prev is not None else None
        for i, s0 in enumerate(first.shapes):
            j = track[i]
            s1 = cur.shapes[j] if j is not None else None
            flags = Flags()
            flag_cell(s0, first.name, flags, opts.flags, first.ids)
            if s1 is not None:
                cur.ids[s1.label] = first.ids[s0.label]
                flag_cell(s1, cur.name, flags, opts.flags, cur.ids)
            else:
                flags.add("unpaired", f"not followed into {cur.name}")
            row = _row(first.ids[s0.label], s0, s1, flags, p, opts)
            row["frame"] = k
            if stack.frame_interval_s:
                row["time_s"] = k * stack.frame_interval_s
            out.rows.append(row)
            if s1 is not None:
                cur.flags[s1.label] = flags.flag
            first.flags[s0.label] = _worst(first.flags.get(s0.label), flags.flag)
    return out


def _worst(old: str | None, new: str) -> str:
    """The union of two ``measure_flag`` values (``"ok"`` when both are ok)."""
    both = set((old or "ok").split(";")) | set(new.split(";"))
    return ";".join(c for c in FLAGS if c in both) or "ok"
