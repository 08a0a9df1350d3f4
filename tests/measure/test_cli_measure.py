"""``confiner measure`` in process: pair, folder, stack, overwrite rules, and the table
feeding ``confiner identify`` unchanged."""

from __future__ import annotations

import json
import os

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("skimage")
tifffile = pytest.importorskip("tifffile")

from confiner.cli import main  # noqa: E402
from tests.measure import _scene  # noqa: E402


def _write_pair(folder, name="cells"):
    before, after = _scene.images()
    paths = []
    for role, img in (("before", before), ("after", after)):
        path = folder / f"{name}_{role}.tif"
        tifffile.imwrite(
            path, (img * 4000).astype(np.uint16), imagej=True,
            resolution=(1 / _scene.PIXEL_UM, 1 / _scene.PIXEL_UM), metadata={"unit": "um"},
        )  # fmt: skip
        paths.append(path)
    return paths


def test_pair_to_identify(tmp_path, capsys) -> None:
    before, after = _write_pair(tmp_path)
    out = tmp_path / "cells.csv"
    assert main(["measure", str(before), str(after), "--out", str(out)]) == 0
    text = out.read_text()
    assert text.splitlines()[0].startswith("cell_id,d0_um,df_um,sigma_d_um,measure_flag")
    assert "#" not in text  # plain CSV, one header line
    table = pd.read_csv(out)
    assert len(table) == len(_scene.BEFORE)
    assert set(table["measure_flag"]) == {"ok", "touching", "border", "elongated"}
    prov = json.loads((tmp_path / "cells.csv.provenance.json").read_text())
    assert prov["pixel_size_source"] == ["ImageJ metadata", "ImageJ metadata"]
    assert [i["path"] for i in prov["inputs"]] == [str(before), str(after)]
    assert all(len(i["sha256"]) == 64 for i in prov["inputs"])
    assert (tmp_path / "cells_qc" / "df_vs_d0.png").stat().st_size > 1000
    assert len(list((tmp_path / "cells_qc").glob("*_overlay.png"))) == 2
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask  # 0644 under the usual 022
    capsys.readouterr()
    # The table feeds identify as it is (the gel modulus given there): the measured
    # cells are identified, the truncated border cell is reported per row.
    res = tmp_path / "results.csv"
    assert main(["identify", str(out), "--e-gel-kpa", "5", "--out", str(res)]) == 0
    results = pd.read_csv(res, comment="#")
    status = dict(zip(results["cell_id"], results["status"], strict=True))
    border = table.loc[table["measure_flag"] == "border", "cell_id"].item()
    assert status.pop(border).startswith("invalid_input")
    assert set(status.values()) == {"ok"}
    assert (results["measure_flag"] == table["measure_flag"]).all()  # carried through
    # The oval cell, read by one diameter as a round one, says so in identify too.
    oval = results["measure_flag"] == "elongated"
    assert (
        oval.sum() == 1
        and "without the elongation's correction" in results.loc[oval, "note"].item()
    )
    assert "without the elongation's correction" in capsys.readouterr().err


def test_overwrite_rules(tmp_path, capsys) -> None:
    before, after = _write_pair(tmp_path)
    out = tmp_path / "cells.csv"
    out.write_text("precious\n")
    assert main(["measure", str(before), str(after), "--out", str(out)]) == 2
    assert "exists; use --force to replace it" in capsys.readouterr().err
    assert out.read_text() == "precious\n"
    # An input is never an output, even with --force.
    original = before.read_bytes()
    assert main(["measure", str(before), str(after), "--out", str(before), "--force"]) == 2
    assert "is also the input" in capsys.readouterr().err
    assert before.read_bytes() == original
    assert main(["measure", str(before), str(after), "--out", str(out), "--force", "--no-qc"]) == 0
    assert out.read_text().startswith("cell_id,")


def test_errors_are_one_line(tmp_path, capsys) -> None:
    import imageio.v3 as iio

    png = tmp_path / "a.png"
    iio.imwrite(png, np.zeros((32, 32), np.uint8))
    assert main(["measure", str(png), str(png)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pixel size unknown" in err
    assert main(["measure", str(png), str(png), "--pixel-size-um", "0.1"]) == 2
    assert "blank image" in capsys.readouterr().err
    assert main(["measure", str(tmp_path / "missing.tif"), str(png)]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["measure", str(png), str(png), "--pixel-size-um", "-1"]) == 2
    assert "--pixel-size-um -1.0: must be a number > 0" in capsys.readouterr().err
    assert main(["measure", str(png), str(png), str(png)]) == 2
    assert "3 inputs; give BEFORE AFTER" in capsys.readouterr().err
    assert main(["measure", str(png), str(png), "--pixel-size-um", "0.1", "--out", "x.xlsx"]) == 2
    assert "must end in .csv, .tsv" in capsys.readouterr().err


def test_no_cell_in_both_frames_exits_1(tmp_path, capsys) -> None:
    from confiner.measure import SyntheticCell, synthetic_image

    for role, x in (("before", 40), ("after", 200)):
        img = synthetic_image([SyntheticCell(x, 60, 20)], (120, 260), noise=0.02, seed=x)
        tifffile.imwrite(tmp_path / f"c_{role}.tif", (img * 1000).astype(np.uint16))
    code = main(["measure", str(tmp_path / "c_before.tif"), str(tmp_path / "c_after.tif"),
                 "--pixel-size-um", "0.1"])  # fmt: skip
    assert code == 1
    assert "no cell was measured in both frames" in capsys.readouterr().err


def test_folder_of_pairs_and_stack(tmp_path, capsys) -> None:
    folder = tmp_path / "pairs"
    folder.mkdir()
    _write_pair(folder, "dishA")
    _write_pair(folder, "dishB")
    out = tmp_path / "all.tsv"
    args = ["measure", str(folder), "--out", str(out), "--json", "--no-qc", "--e-gel-kpa", "2"]
    assert main(args) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["rows"] == 2 * len(_scene.BEFORE)
    table = pd.read_csv(out, sep="\t")
    assert (table["e_gel_kpa"] == 2.0).all()
    # With the gel-modulus column, identify needs nothing more.
    assert main(["identify", str(out), "--out", str(tmp_path / "res.tsv")]) == 0
    assert set(table["image"]) == {"dishA", "dishB"}
    assert table["cell_id"].str.startswith(("dishA-", "dishB-")).all()
    # A time-lapse stack: one row per cell and frame after the first.
    before, after = _scene.images()
    stack = tmp_path / "lapse.tif"
    tifffile.imwrite(
        stack, (np.stack([before, after, after]) * 4000).astype(np.uint16), imagej=True,
        resolution=(10.0, 10.0), metadata={"unit": "um", "axes": "TYX"},
    )  # fmt: skip
    out2 = tmp_path / "lapse.csv"
    assert main(["measure", str(stack), "--out", str(out2)]) == 0
    lapse = pd.read_csv(out2)
    assert sorted(set(lapse["frame"])) == [1, 2]
    assert len(lapse) == 2 * len(_scene.BEFORE)
    assert (tmp_path / "lapse_qc").is_dir()


def test_labels_option(tmp_path, capsys) -> None:
    from confiner.measure import SyntheticCell, synthetic_image

    cells = [SyntheticCell(50, 50, 18), SyntheticCell(150, 60, 18)]
    yy, xx = np.mgrid[:120, :220]
    files = []
    for role, shift in (("before", 0), ("after", 30)):  # a drift larger than the gate
        moved = [c.shifted(shift, 0) for c in cells]
        img = synthetic_image(moved, (120, 220), noise=0.02, seed=shift)
        tifffile.imwrite(tmp_path / f"c_{role}.tif", (img * 1000).astype(np.uint16))
        lab = np.zeros((120, 220), np.uint16)
        for value, c in zip((1, 2), moved, strict=True):
            lab[(xx - c.x) ** 2 + (yy - c.y) ** 2 < 22**2] = value
        tifffile.imwrite(tmp_path / f"l_{role}.tif", lab)
        files += [tmp_path / f"c_{role}.tif", tmp_path / f"l_{role}.tif"]
    out = tmp_path / "cells.csv"
    args = ["measure", str(files[0]), str(files[2]), "--labels", str(files[1]), str(files[3])]
    assert main([*args, "--pixel-size-um", "0.1", "--out", str(out), "--no-qc"]) == 0
    table = pd.read_csv(out)
    assert list(table["measure_flag"]) == ["ok", "ok"]
    assert table["d0_um"].to_numpy() == pytest.approx([3.6, 3.6], rel=0.01)
    prov = json.loads((tmp_path / "cells.csv.provenance.json").read_text())
    assert len(prov["inputs"]) == 4  # the label images are inputs too
    # Written onto a label image: refused.
    assert main([*args, "--pixel-size-um", "0.1", "--out", str(files[1]), "--force"]) == 2
    assert "is also the input" in capsys.readouterr().err


def test_oval_cells_measured_by_their_axes_are_corrected_in_identify(tmp_path, capsys) -> None:
    """--diameter axes: the moment ellipse's axes as d0_major_um ... instead of d0_um,
    df_um, so that identify reads each cell through its area-equivalent diameter with
    the elongation's correction (the oval cell of the scene: aspect 1.63, k > 1), and
    no cell is flagged elongated; a stack refuses it."""
    before, after = _write_pair(tmp_path)
    out, axes = tmp_path / "cells.csv", tmp_path / "axes.csv"
    assert main(["measure", str(before), str(after), "--out", str(out), "--no-qc"]) == 0
    assert main(["measure", str(before), str(after), "--out", str(axes), "--no-qc",
                 "--diameter", "axes"]) == 0  # fmt: skip
    capsys.readouterr()
    by_one, by_axes = pd.read_csv(out), pd.read_csv(axes)
    assert "d0_um" not in by_axes.columns
    columns = ["d0_major_um", "d0_minor_um", "df_major_um", "df_minor_um"]
    assert list(by_axes.columns[1:5]) == columns
    assert "elongated" not in ";".join(by_axes["measure_flag"])
    oval = (by_axes["d0_major_um"] / by_axes["d0_minor_um"] > 1.5).to_numpy()
    assert oval.sum() == 1
    res = tmp_path / "res.csv"
    assert main(["identify", str(axes), "--e-gel-kpa", "5", "--out", str(res)]) == 0
    results = pd.read_csv(res)
    assert results.loc[oval, "elongation_factor"].item() > 1.01
    assert "elongated footprint (aspect 1.6" in results.loc[oval, "note"].item()
    # The area-equivalent diameter identify derives is the measured one (the moment
    # ellipse of an elliptic outline has its area), within the diameters' 1 %.
    derived = results.set_index("cell_id")["d0_um"].rename("d0_from_axes")
    measured = by_one.set_index("cell_id").join(derived).dropna(subset=["d0_um", "d0_from_axes"])
    assert len(measured) == 6  # all but the truncated border cell
    assert np.allclose(measured["d0_from_axes"], measured["d0_um"], rtol=0.01)
    stack = tmp_path / "stack.tif"
    b, a = _scene.images()
    tifffile.imwrite(
        stack, (np.stack([b, a, a]) * 4000).astype(np.uint16), imagej=True,
        resolution=(10.0, 10.0), metadata={"unit": "um", "axes": "TYX"},
    )  # fmt: skip
    assert main(["measure", str(stack), "--diameter", "axes"]) == 2
    assert "a stack's diameter series is read as a round cell's" in capsys.readouterr().err
