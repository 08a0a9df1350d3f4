"""Symmetry check: a hemisphere on a frictionless base is half of a sphere between two plates.

Under a gel 1000 times stiffer than the cell (nearly a rigid plate), the suspended
sphere pressed by 2 d between the glass and the gel, and the sliding-base hemisphere
pressed by d, are the same problem by symmetry about the sphere's equator: same
lambda_d, same force. What separates them is the gel's compliance (of order
E_cell/E_gel = 1e-3) and the two different contact discretisations at the sphere's
poles (weighted gaps against the gel on top, nodes against the glass below), which
also exercises the sphere's glass contact against the hemisphere's exact symmetry
plane. Measured on the coarse small model at d = 0.05 (the cheaper case run here):
lambda_d 1.4e-4, force 1.2 % (the contact spans only ~2 elements; the force
difference drops to 0.49 % on the default mesh, and to 1.0e-3 at d = 0.1 on coarse).
"""

from __future__ import annotations

import pytest

from confiner import simulate
from tests.conftest import small_config


def test_sliding_hemisphere_is_half_the_two_plate_sphere(record):
    d = 0.05
    common = {"cell.modulus_ratio": 1e-3}
    half = simulate(small_config(**common, **{"geometry.cell_base": "sliding",
                                              "load.displacement": d}))  # fmt: skip
    whole = simulate(small_config(**common, **{"geometry.cell_shape": "suspended_sphere",
                                               "load.displacement": 2 * d}))  # fmt: skip
    assert half.converged and whole.converged, (half.reason, whole.reason)
    record(
        "sliding hemisphere pressed by d = half the two-plate sphere pressed by 2 d",
        f"lambda_d {abs(whole.lambda_d / half.lambda_d - 1):.1e}, force "
        f"{abs(whole.piston_force / half.piston_force - 1):.1e}",
        "symmetry about the equator (gel 1000 x stiffer than the cell)",
        "5e-4 / 2e-2 (coarse mesh, d = 0.05)",
        "gel compliance ~1e-3; the contact spans ~2 coarse elements",
    )
    assert whole.lambda_d == pytest.approx(half.lambda_d, rel=5e-4)
    assert whole.piston_force == pytest.approx(half.piston_force, rel=2e-2)
    assert whole.height == pytest.approx(2 * half.height, rel=1e-3)
