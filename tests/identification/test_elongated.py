"""Elongated cells: the outline's axes read on the round curve through the area-equivalent
diameter and the measured widening factor k(aspect, ratio)."""

from __future__ import annotations

import numpy as np
import pytest

from confiner import UsageError
from confiner.curves import CurveInterpolant, default_curve
from confiner.identify._elongated import (
    ElongationTable,
    area_equivalent,
    has_axes,
    round_equivalent_widening,
)

TABLE = ElongationTable(
    np.array([1.0, 1.5, 2.0]),
    np.log10([0.5, 1.0, 10.0]),
    np.array([[1.0, 1.0, 1.0], [1.01, 1.005, 1.02], [1.08, 1.055, 1.1]]),
    {"study": "synthetic"},
)


def test_the_factor_reproduces_its_nodes_and_is_one_for_a_round_cell():
    a, x = np.meshgrid(TABLE.aspects, TABLE.log10_ratios, indexing="ij")
    np.testing.assert_allclose(TABLE.factor(a, x), TABLE.k, rtol=0, atol=1e-14)
    assert np.all(TABLE.factor(np.ones(5), np.linspace(-2, 2, 5)) == 1.0)
    # Between the aspects: linear in (ln aspect)^2; beyond the ratios: held.
    s = np.log([1.5, 1.75, 2.0]) ** 2
    between = 1.02 + (1.1 - 1.02) * (s[1] - s[0]) / (s[2] - s[0])  # at E_cell/E_gel = 10
    assert TABLE.factor(1.75, 1.0) == pytest.approx(between, rel=1e-14)
    assert TABLE.factor(1.5, 3.0) == pytest.approx(1.02) and TABLE.factor(1.5, -3.0) == 1.01


def test_the_shipped_factor_is_even_in_the_aspect_monotone_and_never_below_one():
    """k(a) = k(1/a) (the outline turned by 90 degrees): zero slope at the round cell,
    k - 1 ~ (ln a)^2; and between its measured aspects it stays within their values,
    so never below 1 (the quadratic in the aspect it replaced dipped to 0.9985 at
    aspect 1.19 for soft cells)."""
    from confiner.identify._elongated import elongation_table

    table = elongation_table()
    aspects = np.linspace(1.0, 2.0, 201)
    for x in np.linspace(table.log10_ratios[0] - 0.5, table.log10_ratios[-1] + 0.5, 13):
        k = table.factor(aspects, np.full_like(aspects, x))
        assert np.all(k >= 1.0) and np.all(np.diff(k) >= 0.0)
        small = table.factor(np.array([1.001, 1.002]), np.full(2, x)) - 1.0
        assert small[1] == pytest.approx(4.0 * small[0], rel=1e-2)  # quadratic start


def test_area_equivalent_diameter_and_aspect():
    d, aspect = area_equivalent([18.0, 10.0], [12.5, 10.0])
    np.testing.assert_allclose(d, [15.0, 10.0])
    np.testing.assert_allclose(aspect, [1.44, 1.0])
    d, aspect = area_equivalent([12.5], [18.0])  # axes swapped: the same aspect
    assert aspect[0] == pytest.approx(1.44)


def test_the_correction_is_a_fixed_point_on_the_round_curve():
    curve = CurveInterpolant(default_curve())
    inverse = lambda lam: curve.log10_ratio(lam, warn=False)[0]  # noqa: E731
    ratio = 1.0
    lam_round = float(curve.lambda_d(ratio))
    k = float(TABLE.factor(1.5, np.log10(ratio)))
    lam_area = 1.0 + k * (lam_round - 1.0)  # what an elongated cell of that ratio shows
    out, k_used = round_equivalent_widening([lam_area], [1.5], inverse, TABLE)
    assert k_used[0] == pytest.approx(k, rel=1e-6)
    assert out[0] == pytest.approx(lam_round, rel=1e-7)
    assert 10 ** inverse(out)[0] == pytest.approx(ratio, rel=1e-5)
    # Beyond the measured aspects: no number.
    out, k_used = round_equivalent_widening([lam_area], [2.5], inverse, TABLE)
    assert np.isnan(out[0]) and np.isnan(k_used[0])


def test_some_axes_alone_are_an_error():
    assert not has_axes(["d0_um", "df_um"])
    assert has_axes(["d0_major_um", "d0_minor_um", "df_major_um", "df_minor_um"])
    with pytest.raises(UsageError, match="needs all four"):
        has_axes(["d0_major_um", "d0_minor_um", "df_major_um"])


def _elongated_table(tmp_path, rows):
    import pandas as pd

    path = tmp_path / "elongated.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return path


def test_a_table_of_axes_is_identified_through_the_correction(tmp_path, monkeypatch, capsys):
    import json

    import pandas as pd

    from confiner.cli import main
    from confiner.identify import _elongated

    monkeypatch.setattr(_elongated, "elongation_table", lambda: TABLE)
    curve = CurveInterpolant(default_curve())
    lam_round = float(curve.lambda_d(1.0))  # E_cell = E_gel = 5 kPa
    k = float(TABLE.factor(1.5, 0.0))
    lam_area = 1.0 + k * (lam_round - 1.0)
    # Axes of a 15 um (area-equivalent) cell of aspect 1.5, widening by lam_area in area.
    major, minor = 15.0 * np.sqrt(1.5), 15.0 / np.sqrt(1.5)
    rows = {
        "cell_id": ["oval", "round", "long"],
        "d0_major_um": [major, 15.0, 15.0 * np.sqrt(2.5)],
        "d0_minor_um": [minor, 15.0, 15.0 / np.sqrt(2.5)],
        "df_major_um": [major * lam_area, 15.0 * lam_round, 15.0 * np.sqrt(2.5) * 1.1],
        "df_minor_um": [minor * lam_area, 15.0 * lam_round, 15.0 / np.sqrt(2.5) * 1.1],
        "e_gel_kpa": [5.0, 5.0, 5.0],
        "dish": ["A", "A", "B"],
    }
    table, out = _elongated_table(tmp_path, rows), tmp_path / "res.csv"
    assert main(["identify", str(table), "--out", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["counts"] == {"ok": 2, "out_of_range": 1}
    res = pd.read_csv(out)
    # The user's columns are all kept; the area-equivalent diameters are added.
    for name, values in rows.items():
        if name in ("cell_id", "dish"):
            assert res[name].tolist() == values
        else:
            assert res[name].tolist() == pytest.approx(values, rel=1e-12)
    np.testing.assert_allclose(res["d0_um"], [15.0, 15.0, 15.0])
    # The results file writes 6 significant digits.
    np.testing.assert_allclose(res["lambda_d"][:2], [lam_area, lam_round], rtol=1e-5)
    np.testing.assert_allclose(res["elongation_factor"][:2], [k, 1.0], rtol=1e-5)
    # Both the oval and the round cell are E_gel stiff: the correction undoes the oval's
    # extra widening.
    np.testing.assert_allclose(res["e_cell_pa"][:2], [5000.0, 5000.0], rtol=1e-4)
    assert "elongated footprint (aspect 1.5)" in res["note"][0]
    assert res["status"][2] == "out_of_range" and "aspect 2.5 beyond 2" in res["note"][2]
    # Three of the four axes: an error naming the missing one, nothing written.
    del rows["df_minor_um"]
    bad = _elongated_table(tmp_path, rows)
    assert main(["identify", str(bad)]) == 2
    assert "not df_minor_um" in capsys.readouterr().err


def test_elongated_cells_need_the_round_axisymmetric_curve(tmp_path, capsys):
    from confiner.cli import main

    rows = {
        "d0_major_um": [18.0],
        "d0_minor_um": [12.5],
        "df_major_um": [20.0],
        "df_minor_um": [14.0],
        "e_gel_kpa": [5.0],
    }
    table = _elongated_table(tmp_path, rows)
    assert main(["identify", str(table), "--set", "model.kinematics=plane_strain"]) == 2
    assert "round attached cell's axisymmetric master curve" in capsys.readouterr().err


@pytest.mark.parametrize(
    "args",
    [["--parameter", "cortex_tension"], ["--curve", "CORTEX"]],
)
def test_elongated_cells_are_refused_on_a_curve_their_correction_is_not_for(tmp_path, capsys, args):
    """The cortex-shell cell's curve: the homogeneous cell's k would be read at its
    tension as if it were E_cell/E_gel (it gave k = 1.0004 and status ok before)."""
    from importlib import resources

    from confiner.cli import main

    rows = {
        "d0_major_um": [14.0],
        "d0_minor_um": [10.0],
        "df_major_um": [14.6],
        "df_minor_um": [11.2],
        "e_gel_kpa": [1.0],
    }
    table = _elongated_table(tmp_path, rows)
    out = tmp_path / "out.csv"
    if args[-1] == "CORTEX":  # the shipped cortex curve passed as a file
        name = "axisymmetric-bonded-hemisphere-d0.5-cortex_shell-solid-cortex_tension.tsv"
        curve = tmp_path / name
        curve.write_text(resources.files("confiner.data.curves").joinpath(name).read_text())
        args = ["--curve", str(curve)]
    assert main(["identify", str(table), "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert "measured for the homogeneous neo-Hookean cell" in err
    assert "cortex_shell" in err and "Traceback" not in err
    assert not out.exists()


def test_the_shipped_table_is_one_for_round_cells_and_above_one_when_elongated():
    from confiner.identify._elongated import elongation_table

    table = elongation_table()
    assert table.aspects[0] == 1.0 and table.aspects[-1] == 2.0
    np.testing.assert_allclose(table.k[0], 1.0)
    assert np.all(table.k[-1] > 1.0)
    assert table.source["study"] == "studies/hex3d_elongated.py"


def _oval_rows():
    return {
        "cell_id": ["oval", "long"],
        "d0_major_um": [18.0, 24.0],
        "d0_minor_um": [12.5, 9.0],
        "df_major_um": [19.4, 25.0],
        "df_minor_um": [14.3, 10.5],
        "e_gel_kpa": [5.0, 5.0],
        "dish": ["A", "B"],
    }


def test_a_fiji_export_of_fitted_ellipses_is_read_as_elongated_cells(tmp_path):
    """--fiji-diameter ellipse: Major and Minor are the outline's axes, read with the
    elongation's correction exactly as the axis table is (before, sqrt(Major x Minor)
    was read as a round cell's diameter, uncorrected, and an aspect 2.7 cell was ok)."""
    from confiner.identify import identify_file

    rows = _oval_rows()
    lines = [" ,Label,X,Y,Major,Minor,Slice"]
    for s, (maj, mnr) in enumerate(
        (("d0_major_um", "d0_minor_um"), ("df_major_um", "df_minor_um"))
    ):
        for n, cell in enumerate(rows["cell_id"]):
            lines.append(
                f"{len(lines)},img.tif:{cell}:{s + 1},{40.0 * n:.1f},10.0,"
                f"{rows[maj][n]},{rows[mnr][n]},{s + 1}"
            )
    fiji = tmp_path / "Results.csv"
    fiji.write_text("\n".join(lines) + "\n")
    frame, report = identify_file(fiji, e_gel_kpa=5.0, fiji={"diameter": "ellipse"})
    table = _elongated_table(tmp_path, rows)
    expected, _ = identify_file(table)
    assert report.counts == {"ok": 1, "out_of_range": 1}
    got = frame.set_index("cell_id")
    want = expected.set_index("cell_id")
    assert got.loc["oval", "elongation_factor"] == pytest.approx(
        want.loc["oval", "elongation_factor"], rel=1e-12
    )
    assert got.loc["oval", "elongation_factor"] > 1.0
    assert got.loc["oval", "e_cell_pa"] == pytest.approx(want.loc["oval", "e_cell_pa"], rel=1e-12)
    assert got.loc["long", "status"] == "out_of_range"
    assert "Major_before" in frame.columns and "Minor_after" in frame.columns


def test_diameters_and_axes_together_are_refused(tmp_path, capsys):
    """A table with d0_um, df_um and the four axes: which to read is not guessed (the
    axes were silently ignored before)."""
    from confiner.cli import main

    rows = _oval_rows() | {"d0_um": [15.0, 14.7], "df_um": [16.6, 16.2]}
    out = tmp_path / "out.csv"
    assert main(["identify", str(_elongated_table(tmp_path, rows)), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "both d0_um and df_um and an elongated cell's outline axes" in err
    assert not out.exists()
    # One diameter column beside the axes: the same refusal, not "df_um missing".
    del rows["df_um"]
    assert main(["identify", str(_elongated_table(tmp_path, rows))]) == 2
    err = capsys.readouterr().err
    assert "both d0_um and an elongated" in err and "missing" not in err
    # Three axes and a diameter: the missing axis is named.
    rows = _oval_rows() | {"df_um": [16.6, 16.2]}
    del rows["df_minor_um"]
    assert main(["identify", str(_elongated_table(tmp_path, rows))]) == 2
    assert "but not df_minor_um" in capsys.readouterr().err


def test_axes_in_pixels_are_scaled_and_kept(tmp_path):
    from confiner.identify import identify_file

    rows = _oval_rows()
    microns, _ = identify_file(_elongated_table(tmp_path, rows))
    pixels = {k: (np.asarray(v) * 2.0 if k.endswith("_um") else v) for k, v in rows.items()}
    path = tmp_path / "px.csv"
    import pandas as pd

    pd.DataFrame(pixels).to_csv(path, index=False)
    frame, _ = identify_file(path, pixel_size_um=0.5)
    assert frame["d0_major_px"].astype(float).tolist() == pytest.approx(pixels["d0_major_um"])
    assert frame["d0_major_um"].tolist() == pytest.approx(rows["d0_major_um"], rel=1e-12)
    assert frame["e_cell_pa"].iloc[0] == pytest.approx(microns["e_cell_pa"].iloc[0], rel=1e-12)


def test_json_without_an_output_file_carries_the_rows(tmp_path, capsys):
    import json

    from confiner.cli import main

    assert main(["identify", str(_elongated_table(tmp_path, _oval_rows())), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [r["cell_id"] for r in out["results"]] == ["oval", "long"]
    assert out["results"][0]["status"] == "ok" and out["results"][0]["elongation_factor"] > 1.0
