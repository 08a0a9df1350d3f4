"""The shipped master surfaces over the cell height h0/D0 (axisymmetric and plane
strain, bonded and sliding base, each cap pressed by its own height): the hemisphere's
column is the 1D table, the bonded flat caps' foot, and `confiner identify` picking
them from an h0_um column."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from confiner.cli import main
from confiner.config import Config
from confiner.curves import SurfaceInterpolant, default_curve, default_surface
from confiner.identify import identify_cells

AXIS = "geometry.cell_height"


KINEMATICS = ("axisymmetric", "plane_strain")


@pytest.fixture(
    scope="module",
    params=[(k, b) for k in KINEMATICS for b in ("bonded", "sliding")],
    ids=lambda p: "-".join(p),
)
def base_surface(request):
    kinematics, base = request.param
    config = Config().with_updates({"model.kinematics": kinematics, "geometry.cell_base": base})
    return base, default_surface(config, axis=AXIS)


def test_both_surfaces_are_shipped_and_tie_the_travel_to_the_height(base_surface):
    base, surface = base_surface
    assert surface.metadata["tied_keys"] == ["load.displacement"]
    assert Config.from_dict(surface.metadata["config"]).geometry.cell_base == base
    _ratios, heights, _lam, status = surface.grid()
    assert heights.tolist() == [0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5]
    assert (status == "converged").all()
    SurfaceInterpolant(surface)  # monotone, down to the foot


@pytest.mark.parametrize("kinematics", KINEMATICS)
def test_the_bonded_hemisphere_column_is_the_shipped_1d_table(kinematics):
    """h0/D0 = 0.5 pressed by 0.5 D0 is the 1D table's configuration: the same solves."""
    config = Config().with_updates({"model.kinematics": kinematics})
    surface = default_surface(config, axis=AXIS)
    ratios, heights, lam, _ = surface.grid()
    curve = default_curve(config)
    table = dict(zip(np.round(curve.ratio, 6), curve.lambda_d, strict=True))
    column = lam[:, list(heights).index(0.5)]
    for ratio, value in zip(ratios, column, strict=True):
        assert value == pytest.approx(table[round(float(ratio), 6)], abs=1e-9)


def test_a_bonded_flat_cap_has_a_foot_and_the_sliding_one_none():
    bonded = default_surface(Config(), axis=AXIS)
    sliding = default_surface(Config().with_updates({"geometry.cell_base": "sliding"}), axis=AXIS)
    ratios, heights, lam_b, _ = bonded.grid()
    _, _, lam_s, _ = sliding.grid()
    flat = heights.tolist().index(0.2)
    # A stiff bonded cap of h0 = 0.2 does not widen: lambda_d is 1 (the footprint holds).
    assert np.all(lam_b[ratios >= 1.0, flat] <= 1.0 + 1e-6)
    # A sliding one always does, and more than the bonded one.
    assert np.all(lam_s > 1.0 + 1e-4) and np.all(lam_s >= lam_b)


def test_identify_reads_a_flat_cell_on_the_height_surface():
    surface = default_surface(Config(), axis=AXIS)
    # A hemisphere-tall cell read through h0 agrees with the 1D table (same nodes at
    # h0 = 0.5; between them both PCHIPs run through the same solves, the 1D one through
    # more ratios): within the surface's leave-one-out error.
    d0, df = 15.0, 15.0 * 1.2
    on_surface = identify_cells([d0], [df], [5.0], curve=surface, h0_um=[7.5])
    on_curve = identify_cells([d0], [df], [5.0])
    loo = surface.metadata["interpolation_error"]["ratio_rel_max_lambda_ge_1_05"]
    assert on_surface.status[0] == on_curve.status[0] == "ok"
    assert abs(on_surface.e_cell_pa[0] / on_curve.e_cell_pa[0] - 1) <= loo
    # The same widening on a flatter cap means a softer cell.
    flat = identify_cells([d0], [df], [5.0], curve=surface, h0_um=[6.0])
    assert flat.status[0] == "ok" and flat.e_cell_pa[0] < 0.6 * on_surface.e_cell_pa[0]
    # Flatter still, the same widening is beyond the surface's softest cell: no number.
    flatter = identify_cells([d0], [df], [5.0], curve=surface, h0_um=[4.5])
    assert flatter.status[0] == "out_of_range" and "softer than" in flatter.note[0]
    # A flat bonded cap that did not widen: a lower bound, not a number.
    still = identify_cells([d0], [d0], [5.0], curve=surface, h0_um=[3.0])
    assert still.status[0] == "out_of_range" and "no visible widening" in still.note[0]


def test_cli_picks_the_height_surface_from_an_h0_column(tmp_path, capsys):
    cells = tmp_path / "cells.csv"
    pd.DataFrame(
        {
            "cell_id": ["a", "b"],
            "d0_um": [15.0, 15.0],
            "df_um": [18.0, 15.0],
            "e_gel_kpa": [5.0, 5.0],
            "h0_um": [5.0, 3.0],
        }
    ).to_csv(cells, index=False)
    ids = {}
    for base in ("bonded", "sliding"):
        out = tmp_path / f"{base}.csv"
        args = ["identify", str(cells), "--out", str(out), "--json"]
        args += ["--set", f"geometry.cell_base={base}"]
        assert main(args) == 0
        ids[base] = json.loads(capsys.readouterr().out)["table_id"]
        side = json.loads((tmp_path / f"{base}.csv.provenance.json").read_text())
        assert side["second_axis"]["key"] == AXIS
        res = pd.read_csv(out)
        assert res["status"][0] == "ok"
    assert "bonded-cap" in ids["bonded"] and "sliding-cap" in ids["sliding"]
    # The bonded cap that kept its diameter is out of range; the sliding one widens always.
    assert pd.read_csv(tmp_path / "bonded.csv")["status"][1] == "out_of_range"
    # A travel of one's own is not the tables' (each cap pressed by its height): refused.
    assert main(["identify", str(cells), "--set", "load.displacement=0.3"]) == 2
    assert "press each cap by its own height" in capsys.readouterr().err
    # A plane-strain model (a cylindrical cell) reads the plane-strain cap surface.
    pd.DataFrame({"d0_um": [15.0], "df_um": [16.0], "e_gel_kpa": [5.0], "h0_um": [5.0]}).to_csv(
        cells, index=False
    )
    out = tmp_path / "plane.csv"
    args = ["identify", str(cells), "--out", str(out), "--json"]
    assert main([*args, "--set", "model.kinematics=plane_strain"]) == 0
    assert "plane_strain-bonded-cap" in json.loads(capsys.readouterr().out)["table_id"]
    plane = pd.read_csv(out)
    assert plane["status"][0] == "ok"
    # A cylinder widens less than a round cap of the same stiffness (the 1D tables at
    # E_cell/E_gel = 1: 1.041 against 1.092), so the same widening means a softer cell.
    assert main([*args, "--force"]) == 0
    capsys.readouterr()
    assert pd.read_csv(out)["e_cell_pa"][0] > 1.5 * plane["e_cell_pa"][0]
