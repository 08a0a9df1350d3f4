"""Identification on a master surface: the pressure as the second input, statuses,
intervals (delta method and Monte Carlo through the 2D inverse), the CLI with a
pressure column, provenance, and the small real surface shipped with the tests."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from confiner import ExtrapolationWarning, UsageError
from confiner.cli import main
from confiner.curves import MasterSurface
from confiner.data import curves as shipped_curves
from confiner.identify import identify_cells, identify_file, identify_on_surface
from tests.identification._surface_analytic import analytic_surface, lam, ratio_of

SMALL_SURFACE = Path(__file__).parent / "data" / "small-pressure-surface.tsv"
"""3 x 3 pressure-mode FE surface of the small model (coarse mesh, 10 x 10 D0 gel,
E_cell/E_gel 4, 2, 1 x P/E_gel 0.01, 0.02, 0.05), built by `confiner surface build`;
tests/regression/test_surface_real.py rebuilds it from scratch and compares."""

FRESH = {"ratio": 1.5, "pressure_ratio": 0.03, "lambda_d": 1.074589511918135}
"""A forward solve of the same model off the grid (tests/regression/test_surface_real.py
repeats it and checks this number)."""


@pytest.fixture(scope="module")
def surface() -> MasterSurface:
    return analytic_surface(per_decade=12, pressures=(0.005, 0.01, 0.02, 0.03, 0.05, 0.1))


def test_known_cells_are_identified(surface):
    e_gel = np.array([1.0, 5.0, 30.0])
    ratio = np.array([0.2, 1.0, 3.0])
    p_over_e = np.array([0.008, 0.04, 0.07])
    d0 = np.array([12.0, 15.0, 18.0])
    ident = identify_cells(
        d0, d0 * lam(ratio, p_over_e), e_gel, pressure_kpa=p_over_e * e_gel, curve=surface
    )
    assert list(ident.status) == ["ok"] * 3
    # Within the surface's own stated (leave-one-out) error; 1.8 % measured at
    # P/E_gel 0.07, between the grid's 0.05 and 0.1.
    loo = surface.metadata["interpolation_error"]["ratio_rel_max"]
    error = np.abs(ident.e_cell_pa / (ratio * e_gel * 1e3) - 1)
    assert np.all(error <= loo) and error.max() < 0.03
    assert ident.metadata["second_axis"] == "load.pressure_ratio"


def test_statuses_match_the_1d_path(surface):
    d0 = np.full(6, 15.0)
    df = d0 * np.array([1.3, 0.95, 3.0, 1.3, 1.3, 1.3])
    pressure = np.array([0.1, 0.1, 0.1, 5.0, np.nan, -0.1])  # kPa, on a 5 kPa gel
    ident = identify_cells(d0, df, 5.0, pressure_kpa=pressure, curve=surface)
    assert ident.status[0] == "ok"
    assert list(ident.status[1:4]) == ["out_of_range"] * 3
    assert "stiffer than" in ident.note[1] and "softer than" in ident.note[2]
    assert "P/E_gel = 1" in ident.note[3] and "0.005..0.1" in ident.note[3]
    assert ident.status[4] == "invalid_input: pressure_kpa missing or not a number"
    assert ident.status[5] == "invalid_input: pressure_kpa must be > 0"
    assert np.isnan(ident.e_cell_pa[1:]).all()
    with pytest.warns(ExtrapolationWarning):
        ext = identify_cells(
            [15.0, 15.0],
            [15.2, 15.2],
            5.0,
            pressure_kpa=[0.1, 5.0],
            curve=surface,
            extrapolate=True,
        )
    assert list(ext.status) == ["extrapolated", "out_of_range"]  # never along P/E_gel


def test_a_surface_needs_the_pressure(surface):
    with pytest.raises(UsageError, match="give pressure_kpa"):
        identify_cells([15.0], [18.0], [5.0], curve=surface)


def test_delta_and_monte_carlo_agree(surface):
    d0, e_gel, p = 15.0, 5.0, 0.03
    df = d0 * float(lam(0.5, p))
    kw = {"curve": surface, "sigma_d_um": 0.05, "sigma_e_gel_rel": 0.05, "pressure_kpa": p * e_gel}
    delta = identify_cells([d0], [df], [e_gel], **kw)
    mc = identify_cells([d0], [df], [e_gel], method="monte_carlo", n_samples=20000, **kw)
    # Small errors: the linearisation holds; 20000 samples put the percentiles within ~1 %.
    np.testing.assert_allclose(mc.e_cell_low_pa, delta.e_cell_low_pa, rtol=0.02)
    np.testing.assert_allclose(mc.e_cell_high_pa, delta.e_cell_high_pa, rtol=0.02)


def test_the_gel_uncertainty_also_moves_the_pressure_ratio(surface):
    """sigma_e_gel_rel enters twice for a pressure: E_cell = E_gel * ratio(lambda, P/E_gel)."""
    d0, e_gel, p = 15.0, 5.0, 0.03
    df = d0 * float(lam(0.5, p))
    ident = identify_on_surface(
        [d0], [df], [e_gel], [p * e_gel], surface=surface, sigma_e_gel_rel=0.1
    )
    sigma_ln = np.log(ident.e_cell_high_pa[0] / ident.e_cell_pa[0]) / 1.959964
    # Closed form: d ln E / d ln E_gel = 1 - d ln ratio / d ln p at fixed lambda_d.
    h = 1e-4
    dlnr_dlnp = (
        np.log(ratio_of(df / d0, p * np.exp(h))) - np.log(ratio_of(df / d0, p * np.exp(-h)))
    ) / (2 * h)
    # Interpolated slope against the closed form's: ~1e-2 on this grid.
    assert sigma_ln == pytest.approx(abs(1 - dlnr_dlnp) * 0.1, rel=0.03)


def test_the_small_real_surface_identifies_an_off_grid_solve():
    """The acceptance's round trip on the small model: a forward solve off the grid
    (E_cell/E_gel 1.5, P/E_gel 0.03), fed back as d0 = 15 µm, E_gel = 5 kPa,
    P = 0.15 kPa, is identified within the surface's leave-one-out error."""
    surface = MasterSurface.load(SMALL_SURFACE)
    loo = surface.metadata["interpolation_error"]["ratio_rel_max"]
    ident = identify_cells(
        [15.0],
        [15.0 * FRESH["lambda_d"]],
        [5.0],
        pressure_kpa=[FRESH["pressure_ratio"] * 5.0],
        curve=surface,
        sigma_d_um=0.1,
    )
    assert ident.status[0] == "ok"
    error = abs(ident.e_cell_pa[0] / 7500.0 - 1)
    assert error <= loo
    assert ident.e_cell_low_pa[0] < 7500.0 < ident.e_cell_high_pa[0]


@pytest.fixture
def table(tmp_path, surface):
    rows = []
    for i, (r, p, e) in enumerate([(0.3, 0.02, 5.0), (1.0, 0.05, 10.0), (3.0, 0.01, 1.0)]):
        rows.append(
            {
                "cell_id": f"#{i}",
                "d0_um": 15.0,
                "df_um": 15.0 * float(lam(r, p)),
                "e_gel_kpa": e,
                "pressure_kpa": p * e,
            }
        )
    rows.append({"cell_id": "bad", "d0_um": 15.0, "df_um": 18.0, "e_gel_kpa": 5.0})
    path = tmp_path / "cells.csv"
    pd.DataFrame(rows).to_csv(path, index=False)
    return path


def test_cli_identifies_a_table_with_a_pressure_column(table, surface, tmp_path, capsys):
    surface_file = surface.save(tmp_path / "surface.tsv")
    out = tmp_path / "res.csv"
    assert main(["identify", str(table), "--surface", str(surface_file), "--out", str(out)]) == 0
    res = pd.read_csv(out)
    np.testing.assert_allclose(res["e_cell_pa"][:3], [1500.0, 10000.0, 3000.0], rtol=0.01)
    assert res["status"][3] == "invalid_input: pressure_kpa missing or not a number"
    side = json.loads((tmp_path / "res.csv.provenance.json").read_text())
    assert side["table_id"] == surface.table_id and side["table_kind"] == "master surface"
    assert side["second_axis"]["key"] == "load.pressure_ratio"
    assert "ratio_rel_max" in side["interpolation_error_leave_one_out"]
    assert side["pressure_kpa"].startswith("used: P/E_gel = pressure_kpa / e_gel_kpa")
    assert "master surface" in capsys.readouterr().out
    # --curve recognises a surface file too.
    out2 = tmp_path / "res2.csv"
    assert main(["identify", str(table), "--curve", str(surface_file), "--out", str(out2)]) == 0
    assert pd.read_csv(out2)["e_cell_pa"][:3].tolist() == res["e_cell_pa"][:3].tolist()


def test_cli_whole_file_pressure_and_its_errors(surface, tmp_path, capsys):
    surface_file = str(surface.save(tmp_path / "surface.tsv"))
    cells = tmp_path / "cells.csv"
    pd.DataFrame({"d0_um": [15.0], "df_um": [15.0 * float(lam(1.0, 0.02))]}).to_csv(
        cells, index=False
    )
    args = ["identify", str(cells), "--surface", surface_file, "--e-gel-kpa", "5", "--json"]
    assert main(args) == 2  # no pressure column, no --pressure-kpa
    assert "needs a pressure_kpa column, or give --pressure-kpa" in capsys.readouterr().err
    assert main([*args, "--pressure-kpa", "0.1"]) == 0
    assert json.loads(capsys.readouterr().out)["counts"] == {"ok": 1}
    one = ["identify", "--d0-um", "15", "--df-um", "18", "--e-gel-kpa", "5"]
    travel = str(Path(shipped_curves.__file__).parent / "axisymmetric-bonded-hemisphere-d0.5.tsv")
    assert main([*one, "--pressure-kpa", "0.1", "--curve", travel]) == 2  # no pressure in it
    assert "--pressure-kpa needs a master surface" in capsys.readouterr().err
    assert main([*one, "--pressure-kpa", "0.1", "--json"]) == 0  # the shipped surface
    assert json.loads(capsys.readouterr().out)["status"] == "ok"
    assert main([*one, "--surface", surface_file]) == 2
    assert "give pressure_kpa" in capsys.readouterr().err
    assert main([*one, "--surface", surface_file, "--curve", surface_file]) == 2
    assert "not both" in capsys.readouterr().err
    assert main([*one, "--surface", str(tmp_path / "none.tsv")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main([*one, "--surface", surface_file, "--pressure-kpa", "0.1", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "ok" and data["table_id"] == surface.table_id


def test_identify_file_api(table, surface):
    _frame, report = identify_file(table, curve=surface)
    assert report.counts == {"ok": 3, "invalid_input": 1}
    assert report.provenance["second_axis"]["key"] == "load.pressure_ratio"
