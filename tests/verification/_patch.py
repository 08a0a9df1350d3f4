"""Helpers for homogeneous-deformation patch tests on distorted quad9 meshes."""

from __future__ import annotations

import numpy as np

from confiner.fem import Region, SolidBody
from confiner.fem._kinematics import Kinematics
from confiner.materials import Hyperelastic, NeoHooke
from confiner.mesh import block_cells, merge_blocks, transfinite_block
from confiner.mesh._block import line
from confiner.model import Problem
from confiner.solver import NewtonSettings, SteppingSettings, make_linear_solver, ramp


def distorted_block(n: int = 3, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Quad9 mesh of [0, 1]^2 with interior corner nodes moved by up to 20% of h."""
    edges = np.linspace(0, 1, n + 1)
    block = transfinite_block(
        line((0, 0), (1, 0)),
        line((1, 0), (1, 1)),
        line((0, 1), (1, 1)),
        line((0, 0), (0, 1)),
        edges,
        edges,
    )
    g = block.grid
    rng = np.random.default_rng(seed)
    h = 1.0 / n
    corners = g[2:-2:2, 2:-2:2]
    corners += rng.uniform(-0.2 * h, 0.2 * h, size=corners.shape)
    # mid-edge and centre nodes back to straight-sided positions
    g[1::2, ::2] = 0.5 * (g[:-1:2, ::2] + g[2::2, ::2])
    g[::2, 1::2] = 0.5 * (g[::2, :-1:2] + g[::2, 2::2])
    g[1::2, 1::2] = 0.25 * (g[:-1:2, :-1:2] + g[2::2, :-1:2] + g[:-1:2, 2::2] + g[2::2, 2::2])
    points, (ids,) = merge_blocks([block])
    return points, block_cells(ids)


def solve_patch(
    points: np.ndarray,
    cells: np.ndarray,
    kinematics: Kinematics,
    nu: float,
    prescribed: np.ndarray,
    values: np.ndarray,
    material: Hyperelastic | None = None,
) -> tuple[np.ndarray, SolidBody]:
    """Solve with the given prescribed DOF values (load ramp from zero); return u, body.

    The body is neo-Hookean with E = 1 and ``nu`` unless ``material`` is given.
    """
    law = NeoHooke.from_youngs(1.0, nu) if material is None else material
    body = SolidBody(Region(points, cells), kinematics, law)
    problem = Problem(points, [body], [], prescribed, values, loaded_dofs=np.array([], dtype=int))
    result = ramp(
        problem,
        1.0,
        make_linear_solver("superlu"),
        NewtonSettings(residual_rtol=1e-12, residual_atol=1e-13, increment_atol=1e-12),
        SteppingSettings(initial_step=0.25),
    )
    assert result.converged, result.reason
    return problem.displacement(result.q, 1.0), body
