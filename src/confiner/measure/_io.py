"""Reading micrographs and their pixel size (TIFF/OME/ImageJ, PNG/JPEG, vendor formats)."""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from confiner.measure._errors import ImageError

#: Length units found in OME / ImageJ / vendor metadata, in µm.
_UNITS_UM = {
    "m": 1e6, "mm": 1e3, "cm": 1e4, "µm": 1.0, "μm": 1.0, "um": 1.0, "micron": 1.0,
    "microns": 1.0, "micrometer": 1.0, "nm": 1e-3, "nanometer": 1e-3,
}  # fmt: skip

#: Image suffixes read by each reader, and the optional package that reader needs.
_PLAIN = (".png", ".jpg", ".jpeg", ".bmp", ".gif")
_TIFF = (".tif", ".tiff", ".ome.tif", ".ome.tiff")
_VENDOR = {".nd2": "nd2", ".czi": "czifile", ".lif": "liffile"}

#: Above this fraction of pixels at the integer type's maximum an image is rejected.
MAX_SATURATED_FRACTION = 0.25


@dataclass(frozen=True)
class Micrograph:
    """Grey-level frames of one file with their pixel size.

    Attributes
    ----------
    frames : ndarray of float64, shape (n_frames, rows, cols)
        Intensities (arbitrary units; RGB averaged to grey).
    pixel_size_um : float
        Side of a (square) pixel in the sample plane (µm).
    pixel_size_source : str
        Where the pixel size came from (``"--pixel-size-um"``, ``"ImageJ metadata"``,
        ``"OME metadata"``, ``"nd2 metadata"``, ...).
    path : Path or None
        The file read (None for arrays).
    saturated : ndarray of bool, shape like ``frames``
        Pixels at the integer type's maximum (clipped by the detector).
    frame_interval_s : float or None
        Time between frames of a stack (s) when the metadata gives it.
    """

    frames: NDArray[np.float64]
    pixel_size_um: float
    pixel_size_source: str
    path: Path | None = None
    saturated: NDArray[np.bool_] | None = field(default=None, repr=False)
    frame_interval_s: float | None = None

    @property
    def name(self) -> str:
        """The file name without its image suffix (``"frame"`` for arrays)."""
        if self.path is None:
            return "frame"
        name = self.path.name
        for suffix in sorted((*_TIFF, *_PLAIN, *_VENDOR), key=len, reverse=True):
            if name.lower().endswith(suffix):
                return name[: -len(suffix)]
        return self.path.stem


def _unit_um(unit: Any, where: str) -> float:
    text = str(unit).strip().replace("\\u00B5", "µ").replace("\\u00b5", "µ")
    if text in _UNITS_UM:
        return _UNITS_UM[text]
    raise ImageError(
        f"{where}: pixel-size unit {unit!r} is not a length unit ({', '.join(_UNITS_UM)}); "
        "give --pixel-size-um"
    )


def _ome_pixel_size(xml: str, where: str) -> float | None:
    try:
        root = ET.fromstring(xml)
    except ET.ParseError:
        return None
    for elem in root.iter():
        if elem.tag.endswith("Pixels") and "PhysicalSizeX" in elem.attrib:
            sx = float(elem.attrib["PhysicalSizeX"])
            sy = float(elem.attrib.get("PhysicalSizeY", sx))
            ux = _unit_um(elem.attrib.get("PhysicalSizeXUnit", "µm"), where)
            uy = _unit_um(elem.attrib.get("PhysicalSizeYUnit", "µm"), where)
            return _square(sx * ux, sy * uy, where)
    return None


def _square(sx_um: float, sy_um: float, where: str) -> float:
    if not (sx_um > 0 and math.isfinite(sx_um)):
        raise ImageError(f"{where}: pixel size {sx_um} µm in the metadata is not > 0")
    if abs(sx_um - sy_um) > 1e-3 * sx_um:
        raise ImageError(
            f"{where}: pixels are not square ({sx_um:.6g} x {sy_um:.6g} µm); resample to "
            "square pixels first"
        )
    return sx_um


def _frames_from_axes(data: NDArray[Any], axes: str, where: str, channel: int | None):
    """Reduce an array with tifffile-style axis letters to (frames, rows, cols)."""
    axes = axes.upper()
    if "S" in axes:  # RGB(A) samples: grey = mean of the colour samples
        data = np.moveaxis(data, axes.index("S"), -1)[..., :3].mean(axis=-1)
        axes = axes.replace("S", "")
    if "C" in axes:
        n_c = data.shape[axes.index("C")]
        if n_c > 1 and channel is None:
            raise ImageError(f"{where}: {n_c} channels; choose one with --channel 0..{n_c - 1}")
        c = 0 if channel is None else channel
        if not 0 <= c < n_c:
            raise ImageError(f"{where}: --channel {c} out of range 0..{n_c - 1}")
        data = np.take(data, c, axis=axes.index("C"))
        axes = axes.replace("C", "")
    if "Y" not in axes or "X" not in axes:
        raise ImageError(f"{where}: no Y and X axes in {axes!r}")
    data = np.moveaxis(data, (axes.index("Y"), axes.index("X")), (-2, -1))
    others = list(data.shape[:-2])
    if sum(n > 1 for n in others) > 1:
        raise ImageError(
            f"{where}: more than one non-spatial axis ({axes}, shape {data.shape}); export a "
            "single time series or z-plane"
        )
    return data.reshape(-1, *data.shape[-2:])


def _read_tiff(path: Path, channel: int | None) -> tuple[NDArray[Any], float | None, str, Any]:
    import tifffile

    where = str(path)
    with tifffile.TiffFile(path) as tif:
        series = tif.series[0]
        data = series.asarray()
        axes = series.axes
        size: float | None = None
        source = ""
        interval = None
        if tif.is_ome and tif.ome_metadata:
            size = _ome_pixel_size(tif.ome_metadata, where)
            source = "OME metadata"
        if size is None and tif.is_imagej:
            meta = tif.imagej_metadata or {}
            tags = tif.pages.first.tags
            if "XResolution" in tags and "unit" in meta:
                num, den = tags["XResolution"].value
                ynum, yden = tags["YResolution"].value if "YResolution" in tags else (num, den)
                unit = _unit_um(meta["unit"], where)
                if num > 0 and ynum > 0:
                    size = _square(den / num * unit, yden / ynum * unit, where)
                    source = "ImageJ metadata"
            if meta.get("finterval"):
                interval = float(meta["finterval"])
    return _frames_from_axes(data, axes, where, channel), size, source, interval


def _read_plain(path: Path) -> NDArray[Any]:
    import imageio.v3 as iio

    data = np.asarray(iio.imread(path))
    if data.ndim == 3 and data.shape[-1] in (3, 4):
        return _frames_from_axes(data, "YXS", str(path), None)
    if data.ndim == 2:
        return data[None]
    return _frames_from_axes(data, "TYX", str(path), None)


def _import_vendor(module: str, suffix: str) -> Any:
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImageError(
            f"reading {suffix} files needs the optional package {module!r}: "
            f"pip install 'confiner[vendor-images]' (or pip install {module})"
        ) from None


def _read_vendor(path: Path, channel: int | None) -> tuple[NDArray[Any], float | None, str]:
    suffix = path.suffix.lower()
    mod = _import_vendor(_VENDOR[suffix], suffix)
    where = str(path)
    if suffix == ".nd2":
        with mod.ND2File(path) as f:
            data = f.asarray()
            axes = "".join(f.sizes)
            vx = f.voxel_size()
            # nd2 reports 1.0 µm when the file is not calibrated: treated as unknown.
            size = _square(float(vx.x), float(vx.y), where) if vx.x and vx.x != 1 else None
        return _frames_from_axes(data, axes, where, channel), size, "nd2 metadata"
    if suffix == ".czi":
        with mod.CziFile(path) as f:
            data = f.asarray()
            axes = f.axes.replace("0", "")
            root = ET.fromstring(f.metadata())
        data = data.reshape([n for n, a in zip(data.shape, f.axes, strict=True) if a != "0"])
        dist = {
            d.attrib.get("Id"): float(d.findtext("Value", "nan"))
            for d in root.iter("Distance")
            if d.attrib.get("Id") in ("X", "Y")
        }
        size = None
        if "X" in dist and math.isfinite(dist["X"]):  # metres per pixel
            size = _square(dist["X"] * 1e6, dist.get("Y", dist["X"]) * 1e6, where)
        return _frames_from_axes(data, axes, where, channel), size, "CZI metadata"
    with mod.LifFile(path) as f:
        image = f.images[0]
        data = np.asarray(image.asarray())
        axes = "".join(image.dims)
        x = np.asarray(image.coords["X"], dtype=float)
        y = np.asarray(image.coords["Y"], dtype=float)
    size = None
    if x.size > 1 and y.size > 1:  # coordinates in metres
        size = _square(abs(x[1] - x[0]) * 1e6, abs(y[1] - y[0]) * 1e6, where)
    return _frames_from_axes(data, axes, where, channel), size, "LIF metadata"


def _saturation(raw: NDArray[Any]) -> NDArray[np.bool_]:
    if np.issubdtype(raw.dtype, np.integer):
        return np.asarray(raw == np.iinfo(raw.dtype).max)
    return np.zeros(raw.shape, dtype=bool)


def _validate(frames: NDArray[Any], saturated: NDArray[np.bool_], where: str) -> None:
    if frames.size == 0 or frames.shape[-1] < 8 or frames.shape[-2] < 8:
        raise ImageError(f"{where}: image of shape {frames.shape[1:]} is empty or < 8 x 8 px")
    for k, (frame, sat) in enumerate(zip(frames, saturated, strict=True)):
        label = f"{where} frame {k}" if len(frames) > 1 else where
        if not np.isfinite(frame).all():
            raise ImageError(f"{label}: contains NaN or infinite values")
        lo, hi = float(frame.min()), float(frame.max())
        if hi <= lo:
            raise ImageError(f"{label}: every pixel is {lo:g} (blank image); nothing to segment")
        frac = float(sat.mean())
        if frac > MAX_SATURATED_FRACTION:
            raise ImageError(
                f"{label}: {100 * frac:.0f} % of pixels are saturated (at the maximum "
                f"{hi:g}; at most {100 * MAX_SATURATED_FRACTION:.0f} % allowed); lower the "
                "exposure or gain"
            )


def as_micrograph(
    frames: NDArray[Any],
    pixel_size_um: float,
    *,
    source: str = "given",
    path: Path | None = None,
    frame_interval_s: float | None = None,
) -> Micrograph:
    """Wrap an array (``(rows, cols)`` or ``(n, rows, cols)``) as a validated micrograph.

    Parameters
    ----------
    frames : array_like
        One frame or a stack (intensities, any real or integer type).
    pixel_size_um : float
        Pixel side (µm), > 0.
    """
    raw = np.asarray(frames)
    if raw.ndim == 2:
        raw = raw[None]
    where = str(path) if path is not None else "image"
    if raw.ndim != 3:
        raise ImageError(f"{where}: expected (rows, cols) or (frames, rows, cols), got {raw.shape}")
    if not (isinstance(pixel_size_um, int | float) and pixel_size_um > 0):
        raise ImageError(f"pixel size {pixel_size_um!r} µm must be a number > 0")
    saturated = _saturation(raw)
    data = raw.astype(np.float64)
    _validate(data, saturated, where)
    return Micrograph(data, float(pixel_size_um), source, path, saturated, frame_interval_s)


def read_image(
    path: str | os.PathLike[str],
    pixel_size_um: float | None = None,
    *,
    channel: int | None = None,
) -> Micrograph:
    """Read a micrograph or a stack and find its pixel size.

    Parameters
    ----------
    path : path
        TIFF (multi-page, OME-TIFF, ImageJ hyperstack), PNG, JPEG, BMP, or with the
        optional readers ``.nd2`` (``nd2``), ``.czi`` (``czifile``), ``.lif`` (``liffile``).
    pixel_size_um : float, optional
        Pixel side in the sample plane (µm); overrides the metadata.
    channel : int, optional
        Channel of a multi-channel file.

    Returns
    -------
    Micrograph

    Raises
    ------
    ImageError
        Unreadable file, unknown format, blank or saturated image, or no pixel size
        (neither in the metadata nor given).
    """
    p = Path(path)
    where = str(p)
    suffix = p.suffix.lower()
    if not p.is_file():
        raise ImageError(f"{where}: no such file")
    size: float | None = None
    source = ""
    interval = None
    try:
        if suffix in (".tif", ".tiff"):
            raw, size, source, interval = _read_tiff(p, channel)
        elif suffix in _PLAIN:
            raw = _read_plain(p)
        elif suffix in _VENDOR:
            raw, size, source = _read_vendor(p, channel)
        else:
            raise ImageError(
                f"{where}: unknown image type {suffix!r}; use TIFF, PNG, JPEG, BMP, "
                f"{', '.join(_VENDOR)}"
            )
    except ImageError:
        raise
    except (OSError, ValueError, KeyError, IndexError) as exc:
        raise ImageError(f"{where}: cannot be read as an image ({exc})") from None
    if pixel_size_um is not None:
        size, source = pixel_size_um, "--pixel-size-um"
    if size is None:
        raise ImageError(
            f"{where}: pixel size unknown (no OME/ImageJ/vendor metadata); give "
            "--pixel-size-um (µm per pixel, e.g. 0.1)"
        )
    return as_micrograph(raw, size, source=source, path=p, frame_interval_s=interval)
