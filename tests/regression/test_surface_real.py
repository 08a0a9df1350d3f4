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


@pytest.mark.parametrize("key", sorted(shipped_surfaces()), ids=lambda k: k.split(":")[0])
def test_shipped_surface_reproduces_fresh_solves_between_points(key):
    surface = shipped_surfaces()[key]
    interp = SurfaceInterpolant(surface)
    config = Config.from_dict(surface.metadata["config"])
    ratios, values, _, _ = surface.grid()
    i, j = len(ratios) // 2, len(values) // 2
    ratio = float(np.sqrt(ratios[i] * ratios[i + 1]))
    value = float(np.sqrt(values[j] * values[j + 1]))
    out = solve_point(config.with_updates({surface.axis: value}).to_dict(), ratio)
    assert out["status"] == "converged"
    table = float(interp.lambda_d(ratio, value))
    assert abs(table - out["lambda_d"]) <= surface.metadata["interpolation_error"]["lambda_d_max"]
