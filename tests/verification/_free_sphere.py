"""A free cortex-shell sphere (no gel, no contact) for the shell and tension checks.

The suspended sphere's mesh with a cortex layer (``confiner.mesh.with_cortex``),
held on the axis (u_r = 0) and by u_z = 0 at the outer equator node (the rigid
translation; the loads are symmetric, so its reaction is zero). Nodes of no body
(the interior, when only the cortex is modelled) are prescribed.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from confiner.fem import Axisymmetric, Region, SolidBody
from confiner.fem._global_term import GlobalTerm
from confiner.materials import Hyperelastic
from confiner.mesh import CELL_SHAPES, MESH_PRESETS, CellMesh, with_cortex
from confiner.model import Problem
from confiner.solver import NewtonSettings, make_linear_solver
from confiner.solver._low_rank import LowRankSolver
from confiner.solver._newton import newton_solve

CENTRE = 0.5  # the sphere's centre height / D0
TIGHT = NewtonSettings(residual_rtol=1e-11, residual_atol=1e-13, increment_atol=1e-10)


def sphere_with_cortex(thickness: float, preset: str = "coarse") -> tuple[CellMesh, dict]:
    """The suspended sphere with a cortex of ``thickness`` (D0)."""
    return with_cortex(CELL_SHAPES["suspended_sphere"](MESH_PRESETS[preset]), thickness)


def surface_edges(cell: CellMesh) -> np.ndarray:
    """The free surface's quadratic edges."""
    s = cell.surface
    return np.column_stack([s[0:-1:2], s[1::2], s[2::2]])


def equator_node(cell: CellMesh, nodes: np.ndarray) -> int:
    """The node of ``nodes`` off the axis nearest the equator."""
    nodes = nodes[np.abs(cell.points[nodes, 0]) > 1e-12]
    return int(nodes[np.argmin(np.abs(cell.points[nodes, 1] - CENTRE))])


def free_sphere(
    cell: CellMesh,
    parts: Sequence[tuple[np.ndarray, Hyperelastic, str]],
    terms: Sequence[GlobalTerm],
) -> tuple[Problem, list[SolidBody]]:
    """The free sphere's problem: bodies (cells, law, formulation) and global terms."""
    kinematics = Axisymmetric()
    bodies = [
        SolidBody(Region(cell.points, cells), kinematics, law, formulation=formulation)
        for cells, law, formulation in parts
    ]
    n = len(cell.points)
    used = np.unique(np.concatenate([cells for cells, _, _ in parts]))
    prescribed = np.ones(2 * n, dtype=bool)
    prescribed[2 * used] = prescribed[2 * used + 1] = False
    prescribed[2 * cell.axis] = True
    prescribed[2 * equator_node(cell, cell.surface) + 1] = True
    problem = Problem(
        cell.points, bodies, [], prescribed, np.zeros(2 * n), np.zeros(0, np.int64), terms=terms
    )
    return problem, bodies


def equilibrium(problem: Problem, q0: np.ndarray | None = None) -> np.ndarray:
    """The static equilibrium from ``q0`` (default 0), as a global displacement."""
    q = np.zeros(problem.n_free) if q0 is None else q0
    solver = LowRankSolver(make_linear_solver("superlu"))
    result = newton_solve(problem, q, 0.0, solver, TIGHT)
    assert result.converged, result.reason
    return problem.displacement(result.q, 0.0)


def radius(cell: CellMesh, u: np.ndarray, node: int) -> float:
    """Current distance of ``node`` from the sphere's centre."""
    x = cell.points[node] + u.reshape(-1, 2)[node]
    return float(np.hypot(x[0], x[1] - CENTRE))
