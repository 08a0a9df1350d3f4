"""An algebraic multigrid solver against PARDISO on the 3D tangent (issue 17, cost).

Usage: ``python studies/hex3d_amg.py [--state U.npy] [--preset default]
[--out docs/data/hex3d_amg.jsonl]``. Needs PyAMG (MIT; not a confiner dependency:
``pip install pyamg``).

Builds the acceptance command's 3D model (the seed's gel, E_cell/E_gel = 1, the
preset's mesh), assembles its tangent at a state (``--state``: a saved full
displacement vector, e.g. a solve's final ``Result.steps[-1].u``; without it the
unloaded state, where the tangent is the linear elastic one), and solves it for the
gradient's right-hand side (the unloaded state: a random one) two ways, timed on the
same process one after the other:

- PARDISO as the solver uses it (:class:`confiner.solver._linear.PardisoSolver`:
  analysis, factorisation, solve; then a refactorisation on the same pattern, which
  is what a Newton step pays);
- PyAMG's smoothed aggregation (the six rigid-body modes of the unknowns' nodes as
  the near null space) as the preconditioner of conjugate gradients, to a relative
  residual of 1e-3 (an inexact Newton step) and 1e-8 (an exact one).

One JSON line per run. The contact multipliers are not part of a saved state, so
the tangent at a saved state has the penalty's contact terms at zero multipliers:
the same matrix structure (elasticity, the hanging nodes' P^T K P, contact
couplings) as in the solve.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np


def rigid_body_modes(points: np.ndarray, free: np.ndarray) -> np.ndarray:
    """The three translations and three rotations, restricted to the unknowns
    (``free``: DOF = 3 node + component), as the columns of an (n, 6) array."""
    node, comp = free // 3, free % 3
    x = points[node]
    modes = np.zeros((len(free), 6))
    modes[np.arange(len(free)), comp] = 1.0
    for k, (a, b) in enumerate([(0, 1), (1, 2), (2, 0)]):
        modes[comp == a, 3 + k] = -x[comp == a, b]
        modes[comp == b, 3 + k] = x[comp == b, a]
    return modes


def main() -> None:
    import pyamg

    from confiner import Config
    from confiner.model._build3d import build_model_3d
    from confiner.solver._linear import PardisoSolver

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--state", help="a saved full displacement vector (.npy or .npz 'u')")
    parser.add_argument("--preset", default="default")
    parser.add_argument("--out", default="docs/data/hex3d_amg.jsonl")
    args = parser.parse_args()
    config = Config().with_updates(
        {"model.kinematics": "3d", "cell.modulus_ratio": 1.0, "mesh.preset": args.preset}
    )
    problem = build_model_3d(config).problem
    if args.state:
        loaded = np.load(args.state)
        u = loaded["u"] if hasattr(loaded, "files") else loaded
        rhs = problem.gradient(u)[0]
    else:
        u = np.zeros(problem.n_dofs)
        rhs = np.random.default_rng(0).standard_normal(problem.n_free)
    K = problem.tangent(u).tocsr()
    record: dict[str, object] = {
        "preset": args.preset,
        "state": Path(args.state).name if args.state else "unloaded",
        "unknowns": K.shape[0],
        "nnz": K.nnz,
    }

    def residual(x: np.ndarray) -> float:
        return float(np.linalg.norm(K @ x - rhs) / np.linalg.norm(rhs))

    pardiso = PardisoSolver()
    start = time.perf_counter()
    x = pardiso.solve(K, rhs)
    record["pardiso_first_s"] = time.perf_counter() - start
    start = time.perf_counter()
    x = pardiso.solve(K, rhs)
    record["pardiso_refactorise_s"] = time.perf_counter() - start
    record["pardiso_residual"] = residual(x)
    record["negative_eigenvalues"] = pardiso.negative_eigenvalues

    start = time.perf_counter()
    amg = pyamg.smoothed_aggregation_solver(
        K,
        B=rigid_body_modes(problem.points, problem.free_dofs),
        symmetry="symmetric",
        strength=("symmetric", {"theta": 0.0}),
        max_coarse=2000,
    )
    record["amg_setup_s"] = time.perf_counter() - start
    record["amg_levels"] = len(amg.levels)
    record["amg_operator_complexity"] = amg.operator_complexity()
    for tol in (1e-3, 1e-8):
        history: list[float] = []
        start = time.perf_counter()
        x = amg.solve(rhs, tol=tol, accel="cg", residuals=history, maxiter=1000)
        record[f"amg_cg_{tol:g}_s"] = time.perf_counter() - start
        record[f"amg_cg_{tol:g}_iterations"] = len(history) - 1
        record[f"amg_cg_{tol:g}_residual"] = residual(x)
    line = json.dumps(record)
    print(line, flush=True)
    with Path(args.out).open("a") as f:
        f.write(line + "\n")


if __name__ == "__main__":
    main()
