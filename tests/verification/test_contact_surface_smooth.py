"""The cell's contact surface between its nodes: the gel-cell master curve's load split.

The C1 master (the cell's surface) hands the gel's contact load on to its corner and
mid nodes. With the default quartic tangent corrections (``contact.master_curve =
"quartic"``, confiner <= 0.3 and the shipped tables) the corners take 0.467 of an
edge's uniform load instead of the quadratic edge's 1/3: every corner node inside the
contact becomes a kink of the surface, the slope jumping by 11.8 to 14.5 degrees on the
small model at E_cell/E_gel = 1. The "consistent" corrections hand it on 1:4:1: 0.11 to
2.95 degrees (the largest at the node next to the axis, where the 2 pi r weight
varies fastest). The kink at the contact edge, where the pressure falls to zero, is
physical and left out.
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner import simulate
from tests.conftest import small_config


def _slope_jumps(x: np.ndarray, edges: np.ndarray) -> list[tuple[float, float]]:
    """(r, slope jump in degrees) at every node shared by two consecutive quadratic edges."""
    jumps = []
    by_start = {int(e[0]): e for e in edges}
    for e in edges:
        f = by_start.get(int(e[2]))
        if f is None:
            continue
        a, m, b = x[e]
        end = (a - 4 * m + 3 * b) / 2  # tangent of edge e at its end
        c, n, d = x[f]
        start = (-3 * c + 4 * n - d) / 2  # tangent of the next edge at its start
        sine = (end[0] * start[1] - end[1] * start[0]) / (
            np.linalg.norm(end) * np.linalg.norm(start)
        )
        jumps.append((float(x[e[2], 0]), float(np.degrees(np.arcsin(sine)))))
    return jumps


def _inside(result, edges) -> list[float]:
    x = result.mesh.positions(result.steps[-1].u)
    radius = result.contact_radius
    return [abs(jump) for r, jump in _slope_jumps(x, np.asarray(edges)) if r < 0.8 * radius]


def test_quartic_master_scallops_the_cell_surface(small_model, small_result) -> None:
    kinks = _inside(small_result, small_model.mesh.cell_surface_edges)
    assert len(kinks) >= 4
    assert min(kinks) > 10.0  # measured 11.8 to 14.5 degrees


@pytest.fixture(scope="module")
def consistent():  # type: ignore[no-untyped-def]
    return simulate(small_config(**{"contact.master_curve": "consistent"}))


def test_consistent_master_leaves_the_cell_surface_smooth(small_model, consistent) -> None:
    assert consistent.converged, consistent.reason
    kinks = _inside(consistent, small_model.mesh.cell_surface_edges)
    assert len(kinks) >= 4
    assert max(kinks) < 4.0  # measured 2.95 (next to the axis); the others below 1.8
    assert float(np.median(kinks)) < 1.5  # measured 1.2


def test_consistent_master_changes_lambda_d_within_the_mesh_error(small_result, consistent) -> None:
    # The small (coarse) model's mesh error in lambda_d is ~0.05 % (docs/verification.md);
    # the construction is a discretisation choice, so the two agree within it.
    assert consistent.lambda_d == pytest.approx(small_result.lambda_d, rel=1e-3)
