"""Hertz limit: the sliding-base hemisphere under a (nearly rigid) plate.

The hemisphere on a frictionless base is half of a sphere between two plates
(test_two_plates.py), so each contact is Hertzian for small indentation d:
F = 4/3 E* sqrt(R) d^(3/2), E* = E_cell / (1 - nu^2). The gel is 1000 times
stiffer than the cell (a plate to 1e-3). A cell mesh refined at the pole (16 core
elements; contact radius sqrt(R d) spans 2-4 elements) is needed, so this is a
slow study. Measured F / F_Hertz: 1.0105 at d/R = 0.005, 1.043 at 0.01, 1.054 at
0.02, 1.073 at 0.04: Hertz is approached as d -> 0 (the excess is the finite sphere
and large deformation, growing with d).
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config, simulate
from confiner.mesh import MESH_PRESETS, MeshSpec

R, NU, RATIO = 0.5, 0.49, 1e-3


def _force_ratio(d: float) -> float:
    cfg = Config().with_updates({
        "mesh.preset": "fine", "geometry.gel_radius": 4.0, "geometry.gel_height": 4.0,
        "geometry.cell_base": "sliding", "cell.modulus_ratio": RATIO,
        "load.displacement": d, "solver.initial_step": 0.25,
    })  # fmt: skip
    r = simulate(cfg)
    assert r.converged, r.reason
    hertz = 4.0 / 3.0 * RATIO / (1 - NU**2) * np.sqrt(R) * d**1.5
    return r.piston_force / hertz


@pytest.mark.slow
def test_small_indentation_approaches_hertz(monkeypatch, record):
    # A pole-refined cell mesh for this study only (not a user preset).
    spec = MeshSpec(cell_core=16, cell_shell=8, gel_size=0.25 / 16, gel_near_radius=0.6,
                    gel_near_depth=0.3, gel_growth=1.3, gel_max_size=1.0)  # fmt: skip
    monkeypatch.setitem(MESH_PRESETS, "fine", spec)
    small, larger = _force_ratio(0.0025), _force_ratio(0.005)
    record("Hertz: rigid plate on the sliding hemisphere, d/R = 0.005 / 0.01 (pole-refined mesh)",
           f"F/F_Hertz {small:.4f} / {larger:.4f}", "F = 4/3 E* sqrt(R) d^1.5",
           "3 % / 6 %", "finite sphere: force above Hertz, growing like a/R")  # fmt: skip
    assert abs(small - 1) < 0.03  # measured 1.0105
    assert abs(larger - 1) < 0.06  # measured 1.043
    assert abs(small - 1) < abs(larger - 1)  # converging to Hertz as d -> 0
