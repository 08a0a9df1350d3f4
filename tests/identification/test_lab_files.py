"""Real lab files in, nothing lost, no quiet wrong number (issue 21's findings, API level).

Each test fails on the behaviour that was found: ids read as comments, input columns
overwritten, sigma scaled with the pixel size, implausible units reported as ``ok``,
extrapolation without a flag, locale-specific files unread.
"""

from __future__ import annotations

import codecs
import os
import stat
import warnings

import numpy as np
import pandas as pd
import pytest

from confiner import ExtrapolationWarning, ImplausibleInputWarning, OutputFileError
from confiner.identify import (
    fiji_measurements,
    identify_cells,
    identify_file,
    read_measurements,
    read_results,
)
from confiner.identify._read import read_table
from tests.identification._analytic import analytic_curve, lam


@pytest.fixture(scope="module")
def curve():
    return analytic_curve(per_decade=12)


def _df(ratio, d0=15.0):
    return float(d0 * lam(ratio))


def test_hash_ids_and_hash_in_text_are_data(tmp_path, curve):
    path = tmp_path / "m.csv"
    rows = [f"#{i},15,{_df(0.2):.4f},5,dish #{i} # edge" for i in range(1, 5)]
    path.write_text("cell_id,d0_um,df_um,e_gel_kpa,comment\n" + "\n".join(rows) + "\n")
    frame, report = identify_file(path, curve=curve)
    assert list(frame["cell_id"]) == ["#1", "#2", "#3", "#4"]
    assert frame["comment"][0] == "dish #1 # edge"
    assert report.counts == {"ok": 4}


def test_input_columns_named_like_outputs_are_kept(tmp_path, curve):
    path = tmp_path / "m.csv"
    path.write_text(
        "cell_id,d0_um,df_um,e_gel_kpa,status,note,lambda_d,e_cell_pa\n"
        f"a,15,{_df(0.2):.5f},5,alive,my note,1.234,999\n"
    )
    frame, report = identify_file(path, curve=curve)
    assert frame["input_status"][0] == "alive" and frame["input_note"][0] == "my note"
    assert frame["input_lambda_d"][0] == "1.234" and frame["input_e_cell_pa"][0] == "999"
    assert frame["status"][0] == "ok" and frame["e_cell_pa"][0] == pytest.approx(1000, rel=3e-3)
    assert report.renamed == {
        "lambda_d": "input_lambda_d",
        "e_cell_pa": "input_e_cell_pa",
        "status": "input_status",
        "note": "input_note",
    }


def test_output_never_replaces_the_input_or_an_existing_file(tmp_path, curve):
    src = tmp_path / "m.csv"
    src.write_text(f"d0_um,df_um,e_gel_kpa\n15,{_df(0.2)},5\n")
    before = src.read_bytes()
    with pytest.raises(OutputFileError, match="also the input"):
        identify_file(src, src, curve=curve, force=True)
    assert src.read_bytes() == before
    book = tmp_path / "lab.xlsx"
    with pd.ExcelWriter(book) as writer:
        pd.read_csv(src).to_excel(writer, sheet_name="cells", index=False)
        pd.DataFrame({"x": [1]}).to_excel(writer, sheet_name="notes", index=False)
    with pytest.raises(OutputFileError, match="also the input"):
        identify_file(book, book, curve=curve, force=True)
    assert set(pd.read_excel(book, sheet_name=None)) == {"cells", "notes"}
    out = tmp_path / "r.csv"
    out.write_text("precious\n")
    with pytest.raises(OutputFileError, match="exists; use --force"):
        identify_file(src, out, curve=curve)
    assert out.read_text() == "precious\n"
    identify_file(src, out, curve=curve, force=True)
    assert read_results(out)[0]["status"][0] == "ok"


def test_all_rows_invalid_writes_nothing(tmp_path, curve):
    src = tmp_path / "m.csv"
    src.write_text("d0_um,df_um,e_gel_kpa\n15,abc,5\n-1,18,5\n")
    out = tmp_path / "r.csv"
    out.write_text("earlier good results\n")
    _, report = identify_file(src, out, curve=curve, force=True)
    assert report.output is None and report.n_computed == 0
    assert out.read_text() == "earlier good results\n"


@pytest.mark.parametrize(
    ("d0", "df_factor", "e_gel", "needle"),
    [
        (15.0, 1.0, 5000.0, "typed in Pa?"),
        (0.015, 1.0, 5.0, "in mm?"),
        (1.5e-5, 1.0, 5.0, "in m?"),
        (150.0, 1.0, 5.0, "in pixels?"),
    ],
)
def test_implausible_units_are_never_plain_ok(curve, d0, df_factor, e_gel, needle):
    with pytest.warns(ImplausibleInputWarning):
        ident = identify_cells([d0], [d0 * lam(0.2) * df_factor], [e_gel], curve=curve)
    assert ident.status[0] == "implausible" and needle in ident.note[0]
    assert np.isfinite(ident.e_cell_pa[0])  # still computed: the user decides


def test_percent_typed_for_a_fraction_is_flagged(curve):
    with pytest.warns(ImplausibleInputWarning):
        ident = identify_cells([15.0], [_df(0.2)], [5.0], sigma_e_gel_rel=10.0, curve=curve)
    assert ident.status[0] == "implausible" and "percentage" in ident.note[0]


def test_extrapolation_is_flagged_warned_and_bounded(curve):
    lam_soft = curve.lambda_d[np.isfinite(curve.lambda_d)].max()
    just_beyond = float(lam(0.0085))  # a little softer than the table's end (0.01)
    far_beyond = lam_soft + 0.3  # linear extrapolation: 1.35 decades beyond the table
    assert just_beyond > lam_soft
    with pytest.warns(ExtrapolationWarning):
        ident = identify_cells(
            [15.0, 15.0],
            [15 * just_beyond, 15 * far_beyond],
            [5.0, 5.0],
            curve=curve,
            extrapolate=True,
        )
    assert ident.status[0] == "extrapolated" and "extrapolated" in ident.note[0]
    assert ident.e_cell_pa[0] == pytest.approx(0.0085 * 5e3, rel=0.05)
    assert ident.status[1] == "out_of_range" and np.isnan(ident.e_cell_pa[1])
    assert "not extrapolated" in ident.note[1]


def test_pixel_size_scales_diameters_not_sigma(tmp_path, curve):
    px = 0.25
    src = tmp_path / "m.csv"
    src.write_text(f"d0_um,df_um,e_gel_kpa,sigma_d_um\n{15 / px},{_df(0.2) / px},5,0.3\n")
    frame, _ = identify_file(src, curve=curve, pixel_size_um=px)
    ref = identify_cells([15.0], [_df(0.2)], [5.0], sigma_d_um=0.3, curve=curve)
    assert frame["d0_px"][0] == str(15 / px) and frame["d0_um"][0] == pytest.approx(15.0)
    assert frame["df_um"][0] == pytest.approx(_df(0.2))
    assert frame["e_cell_low_pa"][0] == pytest.approx(ref.e_cell_low_pa[0], rel=1e-12)
    assert frame["e_cell_high_pa"][0] == pytest.approx(ref.e_cell_high_pa[0], rel=1e-12)


def test_gel_modulus_for_the_whole_file(tmp_path, curve):
    src = tmp_path / "m.csv"
    src.write_text(f"d0_um,df_um\n15,{_df(0.2)}\n15,{_df(0.1)}\n")
    frame, _ = identify_file(src, curve=curve, e_gel_kpa=5.0)
    np.testing.assert_allclose(frame["e_cell_pa"], [1000.0, 500.0], rtol=3e-3)
    src.write_text(f"d0_um,df_um,e_gel_kpa\n15,{_df(0.2)},5\n")
    with pytest.raises(ValueError, match="already has a e_gel_kpa column"):
        identify_file(src, curve=curve, e_gel_kpa=5.0)


def _fiji_export(drift=(0.0, 0.0), labels=True):
    """A Fiji Results export: blank-headed row numbers, one row per object per slice."""
    cells = [(20.0, 30.0, 15.0, 0.2), (60.0, 35.0, 14.0, 0.5), (40.0, 80.0, 16.0, 0.1)]
    rows, n = [], 1
    for slice_, scale in ((1, None), (2, "f")):
        order = [2, 0, 1] if slice_ == 2 else [0, 1, 2]  # Fiji lists objects in any order
        for k in order:
            x, y, d0, ratio = cells[k]
            d = d0 if scale is None else d0 * float(lam(ratio))
            dx, dy = drift if slice_ == 2 else (0.0, 0.0)
            # Fiji: image:roi:slice for a named ROI in a stack, image:slice-y-x unnamed.
            label = (
                f"stack.tif:cell{k + 1}:{slice_}" if labels else f"stack.tif:000{slice_}-{n:04d}"
            )
            rows.append(
                f"{n},{label},{np.pi * d * d / 4:.4f},{x + dx:.3f},{y + dy:.3f},{d:.4f},"
                f"{0.97 * d:.4f},{slice_}"
            )
            n += 1
    return " ,Label,Area,X,Y,Feret,MinFeret,Slice\n" + "\n".join(rows) + "\n", cells


@pytest.mark.parametrize("labels", [True, False])
def test_fiji_results_export_is_paired(tmp_path, curve, labels):
    text, cells = _fiji_export(drift=(4.0, -3.0), labels=labels)
    src = tmp_path / "Results.csv"
    src.write_text(text)
    frame, report = identify_file(src, curve=curve, e_gel_kpa=5.0)
    assert report.counts == {"ok": 3}
    by_d0 = frame.set_index(frame["d0_um"].round(3))
    for _, _, d0, ratio in cells:
        assert by_d0.loc[round(d0, 3), "e_cell_pa"] == pytest.approx(ratio * 5e3, rel=3e-3)
    assert frame["pairing"].str.startswith("label" if labels else "centroid").all()
    assert "Area_before" in frame.columns and "Area_after" in frame.columns
    if labels:
        assert sorted(frame["cell_id"]) == ["cell1", "cell2", "cell3"]


def test_fiji_unpaired_object_is_reported(tmp_path, curve):
    text, _ = _fiji_export(labels=False)
    lines = text.splitlines()
    src = tmp_path / "Results.csv"
    src.write_text("\n".join(lines[:-1]) + "\n")  # one cell lost in the after frame
    frame, report = identify_file(src, curve=curve, e_gel_kpa=5.0)
    assert report.counts == {"ok": 2, "invalid_input": 1}
    assert frame["pairing"].str.startswith("unpaired").sum() == 1


def test_fiji_without_slices_says_what_to_tick():
    frame = pd.DataFrame({"Label": ["a"], "Feret": ["15"]})
    with pytest.raises(ValueError, match="Stack position"):
        fiji_measurements(frame)


@pytest.mark.parametrize(
    ("encoding", "sep", "decimal"),
    [
        ("utf-8-sig", ",", "."),  # Excel "CSV UTF-8"
        ("cp1252", ";", ","),  # Excel "CSV" on a German or French computer
        ("utf-16", "\t", ","),  # Excel "Unicode text"
        ("utf-8", "\t", "."),
    ],
)
def test_lab_files_in_any_locale(tmp_path, curve, encoding, sep, decimal):
    df = f"{_df(0.2):.4f}".replace(".", decimal)
    text = sep.join(["Zelle", "D0 (µm)", "Df (µm)", "e_gel_kpa"]) + "\n"
    text += sep.join(["A1", "15" + (decimal + "0"), df, "5"]) + "\n"
    path = tmp_path / ("m.csv" if sep != "\t" else "m.txt")
    path.write_bytes(text.encode(encoding))
    frame, report = identify_file(
        path, curve=curve, column_map={"Zelle": "cell_id", "D0 (µm)": "d0_um", "Df (µm)": "df_um"}
    )
    assert report.counts == {"ok": 1}, frame["status"].tolist()
    assert frame["e_cell_pa"][0] == pytest.approx(1000.0, rel=3e-3)


def test_excel_sheet_choice_and_errors(tmp_path, curve):
    book = tmp_path / "lab.xlsx"
    with pd.ExcelWriter(book) as writer:
        pd.DataFrame({"x": [1]}).to_excel(writer, sheet_name="notes", index=False)
        pd.DataFrame({"d0_um": [15.0], "df_um": [_df(0.2)], "e_gel_kpa": [5.0]}).to_excel(
            writer, sheet_name="cells", index=False
        )
    frame, _ = identify_file(book, curve=curve, sheet="cells")
    assert frame["status"][0] == "ok"
    with pytest.raises(ValueError, match="no sheet 'cels'; the sheets are 'notes', 'cells'"):
        read_measurements(book, sheet="cels")
    csv = tmp_path / "m.csv"
    csv.write_text("d0_um,df_um,e_gel_kpa\n15,18,5\n")
    with pytest.raises(ValueError, match="--sheet applies to Excel files only"):
        read_measurements(csv, sheet="cells")


def test_binary_and_misnamed_files_are_clear_errors(tmp_path):
    binary = tmp_path / "m.csv"
    binary.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(ValueError, match="binary"):
        read_table(binary)
    book = tmp_path / "book.csv"
    pd.DataFrame({"a": [1]}).to_excel(tmp_path / "x.xlsx", index=False)
    book.write_bytes((tmp_path / "x.xlsx").read_bytes())
    with pytest.raises(ValueError, match=r"rename it to \.xlsx"):
        read_table(book)
    (tmp_path / "old.xls").write_bytes(b"\xd0\xcf\x11\xe0")
    with pytest.raises(ValueError, match=r"\.xls"):
        read_table(tmp_path / "old.xls")


def test_results_open_without_options_and_are_group_readable(tmp_path, curve):
    src = tmp_path / "m.csv"
    src.write_text(f"cell_id,d0_um,df_um,e_gel_kpa\n007,15,{_df(0.2)},5\n")
    out = tmp_path / "r.csv"
    old = os.umask(0o022)
    try:
        identify_file(src, out, curve=curve)
    finally:
        os.umask(old)
    assert out.read_text().splitlines()[0].startswith("cell_id,d0_um")
    assert pd.read_csv(out).shape == (1, 10)
    for path in (out, tmp_path / "r.csv.provenance.json"):
        assert stat.S_IMODE(path.stat().st_mode) == 0o644
    frame, provenance = read_results(out)
    assert frame["cell_id"][0] == "007" and provenance["counts"] == {"ok": 1}


@pytest.mark.parametrize("name", ["r.json", "r.xls", "r"])
def test_the_file_type_follows_the_name(tmp_path, curve, name):
    src = tmp_path / "m.csv"
    src.write_text("d0_um,df_um,e_gel_kpa\n15,18,5\n")
    with pytest.raises(OutputFileError, match="must end in"):
        identify_file(src, tmp_path / name, curve=curve)
    assert not (tmp_path / name).exists()


def test_old_results_with_comment_header_still_read(tmp_path):
    old = tmp_path / "old.csv"
    old.write_text(
        '# generator: "confiner 0.3.0 identify"\n# confidence: 0.95\n'
        "cell_id,e_cell_pa,status\n1,1000,ok\n"
    )
    frame, provenance = read_results(old)
    assert provenance == {"generator": "confiner 0.3.0 identify", "confidence": 0.95}
    assert frame["e_cell_pa"][0] == 1000.0


def test_wide_interval_note_names_the_cause(curve):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ImplausibleInputWarning)
        big_sigma = identify_cells([15.0], [_df(0.05)], [5.0], sigma_d_um=2.5, curve=curve)
        flat = identify_cells([15.0], [_df(80.0)], [5.0], sigma_d_um=0.3, curve=curve)
    assert "wide_interval" in big_sigma.note[0]
    assert "diameter uncertainty (sigma_d/D0 = 16.7%)" in big_sigma.note[0]
    assert "flat" not in big_sigma.note[0]  # lambda_d = 1.5: the curve is steep, sigma is large
    assert "flat at lambda_d near 1" in flat.note[0]


def test_bad_method_options_are_errors(curve):
    with pytest.raises(ValueError, match=r"for 95 % give 0.95"):
        identify_cells([15.0], [18.0], [5.0], curve=curve, confidence=95)
    with pytest.raises(ValueError, match="n_samples"):
        identify_cells([15.0], [18.0], [5.0], curve=curve, method="monte_carlo", n_samples=-5)


def test_text_encodings_with_bom_are_decoded(tmp_path):
    path = tmp_path / "m.csv"
    path.write_bytes(codecs.BOM_UTF8 + b"cell_id,d0_um\n1,15\n")
    assert list(read_table(path).columns) == ["cell_id", "d0_um"]
