"""Quarter, half and whole 3D models of a symmetric problem give the same answer.

The hemisphere bonded to the glass (u = 0 on z = 0) is pressed down by a prescribed
displacement of its cap (z >= 0.45), u_z = -0.08 D0, with u_x and u_y of the cap
free: a non-homogeneous, finite deformation symmetric about x = 0 and y = 0. The
half and whole meshes are the quarter mirrored, so the three solutions must agree
node by node to the Newton tolerance.
"""

from __future__ import annotations

from functools import cache

import numpy as np
import pytest

from confiner.fem import HEX27, Region, SolidBody, ThreeD
from confiner.materials import NeoHooke
from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d
from confiner.model import Problem
from confiner.solver import NewtonSettings, SteppingSettings, make_linear_solver, ramp

SPEC = MeshSpec3D(cell_core=2, cell_shell=1, gel_size=1.0)
CAP, PRESS = 0.45, -0.08


@cache
def pressed_hemisphere(symmetry: str) -> tuple[np.ndarray, np.ndarray, SolidBody]:
    """Solve the pressed hemisphere; returns the cell's points, u (n, 3) and body."""
    mesh = build_confiner_mesh_3d(SPEC, symmetry=symmetry, gel_height=1.0, gel_half_width=1.0)
    cells = mesh.regions["cell"]
    nodes, local = np.unique(cells, return_inverse=True)
    points, cells = mesh.points[nodes], local.reshape(cells.shape)
    body = SolidBody(Region(points, cells, HEX27), ThreeD(), NeoHooke.from_youngs(1.0, 0.45))
    x, y, z = points.T
    fixed = np.zeros((len(points), 3), dtype=bool)
    fixed[np.abs(z) < 1e-12] = True
    cap = z >= CAP
    fixed[cap, 2] = True
    if symmetry in ("quarter",):
        fixed[np.abs(x) < 1e-12, 0] = True
    if symmetry in ("quarter", "half"):
        fixed[np.abs(y) < 1e-12, 1] = True
    pattern = np.zeros((len(points), 3))
    pattern[cap, 2] = PRESS
    problem = Problem(points, [body], [], fixed.ravel(), pattern.ravel(), np.array([], dtype=int))
    result = ramp(
        problem,
        1.0,
        make_linear_solver("auto"),
        NewtonSettings(residual_rtol=1e-12, residual_atol=1e-13, increment_atol=1e-12),
        SteppingSettings(initial_step=1.0, max_step=1.0),
    )
    assert result.converged, result.reason
    u = problem.displacement(result.q, 1.0)
    assert body.min_jacobian(u) > 0.0
    return points, u.reshape(-1, 3), body


def _matched(points: np.ndarray, u: np.ndarray, at: np.ndarray) -> np.ndarray:
    """u at the nodes of ``points`` that coincide with ``at`` (same order as ``at``)."""
    key = {tuple(np.round(p, 9)): k for k, p in enumerate(points)}
    return u[[key[tuple(np.round(p, 9))] for p in at]]


def test_quarter_and_half_models_agree(record) -> None:
    pq, uq, bq = pressed_hemisphere("quarter")
    ph, uh, bh = pressed_hemisphere("half")
    scale = np.abs(uq).max()
    err = np.abs(_matched(ph, uh, pq) - uq).max() / scale
    # The plane x = 0, free in the half model, stays a plane.
    err_plane = np.abs(uh[np.abs(ph[:, 0]) < 1e-12, 0]).max() / scale
    eq, eh = bq.energy(uq.ravel()), bh.energy(uh.ravel())
    record("3D quarter vs half model, bonded hemisphere pressed at the cap",
           f"u {err:.1e}, plane x = 0 {err_plane:.1e}, energy {abs(eh / (2 * eq) - 1):.1e}",
           "identical (mirrored meshes)", "1e-8 relative", "Newton tolerance 1e-12")  # fmt: skip
    assert err < 1e-8 and err_plane < 1e-8
    assert eh == pytest.approx(2 * eq, rel=1e-8)
    assert np.abs(uq[:, :2]).max() > 0.01  # a real deformation: the cell bulges


@pytest.mark.slow
def test_quarter_and_whole_models_agree(record) -> None:
    pq, uq, bq = pressed_hemisphere("quarter")
    pw, uw, bw = pressed_hemisphere("none")
    scale = np.abs(uq).max()
    err = np.abs(_matched(pw, uw, pq) - uq).max() / scale
    on_planes = np.abs(pw[:, :2]) < 1e-12
    err_plane = max(np.abs(uw[on_planes[:, 0], 0]).max(), np.abs(uw[on_planes[:, 1], 1]).max())
    eq, ew = bq.energy(uq.ravel()), bw.energy(uw.ravel())
    record("3D quarter vs whole model, bonded hemisphere pressed at the cap",
           f"u {err:.1e}, planes {err_plane / scale:.1e}, energy {abs(ew / (4 * eq) - 1):.1e}",
           "identical (mirrored meshes)", "1e-8 relative", "Newton tolerance 1e-12")  # fmt: skip
    assert err < 1e-8 and err_plane < 1e-8 * scale
    assert ew == pytest.approx(4 * eq, rel=1e-8)
