"""A real master surface from FE solves: built through the sweep engine, resumed,
reproducing the small surface kept in tests/, and identifying a fresh off-grid solve
within its leave-one-out error. Shipped surfaces (``make surfaces``) reproduce fresh
solves between their grid points.

The small model (coarse mesh, 10 x 10 D0 gel) in today's free-sided pressure mode, at
modest P/E_gel where it converges to valid states; softer cells than E_cell/E_gel = 1
leave the 1e-3 D0 penetration bound on this coarse mesh (0.3 at P/E_gel 0.01: 1.0018e-3).
~3 min on 2 busy cores.
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner.config import Config
from confiner.curves import (
    MasterSurface,
    SurfaceInterpolant,
    build_surface,
    shipped_surfaces,
    solve_point,
)
from confiner.curves._surface_build import column_updates
from tests.conftest import small_config
from tests.identification.test_surface_identify import FRESH, SMALL_SURFACE

pytestmark = pytest.mark.slow

RATIOS = [4.0, 2.0, 1.0]
PRESSURES = [0.01, 0.02, 0.05]


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    checkpoint = tmp_path_factory.mktemp("surface") / "points.jsonl"
    config = small_config(**{"load.mode": "pressure"})
    surface = build_surface(
        config, "load.pressure_ratio", PRESSURES, RATIOS, checkpoint=checkpoint, workers=2
    )
    return config, checkpoint, surface


def test_build_reproduces_the_kept_surface_and_resumes(built, record):
    config, checkpoint, surface = built
    assert surface.metadata["status_counts"] == {"converged": 9}
    kept = MasterSurface.load(SMALL_SURFACE)
    assert kept.metadata["config_hash"] == surface.metadata["config_hash"]
    # Same code and inputs: only solver round-off separates two runs (curves: 1e-7).
    diff = np.max(np.abs(surface.grid()[2] - kept.grid()[2]))
    record("small surface rebuilt vs kept, lambda_d", diff, "0", "<= 1e-7")
    assert diff <= 1e-7
    new: list[dict] = []
    again = build_surface(
        config, "load.pressure_ratio", PRESSURES, RATIOS, checkpoint=checkpoint, progress=new.append
    )
    assert new == [] and again.content_hash() == surface.content_hash()


def test_fresh_off_grid_solve_is_identified_within_the_stated_error(built, record):
    config, _, surface = built
    out = solve_point(
        config.with_updates({"load.pressure_ratio": FRESH["pressure_ratio"]}).to_dict(),
        FRESH["ratio"],
    )
    assert out["status"] == "converged"
    assert out["lambda_d"] == pytest.approx(FRESH["lambda_d"], abs=1e-7)
    from confiner.identify import identify_cells

    ident = identify_cells(
        [15.0],
        [15.0 * out["lambda_d"]],
        [5.0],
        pressure_kpa=[FRESH["pressure_ratio"] * 5.0],
        curve=surface,
        sigma_d_um=0.1,
    )
    error = abs(ident.e_cell_pa[0] / (FRESH["ratio"] * 5000.0) - 1)
    loo = surface.metadata["interpolation_error"]["ratio_rel_max"]
    record("small surface, off-grid E_cell error", error, f"LOO {loo:.3g}", "<= LOO")
    assert ident.status[0] == "ok" and error <= loo
    table = float(SurfaceInterpolant(surface).lambda_d(FRESH["ratio"], FRESH["pressure_ratio"]))
    assert abs(table - out["lambda_d"]) <= surface.metadata["interpolation_error"]["lambda_d_max"]


@pytest.mark.parametrize(
    "key",
    sorted(shipped_surfaces()),
    ids=lambda k: str(shipped_surfaces()[k].metadata.get("label", k)),
)
def test_shipped_surface_reproduces_fresh_solves_between_points(key):
    surface = shipped_surfaces()[key]
    interp = SurfaceInterpolant(surface)
    config = Config.from_dict(surface.metadata["config"])
    ratios, values, _, _ = surface.grid()
    ratios, values = ratios[interp.rows_used], values[interp.cols_used]  # the valid block
    i, j = len(ratios) // 2, (len(values) - 1) // 2
    ratio = float(np.sqrt(ratios[i] * ratios[i + 1]))
    value = float(np.sqrt(values[j] * values[j + 1]))
    tied = surface.metadata.get("tied_keys", [])
    out = solve_point(
        config.with_updates(column_updates(surface.axis, value, tied)).to_dict(), ratio
    )
    assert out["status"] == "converged"
    table = float(interp.lambda_d(ratio, value))
    assert abs(table - out["lambda_d"]) <= surface.metadata["interpolation_error"]["lambda_d_max"]


def test_round_trip_of_a_pressure_driven_culture_cell(record):
    """Issue 20's acceptance: a forward pressure-driven solve of the laterally infinite
    gel (the roller at 50 D0) off the grid, E_cell/E_gel = 0.3, P/E_gel = 0.1, fed back
    as a measurement (d0 15 um, df 15 lambda_d um, E_gel 5 kPa, 0.5 kPa) through the
    shipped surface as `confiner identify` picks it for a pressure: 1500 Pa within 2 %,
    with an interval."""
    from confiner.cli._common import pressure_surface
    from confiner.identify import identify_cells

    config = Config().with_updates({"load.mode": "pressure", "geometry.lateral": "roller"})
    surface = pressure_surface(Config())  # what identify uses for a pressure, by default
    assert Config.from_dict(surface.metadata["config"]).geometry.lateral == "roller"
    out = solve_point(config.with_updates({"load.pressure_ratio": 0.1}).to_dict(), 0.3)
    assert out["status"] == "converged", out["reason"]
    ident = identify_cells(
        [15.0], [15.0 * out["lambda_d"]], [5.0], pressure_kpa=[0.5], curve=surface, sigma_d_um=0.2
    )
    error = ident.e_cell_pa[0] / 1500.0 - 1.0
    record("pressure round trip (ratio 0.3, P/E_gel 0.1), E_cell error", f"{error:+.2%}",
           "1500 Pa", "2 %", "issue 20's acceptance")  # fmt: skip
    assert ident.status[0] == "ok", ident.note[0]
    assert abs(error) <= 0.02
    low, high = ident.e_cell_low_pa[0], ident.e_cell_high_pa[0]
    assert low < ident.e_cell_pa[0] < high
