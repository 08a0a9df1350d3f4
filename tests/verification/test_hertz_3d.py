"""The 3D Hertz check: the sliding-base hemisphere under a (nearly rigid) gel, in 3D.

The 2D check's setup (test_hertz.py) on the 3D quarter model: each contact of the
hemisphere on a frictionless base is Hertzian for a small indentation d,
F = 4/3 E* sqrt(R) d^(3/2), E* = E_cell / (1 - nu^2), with the gel 1000 times stiffer
than the cell. The cell has 8 core elements graded towards the pole (sizes growing by
1.25 from the axis) and 6 shell layers halving towards the surface (the surface layer
0.0044 D0 thick at the pole): the Hertz field beneath the contact, which decays over a
few contact radii (sqrt(R d) = 0.035 D0), needs the thin layers; with 4 layers growing
by 0.8 (0.048 D0 at the surface) the force was 7 % high. The study
``studies/hex3d_hertz.py`` holds the records (docs/data/hex3d_hertz.jsonl, docs/3d.md:
1.018 on this mesh, 1.026-1.037 on its neighbours, 2D 1.0105); a slow test (~3 min).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "studies"))


@pytest.mark.slow
def test_small_indentation_in_3d_approaches_hertz(record) -> None:  # type: ignore[no-untyped-def]
    from hex3d_hertz import case

    r = case(0.0025, core=8, shell=6, grading=1.25, shell_ratio=0.5)
    assert r["status"] == "converged", r["reason"]
    ratio = float(r["force_ratio"])  # type: ignore[arg-type]
    record(
        "3D Hertz: rigid plate on the sliding hemisphere, d/R = 0.005 (pole-graded quarter)",
        f"F/F_Hertz {ratio:.4f}",
        "F = 4/3 E* sqrt(R) d^1.5 (2D: 1.0105)",
        "3 %",
        "finite sphere (+1 % in 2D) and the 3D mesh (1.018-1.037 over five meshes)",
    )
    assert abs(ratio - 1.0) < 0.03
