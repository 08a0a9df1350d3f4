"""Measuring cells in micrographs: from before/after images to the identify table.

The pipeline: :func:`read_image` (pixel size from OME/ImageJ/vendor metadata or
given) -> :func:`segment` (background correction, threshold, watershed) ->
:func:`measure_cells` (sub-pixel edge: area-equivalent, Feret and ellipse
diameters, edge blur) -> :func:`pair_cells` (drift-corrected nearest centroids)
-> flags -> rows ``cell_id, d0_um, df_um, sigma_d_um, measure_flag,
measure_note, ...`` (:func:`measure_pair`, :func:`measure_stack`) ->
:func:`write_table`. Needs the optional extra ``images`` (scikit-image,
tifffile, imageio).
"""

from confiner.measure._errors import ImageError
from confiner.measure._flags import FLAGS, FlagOptions
from confiner.measure._folder import find_pairs
from confiner.measure._io import Micrograph, as_micrograph, read_image
from confiner.measure._pairing import pair_by_labels, pair_cells, phase_drift_px
from confiner.measure._pipeline import (
    FrameMeasurement,
    Measurement,
    MeasureOptions,
    measure_frame,
    measure_pair,
    measure_stack,
)
from confiner.measure._qc import chart_figure, overlay_figure
from confiner.measure._segment import Segmentation, SegmentOptions, segment
from confiner.measure._shape import CellShape, feret_diameters, measure_cells, polygon_moments
from confiner.measure._synthetic import SyntheticCell, synthetic_image
from confiner.measure._table import COLUMNS, check_outputs, sidecar_path, write_table
from confiner.measure._uncertainty import diameter_sigma_um

__all__ = [
    "COLUMNS",
    "FLAGS",
    "CellShape",
    "FlagOptions",
    "FrameMeasurement",
    "ImageError",
    "MeasureOptions",
    "Measurement",
    "Micrograph",
    "SegmentOptions",
    "Segmentation",
    "SyntheticCell",
    "as_micrograph",
    "chart_figure",
    "check_outputs",
    "diameter_sigma_um",
    "feret_diameters",
    "find_pairs",
    "measure_cells",
    "measure_frame",
    "measure_pair",
    "measure_stack",
    "overlay_figure",
    "pair_by_labels",
    "pair_cells",
    "phase_drift_px",
    "polygon_moments",
    "read_image",
    "segment",
    "sidecar_path",
    "synthetic_image",
    "write_table",
]
