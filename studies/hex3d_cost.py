"""Cost of the 3D foundation: DOF, set-up, assembly, one linear solve and memory.

Usage: ``python studies/hex3d_cost.py [--cases coarse:1 default:1] [--newton]
[--out docs/data/hex3d_cost.jsonl]``. Each case runs in a fresh process (its peak
memory is its own): the quarter model (cell hemisphere + gel box, 39 x 50 x 50 D0,
E_cell/E_gel = 1, nu 0.49 both) without contact; the cell bonded to the glass and
pressed at its cap (z >= 0.45, u_z = -0.05 D0), the gel's top pressed by 0.05 D0
(the two bodies are not coupled yet). Timed: the mesh, the bodies (regions,
reference geometry), the problem (the CSR pattern), one tangent (element matrices,
then the scatter), one PARDISO factorisation and solve of K du = -r; with
``--newton`` the whole nonlinear solve as well.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

CAP, PRESS = 0.45, -0.05


def run_case(preset: str, refinement: float, newton: bool) -> dict[str, object]:
    from confiner import Config
    from confiner.fem import HEX27, Region, SolidBody, ThreeD
    from confiner.materials import NeoHooke
    from confiner.model import Problem, config_mesh_3d
    from confiner.solver import NewtonSettings, SteppingSettings, make_linear_solver, ramp
    from confiner.solver._threads import blas_single_threaded

    out: dict[str, object] = {"preset": preset, "refinement": refinement}
    t0 = time.perf_counter()
    config = Config().with_updates(  # the tensor layout: no hanging nodes here
        {"mesh.preset": preset, "mesh.refinement": refinement, "mesh.gel_layout": "tensor"}
    )
    mesh = config_mesh_3d(config)
    out["mesh_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    laws = {"cell": NeoHooke.from_youngs(1.0, 0.49), "gel": NeoHooke.from_youngs(1.0, 0.49)}
    bodies = [
        SolidBody(Region(mesh.points, cells, HEX27, name=name), ThreeD(), laws[name])
        for name, cells in mesh.regions.items()
    ]
    out["bodies_s"] = time.perf_counter() - t0
    p, b = mesh.points, mesh.boundaries
    fixed = np.zeros((len(p), 3), dtype=bool)
    fixed[b["cell_base"]] = True
    fixed[b["cell_symmetry_x"], 0] = fixed[b["gel_symmetry_x"], 0] = True
    fixed[b["cell_symmetry_y"], 1] = fixed[b["gel_symmetry_y"], 1] = True
    cell_nodes = np.unique(mesh.regions["cell"])
    cap = cell_nodes[p[cell_nodes, 2] >= CAP]
    fixed[cap, 2] = fixed[b["gel_top"], 2] = True
    pattern = np.zeros((len(p), 3))
    pattern[cap, 2] = pattern[b["gel_top"], 2] = PRESS
    t0 = time.perf_counter()
    problem = Problem(p, bodies, [], fixed.ravel(), pattern.ravel(), b["gel_top"] * 3 + 2)
    out["problem_s"] = time.perf_counter() - t0
    out.update(
        nodes=len(p),
        elements={k: len(v) for k, v in mesh.regions.items()},
        dofs=problem.n_free,
    )
    # The first Newton step of a 1 % load increment: K(u) du = -r(u), u the prescribed
    # values at that load (the full load at once would invert the layers under them).
    u = problem.displacement(np.zeros(problem.n_free), 0.01)
    t0, c0 = time.perf_counter(), time.process_time()
    matrices = [body.element_stiffness(u) for body in bodies]
    out["element_matrices_s"] = time.perf_counter() - t0
    out["element_matrices_cpu_s"] = time.process_time() - c0
    t0 = time.perf_counter()
    K = problem.assembler.matrix(matrices)
    out["scatter_s"] = time.perf_counter() - t0
    del matrices
    t0 = time.perf_counter()
    r, _ = problem.gradient(u)
    out["residual_s"] = time.perf_counter() - t0
    out["nnz"] = int(K.nnz)
    solver = make_linear_solver("auto")
    out["linear_solver"] = type(solver).__name__
    with blas_single_threaded():
        t0, c0 = time.perf_counter(), time.process_time()
        du = solver.solve(K, -r)
        out["factor_solve_s"] = time.perf_counter() - t0
        out["factor_solve_cpu_s"] = time.process_time() - c0
    out["linear_residual"] = float(np.linalg.norm(K @ du + r) / np.linalg.norm(r))
    if newton:
        t0, c0 = time.perf_counter(), time.process_time()
        with blas_single_threaded():
            result = ramp(
                problem,
                1.0,
                solver,
                NewtonSettings(),
                SteppingSettings(initial_step=1.0, max_step=1.0),
            )
        out["newton_s"] = time.perf_counter() - t0
        out["newton_cpu_s"] = time.process_time() - c0
        out["newton_iterations"] = int(sum(s.iterations for s in result.steps))
        out["converged"] = bool(result.converged)
    out["load_average"] = list(os.getloadavg())
    out["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cases", nargs="+", default=["coarse:1", "default:1"])
    ap.add_argument("--newton", action="store_true")
    ap.add_argument("--out", default="docs/data/hex3d_cost.jsonl")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        preset, refinement = args.one.split(":")
        print(json.dumps(run_case(preset, float(refinement), args.newton)))
        return
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=False
    ).stdout.strip()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    for case in args.cases:
        cmd = [sys.executable, __file__, "--one", case] + (["--newton"] if args.newton else [])
        line = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        machine = f"{platform.node()} ({platform.processor() or platform.machine()})"
        record = {**json.loads(line.strip().splitlines()[-1]), "commit": commit, "machine": machine}
        print(json.dumps(record))
        with out.open("a", encoding="utf-8") as fh:
            fh.write(json.dumps(record) + "\n")


if __name__ == "__main__":
    main()
