"""Forward solves of the spherical-cap cell (geometry.cell_height, issue 20 part 3)."""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config, simulate
from confiner.mesh import CELL_SHAPES, MESH_PRESETS, spherical_cap
from confiner.verify._convergence import richardson

# The range scan's small model (studies/range_scan.py): coarse cell, 10 x 10 D0 gel.
SMALL = {"mesh.preset": "coarse", "geometry.gel_radius": 10.0, "geometry.gel_height": 10.0}


def _identity_check(monkeypatch, base: dict[str, object]) -> tuple[float, float]:
    hemisphere = simulate(Config().with_updates(base))
    monkeypatch.setitem(
        CELL_SHAPES, "attached_hemisphere", lambda spec: spherical_cap(spec, height=0.5)
    )
    cap = simulate(Config().with_updates(base))
    assert hemisphere.status == cap.status == "converged"
    return hemisphere.lambda_d, cap.lambda_d


#: How closely two converged solves of one problem agree in lambda_d: each stops once
#: its contact residual is below ``contact.gap_tolerance`` (1e-7 D0), so a diameter is
#: defined to twice that, whatever path Newton took. Meshes that differ by round-off
#: (2e-16 D0) take different paths on the default model (51 and 55 iterations; 2.5e-9).
SAME_PROBLEM = 2 * Config().contact.gap_tolerance


def _assert_same_mesh(preset: str) -> float:
    """The cap builder at h0 = 0.5 and the hemisphere builder: the same cells, the same
    boundaries, the same nodes to round-off; returns the largest node difference."""
    spec = MESH_PRESETS[preset]
    hemisphere, cap = CELL_SHAPES["attached_hemisphere"](spec), spherical_cap(spec, height=0.5)
    assert np.array_equal(hemisphere.cells, cap.cells)
    for name in ("surface", "base", "axis"):
        assert np.array_equal(getattr(hemisphere, name), getattr(cap, name)), name
    difference = float(np.abs(hemisphere.points - cap.points).max())
    assert difference <= 1e-15
    return difference


@pytest.mark.parametrize(
    ("preset", "base"),
    [("coarse", SMALL), pytest.param("default", {}, marks=pytest.mark.slow)],
)
def test_cap_of_half_height_gives_the_hemisphere_answer(monkeypatch, record, preset, base):
    """The cap builder at h0 = 0.5 is the hemisphere's mesh to round-off, and its
    answer is the hemisphere's to the solver's own tolerance (``SAME_PROBLEM``)."""
    difference = _assert_same_mesh(preset)
    hemi, cap = _identity_check(monkeypatch, base)
    record(f"cap builder at h0 = 0.5 vs hemisphere: lambda_d ({preset} model)",
           f"{abs(cap - hemi):.1e} (nodes {difference:.0e} D0)", "the hemisphere's lambda_d",
           f"{SAME_PROBLEM:.0e} (nodes 1e-15 D0)",
           "two converged solves agree to twice the contact's gap tolerance")  # fmt: skip
    assert abs(cap - hemi) <= SAME_PROBLEM


def test_flat_cap_converges_valid(record):
    """A cap of h0 = 0.25 on both bases: valid, and what a microscope sees from above.

    Bonded, the footprint cannot grow and a cap of contact angle 53 degrees bulges
    but hardly overhangs it at E_cell/E_gel = 1: the widest outline stays within
    0.1 % of the footprint. Sliding, the footprint spreads: lambda_d > 1.01.
    """
    base = Config().with_updates({**SMALL, "geometry.cell_height": 0.25})
    bonded = simulate(base)
    sliding = simulate(base.with_updates({"geometry.cell_base": "sliding"}))
    for r in (bonded, sliding):
        assert r.status == "converged", r.reason
        assert r.min_jacobian > 0.5 and r.max_penetration < 1e-3
        assert r.height < 0.25
    record("cap h0 = 0.25, ratio 1, small model: lambda_d bonded, sliding",
           f"{bonded.lambda_d:.6f}, {sliding.lambda_d:.4f}", "1 (pinned footprint); > 1",
           "< 1.001; > 1.01", "a bonded cap under 90 deg hardly overhangs its base")  # fmt: skip
    assert 1.0 <= bonded.lambda_d < 1.001
    assert sliding.lambda_d > 1.01


@pytest.mark.slow
def test_cap_mesh_convergence(record):
    """h0 = 0.3, E_cell/E_gel = 1, sliding base, small model, refinement 1, 1.5, 2.

    Sliding: a bonded cap's lambda_d - 1 is ~7e-5 on every mesh (its footprint is
    pinned). Measured (2026-12-16): lambda_d 1.122168, 1.122255, 1.122355, not
    monotone in the element size (no Richardson order: the steps grow, 8.7e-5 then
    1.0e-4), so the check is their spread, 1.9e-4 (0.15 % of lambda_d - 1); the
    height converges at order 2.3 (0.225363, 0.225274, 0.225246, extrapolated
    0.225216).
    """
    lam, height = [], []
    for factor in (1.0, 1.5, 2.0):
        r = simulate(Config().with_updates({
            **SMALL, "geometry.cell_height": 0.3, "geometry.cell_base": "sliding",
            "mesh.refinement": factor}))  # fmt: skip
        assert r.status == "converged", r.reason
        lam.append(r.lambda_d)
        height.append(r.height)
    spread = max(lam) - min(lam)
    order, extrapolated = richardson([1.0, 1 / 1.5, 0.5], height)
    height_error = abs(height[0] / extrapolated - 1.0)
    record("cap h0 = 0.3, small model, sliding, ratio 1: lambda_d at refinement 1, 1.5, 2; "
           "spread; height order; height error at refinement 1",
           f"{lam[0]:.6f}, {lam[1]:.6f}, {lam[2]:.6f}; {spread:.1e}; {order:.2f}; "
           f"{height_error:.1e}", "the three meshes; Richardson extrapolation of the height",
           "spread < 5e-4; order > 1.5; error < 1e-3",
           "lambda_d not monotone at the 1e-4 level (measured spread 1.9e-4)")  # fmt: skip
    assert spread < 5e-4, lam
    assert np.isfinite(order) and order > 1.5, height
    assert height_error < 1e-3, height
