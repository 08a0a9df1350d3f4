"""Reading images: pixel size from ImageJ/OME metadata, plain formats, bad inputs."""

from __future__ import annotations

import sys

import numpy as np
import pytest

pytest.importorskip("skimage")
tifffile = pytest.importorskip("tifffile")

from confiner.measure import (  # noqa: E402
    ImageError,
    SyntheticCell,
    as_micrograph,
    measure_pair,
    measure_stack,
    read_image,
    synthetic_image,
)


def _img(shape=(96, 128)) -> np.ndarray:
    return (synthetic_image([SyntheticCell(50, 48, 18)], shape, noise=0.02) * 1000).astype(
        np.uint16
    )


def test_imagej_pixel_size(tmp_path) -> None:
    path = tmp_path / "ij.tif"
    tifffile.imwrite(
        path, _img(), imagej=True, resolution=(1 / 0.16, 1 / 0.16), metadata={"unit": "um"}
    )
    mg = read_image(path)
    assert mg.pixel_size_um == pytest.approx(0.16, rel=1e-6)
    assert mg.pixel_size_source == "ImageJ metadata"
    assert mg.frames.shape == (1, 96, 128)
    # The option overrides the metadata and says so.
    assert read_image(path, 0.2).pixel_size_source == "--pixel-size-um"


def test_imagej_stack_and_frame_interval(tmp_path) -> None:
    path = tmp_path / "stack.tif"
    stack = np.stack([_img(), _img()])
    tifffile.imwrite(
        path, stack, imagej=True, resolution=(10.0, 10.0),
        metadata={"unit": "micron", "axes": "TYX", "finterval": 15.0},
    )  # fmt: skip
    mg = read_image(path)
    assert mg.frames.shape == (2, 96, 128)
    assert mg.pixel_size_um == pytest.approx(0.1)
    assert mg.frame_interval_s == 15.0


def test_ome_pixel_size_in_nm(tmp_path) -> None:
    path = tmp_path / "cells.ome.tif"
    meta = {"PhysicalSizeX": 125.0, "PhysicalSizeXUnit": "nm", "PhysicalSizeY": 125.0,
            "PhysicalSizeYUnit": "nm"}  # fmt: skip
    tifffile.imwrite(path, _img(), ome=True, metadata=meta)
    mg = read_image(path)
    assert mg.pixel_size_um == pytest.approx(0.125)
    assert mg.pixel_size_source == "OME metadata"
    assert mg.name == "cells"


def test_non_square_ome_pixels_rejected(tmp_path) -> None:
    path = tmp_path / "aniso.ome.tif"
    tifffile.imwrite(path, _img(), ome=True, metadata={"PhysicalSizeX": 0.1, "PhysicalSizeY": 0.2})
    with pytest.raises(ImageError, match="not square"):
        read_image(path)


@pytest.mark.parametrize("suffix", [".png", ".jpg"])
def test_plain_formats_need_a_pixel_size(tmp_path, suffix) -> None:
    import imageio.v3 as iio

    path = tmp_path / f"cells{suffix}"
    iio.imwrite(path, (_img() // 8).astype(np.uint8))
    with pytest.raises(ImageError, match=r"pixel size unknown .* give --pixel-size-um"):
        read_image(path)
    assert read_image(path, 0.1).frames.shape == (1, 96, 128)


def test_rgb_png_becomes_grey(tmp_path) -> None:
    import imageio.v3 as iio

    grey = (_img() // 8).astype(np.uint8)
    path = tmp_path / "rgb.png"
    iio.imwrite(path, np.stack([grey] * 3, axis=-1))
    assert np.array_equal(read_image(path, 0.1).frames[0], grey.astype(float))


def test_empty_image(tmp_path) -> None:
    with pytest.raises(ImageError, match="blank image"):
        as_micrograph(np.zeros((64, 64), np.uint8), 0.1)
    with pytest.raises(ImageError, match="empty"):
        as_micrograph(np.zeros((0, 0)), 0.1)


def test_saturated_image() -> None:
    img = _img()
    img[:, :80] = np.iinfo(np.uint16).max
    with pytest.raises(ImageError, match=r"62 % of pixels are saturated .* lower the exposure"):
        as_micrograph(img, 0.1)


def test_saturated_cell_flagged() -> None:
    img = synthetic_image([SyntheticCell(50, 48, 18)], (96, 128), cell_level=1.2) * 220
    img = np.clip(img, 0, 255).astype(np.uint8)  # the cell's plateau clips at 255
    mg = as_micrograph(img, 0.1)
    res = measure_pair(mg, mg)
    assert res.rows[0]["measure_flag"] == "saturated"


def test_mismatched_frame_sizes() -> None:
    a = as_micrograph(_img((96, 128)), 0.1)
    b = as_micrograph(_img((100, 128)), 0.1)
    with pytest.raises(ImageError, match=r"frame sizes differ: .*\(96, 128\).*\(100, 128\)"):
        measure_pair(a, b)


def test_stack_with_one_frame(tmp_path) -> None:
    path = tmp_path / "one.tif"
    tifffile.imwrite(
        path, _img()[None], imagej=True, resolution=(10.0, 10.0), metadata={"unit": "um"}
    )
    with pytest.raises(ImageError, match="1 frame; a time-lapse needs >= 2 frames"):
        measure_stack(read_image(path))


def test_unknown_suffix_and_missing_file(tmp_path) -> None:
    with pytest.raises(ImageError, match="no such file"):
        read_image(tmp_path / "nothing.tif")
    path = tmp_path / "cells.xyz"
    path.write_bytes(b"123")
    with pytest.raises(ImageError, match=r"unknown image type '\.xyz'"):
        read_image(path)


@pytest.mark.parametrize(
    ("suffix", "module"), [(".nd2", "nd2"), (".czi", "czifile"), (".lif", "liffile")]
)
def test_vendor_reader_missing_names_the_extra(tmp_path, monkeypatch, suffix, module) -> None:
    monkeypatch.setitem(sys.modules, module, None)  # import fails as if not installed
    path = tmp_path / f"cells{suffix}"
    path.write_bytes(b"not really")
    with pytest.raises(ImageError, match=rf"needs the optional package '{module}'.*vendor-images"):
        read_image(path)


def test_importing_measure_needs_no_optional_package() -> None:
    # `confiner measure --help` and `import confiner.measure` work without the extra:
    # scikit-image, tifffile and imageio are imported where they are used.
    import subprocess

    code = (
        "import sys, confiner.measure, confiner.cli; "
        "print(sorted(m for m in ('skimage', 'tifffile', 'imageio') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_nd2_glue_with_a_stand_in_reader(tmp_path, monkeypatch) -> None:
    # The nd2 package's interface (ND2File: sizes, asarray, voxel_size in µm), stood in
    # for here because no .nd2 sample ships with it: axes, frames and pixel size pass.
    import types
    from collections import namedtuple

    stack = np.stack([_img(), _img()])

    class ND2File:
        def __init__(self, path) -> None:
            self.sizes = {"T": 2, "Y": 96, "X": 128}

        def __enter__(self):
            return self

        def __exit__(self, *exc) -> None:
            return None

        def asarray(self):
            return stack

        def voxel_size(self):
            return namedtuple("VoxelSize", "x y z")(0.325, 0.325, 1.0)

    monkeypatch.setitem(sys.modules, "nd2", types.SimpleNamespace(ND2File=ND2File))
    path = tmp_path / "lapse.nd2"
    path.write_bytes(b"stand-in")
    mg = read_image(path)
    assert mg.frames.shape == (2, 96, 128)
    assert mg.pixel_size_um == 0.325 and mg.pixel_size_source == "nd2 metadata"
    assert mg.name == "lapse"
