"""Identification of flatter cells: the measured height h0 as a master surface's second
input (h0/D0 = h0_um / d0_um), the foot of a bonded flat cap ("no visible widening"),
the CLI's h0_um column and --h0-um option, and what happens to an h0_um column that
a table does not use."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from confiner import ExtrapolationWarning
from confiner.cli import main
from confiner.curves import MasterSurface
from confiner.data import curves as shipped_curves
from confiner.identify import identify_cells, identify_file, identify_on_surface

RATIOS = [10.0, 3.0, 1.0, 0.3, 0.1]
HEIGHTS = [0.2, 0.3, 0.5]
GRID = [  # lambda_d(ratio, h0/D0): the flat caps do not widen when stiff (the foot)
    [1.0, 1.0, 1.004],
    [1.0, 1.0 + 3e-7, 1.02],
    [1.0, 1.01, 1.09],
    [1.06, 1.12, 1.25],
    [1.2, 1.3, 1.45],
]


@pytest.fixture(scope="module")
def surface() -> MasterSurface:
    return MasterSurface.from_grid(
        "geometry.cell_height", RATIOS, HEIGHTS, GRID, metadata={"table_id": "caps"}
    )


def test_the_height_picks_the_column_and_the_foot_gives_no_number(surface):
    # d0 15 um; h0 3 um (0.2), 4.5 um (0.3), 7.5 um (0.5); E_gel 2 kPa.
    d0 = np.full(5, 15.0)
    df = 15.0 * np.array([1.06, 1.01, 1.09, 1.0, 1.0])
    h0 = np.array([3.0, 4.5, 7.5, 3.0, 7.5])
    ident = identify_on_surface(d0, df, np.full(5, 2.0), h0, surface=surface)
    assert ident.status[:3].tolist() == ["ok"] * 3
    np.testing.assert_allclose(ident.e_cell_pa[:3], [600.0, 2000.0, 2000.0], rtol=1e-10)
    # A flat cap that did not widen: a lower bound, in words, not a number.
    assert ident.status[3] == "out_of_range"
    assert "no visible widening" in ident.note[3]
    assert "stiffer than about E_cell/E_gel = 0.3" in ident.note[3]
    assert np.isnan(ident.e_cell_pa[3])
    # A hemisphere that did not widen: below the table, as on a 1D curve.
    assert ident.status[4] == "out_of_range" and "no visible widening" not in ident.note[4]
    # Extrapolation never goes past a foot.
    with pytest.warns(ExtrapolationWarning):
        again = identify_on_surface(d0, df, np.full(5, 2.0), h0, surface=surface, extrapolate=True)
    assert again.status[3] == "out_of_range" and "decade" not in again.note[3]
    assert again.status[4] == "extrapolated"


def test_identify_cells_takes_h0_um_for_a_height_surface(surface):
    ident = identify_cells([15.0], [15.0 * 1.12], [2.0], curve=surface, h0_um=[4.5])
    assert ident.status[0] == "ok"
    assert ident.e_cell_pa[0] == pytest.approx(600.0, rel=1e-10)
    with pytest.raises(Exception, match="give h0_um"):
        identify_cells([15.0], [16.0], [2.0], curve=surface, pressure_kpa=[0.1])


def _cells(tmp_path: Path, **extra: list[float]) -> Path:
    frame = pd.DataFrame(
        {
            "cell_id": ["a", "b", "c", "d"],
            "d0_um": [15.0, 15.0, 15.0, 15.0],
            "df_um": [15.0 * 1.06, 15.0 * 1.09, 15.0, 15.0 * 1.09],
            "e_gel_kpa": [2.0, 2.0, 2.0, 2.0],
            "h0_um": [3.0, 7.5, 3.0, np.nan],
            "note_by_lab": ["x", "y", "z", "w"],
            **extra,
        }
    )
    path = tmp_path / "cells.csv"
    frame.to_csv(path, index=False)
    return path


def test_cli_identifies_a_table_with_an_h0_column(surface, tmp_path, capsys):
    surface_file = str(surface.save(tmp_path / "caps.tsv"))
    table, out = _cells(tmp_path), tmp_path / "res.csv"
    assert main(["identify", str(table), "--surface", surface_file, "--out", str(out)]) == 0
    res = pd.read_csv(out)
    assert res["note_by_lab"].tolist() == ["x", "y", "z", "w"]  # the lab's column kept
    assert res["status"].tolist()[:3] == ["ok", "ok", "out_of_range"]
    assert res["status"][3] == "invalid_input: h0_um missing or not a number"
    np.testing.assert_allclose(res["e_cell_pa"][:2], [600.0, 2000.0], rtol=1e-10)
    err = capsys.readouterr().err
    assert "cell c: out_of_range (no visible widening" in err
    side = json.loads((tmp_path / "res.csv.provenance.json").read_text())
    assert side["second_axis"]["key"] == "geometry.cell_height"
    assert side["h0_um"].startswith("used: h0/D0 = h0_um / d0_um")
    # One height for every cell: --h0-um.
    one = ["identify", "--d0-um", "15", "--df-um", str(15 * 1.12), "--e-gel-kpa", "2"]
    assert main([*one, "--surface", surface_file, "--h0-um", "4.5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "ok" and data["e_cell_pa"] == pytest.approx(600.0, rel=1e-10)


def test_an_h0_column_is_never_silently_ignored(tmp_path, capsys):
    travel = str(Path(shipped_curves.__file__).parent / "axisymmetric-bonded-hemisphere-d0.5.tsv")
    table = _cells(tmp_path)
    # With a travel curve named on purpose the column is carried through, and said so.
    _frame, report = identify_file(table, curve=None)
    assert report.provenance["h0_um"].startswith("carried through, not used")
    out = tmp_path / "res.csv"
    assert main(["identify", str(table), "--curve", travel, "--out", str(out)]) == 0
    side = json.loads((tmp_path / "res.csv.provenance.json").read_text())
    assert side["h0_um"].startswith("carried through, not used")
    # --h0-um with a table that has no height axis is an error, not ignored.
    one = ["identify", "--d0-um", "15", "--df-um", "16", "--e-gel-kpa", "2"]
    assert main([*one, "--curve", travel, "--h0-um", "4"]) == 2
    assert "--h0-um needs a master surface over h0/D0" in capsys.readouterr().err
    # Heights and a pressure together: no shipped table runs over both.
    both = _cells(tmp_path, pressure_kpa=[0.1, 0.1, 0.1, 0.1])
    assert main(["identify", str(both)]) == 2
    assert "no shipped table runs over both" in capsys.readouterr().err


def test_the_height_uncertainty_widens_the_interval_by_both_methods():
    surface = MasterSurface.from_grid(  # smooth in both axes: the delta method applies
        "geometry.cell_height",
        [10.0, 3.0, 1.0, 0.3, 0.1],
        [0.2, 0.3, 0.4, 0.5],
        [
            [1.002, 1.004, 1.006, 1.008],
            [1.01, 1.02, 1.03, 1.04],
            [1.04, 1.06, 1.08, 1.10],
            [1.10, 1.14, 1.18, 1.22],
            [1.20, 1.26, 1.32, 1.38],
        ],
        metadata={"table_id": "smooth"},
    )
    args = ([15.0], [15.0 * 1.14], [2.0])
    common = {"curve": surface, "h0_um": [4.5], "sigma_d_um": 0.05}
    sharp = identify_cells(*args, **common)
    delta = identify_cells(*args, **common, sigma_h0_um=0.3)
    mc = identify_cells(*args, **common, sigma_h0_um=0.3, method="monte_carlo", n_samples=20000)
    assert sharp.status[0] == delta.status[0] == mc.status[0] == "ok"
    width = np.log(delta.e_cell_high_pa[0] / delta.e_cell_low_pa[0])
    sharp_width = np.log(sharp.e_cell_high_pa[0] / sharp.e_cell_low_pa[0])
    # The height's share of the log-width, from the identified E at h0 +- 1e-4 um.
    up, down = (identify_cells(*args, curve=surface, h0_um=[4.5 + e]) for e in (1e-4, -1e-4))
    slope = (np.log(up.e_cell_pa[0]) - np.log(down.e_cell_pa[0])) / 2e-4
    z = 1.959963984540054
    expected = np.hypot(sharp_width, 2 * z * slope * 0.3)
    assert width == pytest.approx(expected, rel=1e-5)
    assert width > 1.5 * sharp_width
    # The sampled interval agrees with the linearised one (the surface is nearly linear
    # over +- 2 sigma here): 10 % of the log-width.
    mc_width = np.log(mc.e_cell_high_pa[0] / mc.e_cell_low_pa[0])
    assert mc_width == pytest.approx(width, rel=0.1)
    bad = identify_cells(*args, **common, sigma_h0_um=-1.0)
    assert bad.status[0] == "invalid_input: sigma_h0_um negative or not a number"
