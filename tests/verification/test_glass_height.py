"""The height a microscope sees, on a soft cell whose bulge rolls onto the glass (issue 20).

With node-to-plane glass contact the default model at E_cell/E_gel = 0.01 left its
quadratic cell edges 3.5e-3 D0 below the glass between nodes, unreported, and its
height (max - min z) 0.08433 against a highest point of 0.08082 D0. The glass
contact now holds the attached cell's surface at the 8 points per edge the validity
check samples, and the height is the highest point above the glass. Measured
(default model, 0.01): lowest sampled point -6.5e-10 D0, height 0.080974, lambda_d
2.168988 (node-to-plane: 2.166912, the shipped table's value).
"""

from __future__ import annotations

import pytest

from confiner import Config
from confiner.results import sample_edges
from confiner.results._validity import MAX_PENETRATION
from tests.conftest import solved


@pytest.fixture(scope="module")
def soft_solved():
    return solved(Config().with_updates({"cell.modulus_ratio": 0.01}))


@pytest.fixture(scope="module")
def soft(soft_solved):
    return soft_solved[1]


def _surface(soft_solved, per_edge: int = 8):
    model, result = soft_solved
    x = model.problem.positions(result.steps[-1].u)
    return sample_edges(x, model.mesh.cell_surface_edges, per_edge=per_edge)


def test_soft_cell_stays_on_the_glass_along_its_edges(soft, soft_solved, record) -> None:
    assert soft.status == "converged", soft.reason
    surface = _surface(soft_solved)
    record(
        "soft cell (ratio 0.01): lowest sampled cell-surface point",
        f"{soft.lowest_point:.1e} D0",
        "the glass, z = 0",
        "-1e-3 D0",
        "validity bound; the glass contact holds these points to the KKT tolerance 1e-7",
    )
    assert soft.lowest_point == pytest.approx(surface[:, 1].min(), abs=1e-15)
    assert soft.lowest_point >= -MAX_PENETRATION
    # Held to the contact's KKT tolerance (contact.gap_tolerance 1e-7 D0) at every point.
    assert soft.lowest_point >= -1e-7
    assert soft.max_penetration <= MAX_PENETRATION


def test_height_is_the_highest_point_above_the_glass(soft, soft_solved) -> None:
    top = _surface(soft_solved, per_edge=16)[:, 1].max()
    assert soft.height == top
    assert soft.history[-1]["height"] == pytest.approx(soft.height, abs=1e-9)
    # The old measure (max - min z) added the 3.5e-3 D0 dip: 0.08433 (issue 20's table).
    assert soft.height == pytest.approx(0.080974, abs=2e-5)  # the bulge's shape, not the dip
    assert soft.lambda_d == pytest.approx(2.168988, abs=2e-5)  # reruns agree to ~1e-6
