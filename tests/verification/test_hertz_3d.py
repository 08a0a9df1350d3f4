"""The 3D Hertz check: the sliding-base hemisphere under a (nearly rigid) gel, in 3D.

The 2D check's setup (test_hertz.py) on the 3D quarter model: each contact of the
hemisphere on a frictionless base is Hertzian for a small indentation d,
F = 4/3 E* sqrt(R) d^(3/2), E* = E_cell / (1 - nu^2), with the gel 1000 times stiffer
than the cell. The cell is graded towards the pole (8 core elements, sizes growing by
1.5 from the axis: the contact radius sqrt(R d) = 0.035 D0 spans ~4 surface elements).
The study ``studies/hex3d_hertz.py`` holds the records (docs/data/hex3d_hertz.jsonl,
docs/3d.md); a slow test (~10 min).
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "studies"))


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    raises=AssertionError,
    reason="3D F/F_Hertz is 1.070 on this mesh (2D: 1.0105): the graded cube-sphere is "
    "too stiff by ~5-7 % under a concentrated load (1.047 at nu = 0.3; a finer pole with "
    "coarser outer elements, grading 2.0, gives 1.081); not resolved yet (docs/3d.md)",
)
def test_small_indentation_in_3d_approaches_hertz(record) -> None:  # type: ignore[no-untyped-def]
    from hex3d_hertz import case

    r = case(0.0025, core=8, shell=4, grading=1.5)
    assert r["status"] == "converged", r["reason"]
    ratio = float(r["force_ratio"])  # type: ignore[arg-type]
    record(
        "3D Hertz: rigid plate on the sliding hemisphere, d/R = 0.005 (pole-graded quarter)",
        f"F/F_Hertz {ratio:.4f}",
        "F = 4/3 E* sqrt(R) d^1.5 (2D: 1.0105)",
        "3 %",
        "finite sphere (+1 % in 2D) and the 3D mesh",
    )
    assert abs(ratio - 1.0) < 0.03
