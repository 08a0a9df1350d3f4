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
    # Between the aspects: the quadratic through the three; beyond the ratios: held.
    assert TABLE.factor(1.75, 0.0) == pytest.approx(1.0 + _lagrange(1.75, 0.0), rel=1e-14)
    assert TABLE.factor(1.5, 3.0) == pytest.approx(1.02) and TABLE.factor(1.5, -3.0) == 1.01


def _lagrange(a: float, x: float) -> float:
    col = [np.interp(x, TABLE.log10_ratios, row) for row in TABLE.k]
    nodes = TABLE.aspects
    total = 0.0
    for i in range(3):
        basis = np.prod([(a - nodes[j]) / (nodes[i] - nodes[j]) for j in range(3) if j != i])
        total += basis * col[i]
    return total - 1.0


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


def test_the_shipped_table_is_one_for_round_cells_and_above_one_when_elongated():
    from confiner.identify._elongated import elongation_table

    table = elongation_table()
    assert table.aspects[0] == 1.0 and table.aspects[-1] == 2.0
    np.testing.assert_allclose(table.k[0], 1.0)
    assert np.all(table.k[-1] > 1.0)
    assert table.source["study"] == "studies/hex3d_elongated.py"
