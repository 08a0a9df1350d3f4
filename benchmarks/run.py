"""Benchmarks of the forward model (run with ``make bench``).

Reports wall time, Newton iterations and the time split (assembly, linear solve,
line search) for the default and the seed-sized mesh at E_cell/E_gel = 1, a soft
cell (0.3), and baselines measured in the same run: SciPy SuperLU instead of
PARDISO, numpy's OpenBLAS threads left unrestricted (they compete with PARDISO's),
PARDISO at MKL's default controls (two iterative-refinement steps on every
solve), the Uzawa re-solves without chord steps (full Newton from the start),
the numpy element and contact routines instead of the compiled (numba) kernels,
exact Newton steps on indefinite tangents instead of projected Newton (at
ratios 1 and 0.3), the tensor-product gel grid of confiner <= 0.2 instead of the
transition layout (at ratios 1 and 0.3), and on both meshes: the PSD projection of
whole element matrices (confiner <= 0.2) instead of the Gauss-point projection, and
serial instead of parallel element kernels; the 3D quarter model on its coarse mesh,
and the same solve with confiner 0.3's Newton (no chord steps in the quadratic tail,
no conjugate-gradient steps on the last factorisation, no predicted convexification
of a load step's first tangent).
Results go to stdout and ``benchmarks/results/latest.json``.
"""

from __future__ import annotations

import dataclasses
import json
import os
import subprocess
import sys

from _results import save

from confiner import Config, simulate
from confiner.model import build_model, solve, solver_settings
from confiner.results import Result
from confiner.solver import PardisoSolver

#: The 3D quarter model on its coarse mesh (11,452 unknowns; invalid by the penetration
#: check, 5.6e-3 D0, but a full solve with contact: ~1 min).
THREE_D_COARSE = {"model.kinematics": "3d", "mesh.preset": "coarse"}

CASES = [
    ("default mesh, ratio 1", {"mesh.preset": "default"}),
    (
        "default mesh, ratio 1, superlu",
        {"mesh.preset": "default", "solver.linear_solver": "superlu"},
    ),
    ("seed-sized mesh, ratio 1", {"mesh.preset": "seed"}),
    ("default mesh, ratio 0.3", {"mesh.preset": "default", "cell.modulus_ratio": 0.3}),
    ("3D coarse mesh, ratio 1", THREE_D_COARSE),
]
BASELINE_TENSOR = "default mesh, ratio 1, tensor gel grid (confiner <= 0.2)"
BASELINE_TENSOR_SOFT = "default mesh, ratio 0.3, tensor gel grid (confiner <= 0.2)"
BASELINES_IN_PROCESS = [
    (BASELINE_TENSOR, {"mesh.gel_layout": "tensor"}),
    (BASELINE_TENSOR_SOFT, {"mesh.gel_layout": "tensor", "cell.modulus_ratio": 0.3}),
]
BASELINE_ELEMENT_PSD = "default mesh, ratio 1, element-matrix PSD projection (confiner <= 0.2)"
BASELINE_ELEMENT_PSD_SEED = "seed-sized mesh, ratio 1, element-matrix PSD projection"
BASELINE_SERIAL = "default mesh, ratio 1, serial element kernels"
BASELINE_SERIAL_SEED = "seed-sized mesh, ratio 1, serial element kernels"
#: Baselines run in this process with an operational switch set for their duration.
BASELINES_SWITCHED = [
    (BASELINE_SERIAL, {"mesh.preset": "default"}, "CONFINER_KERNEL_THREADS"),
    (BASELINE_SERIAL_SEED, {"mesh.preset": "seed"}, "CONFINER_KERNEL_THREADS"),
]


BASELINE_THREADS = "default mesh, ratio 1, OpenBLAS threads unrestricted"
BASELINE_PARDISO = "default mesh, ratio 1, PARDISO at MKL defaults (2 refinement steps)"
BASELINE_CHORD = "default mesh, ratio 1, Uzawa re-solves without chord steps"
BASELINE_NUMBA = "default mesh, ratio 1, numpy element and contact routines (no numba)"
BASELINE_EXACT = "default mesh, ratio 1, exact Newton on indefinite tangents (no projection)"
BASELINE_EXACT_SOFT = "default mesh, ratio 0.3, exact Newton on indefinite tangents (no projection)"
BASELINE_3D_NEWTON = (
    "3D coarse mesh, ratio 1, confiner 0.3's Newton (no tail chords, Krylov steps, prediction)"
)


def _element_projection(config: Config) -> Result:
    """Solve with every element matrix projected whole (confiner <= 0.2)."""
    model = build_model(config)
    for body in model.bodies.values():
        body.tangent_projection = "element"
    return solve(model)


def _with_settings(
    config: Config,
    newton: dict[str, object] | None = None,
    stepping: dict[str, object] | None = None,
    **options: object,
) -> Result:
    """Solve with some Newton / stepping settings or solve options changed."""
    default_newton, default_stepping = solver_settings(config)
    return solve(
        build_model(config),
        newton=dataclasses.replace(default_newton, **(newton or {})),
        stepping=dataclasses.replace(default_stepping, **(stepping or {})),
        **options,  # type: ignore[arg-type]
    )  # fmt: skip


#: Baselines that are settings of the solve (no switch in confiner's modules).
BASELINES_SETTINGS = [
    (BASELINE_ELEMENT_PSD, lambda: _element_projection(Config())),
    (BASELINE_ELEMENT_PSD_SEED,
     lambda: _element_projection(Config().with_updates({"mesh.preset": "seed"}))),
    (BASELINE_THREADS, lambda: _with_settings(Config(), restrict_blas_threads=False)),
    (BASELINE_PARDISO,
     lambda: _with_settings(Config(), linear_solver=PardisoSolver(mkl_defaults=True))),
    (BASELINE_CHORD, lambda: _with_settings(Config(), stepping={"chord_resolves": False})),
    (BASELINE_EXACT, lambda: _with_settings(Config(), newton={"convexify": False})),
    (BASELINE_EXACT_SOFT, lambda: _with_settings(
        Config().with_updates({"cell.modulus_ratio": 0.3}), newton={"convexify": False})),
    (BASELINE_3D_NEWTON, lambda: _with_settings(
        Config().with_updates(THREE_D_COARSE), newton={"tail_chord": False, "krylov_steps": 0},
        stepping={"predict_indefinite": False})),
]  # fmt: skip


def _in_fresh_process(case: str, env_switch: str, ratio: float = 1.0) -> dict[str, object]:
    """The default solve in a fresh process with one of confiner's operational switches on."""
    code = (
        "import json; from confiner import Config, simulate; "
        f"r = simulate(Config().with_updates({{'cell.modulus_ratio': {ratio}}})); "
        "print(json.dumps({'status': r.status, 'n_nodes': r.n_nodes, 'wall': r.wall_time_s, "
        "'its': r.newton_iterations, 'chord': r.chord_steps, 'timings': r.timings, "
        "'lambda_d': r.lambda_d}))"
    )
    env = {**os.environ, env_switch: "1"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    d = json.loads(out.stdout.strip().splitlines()[-1])
    return _row(case, d["status"], d["n_nodes"], d["wall"], d["its"], d["chord"],
                d["timings"], d["lambda_d"])  # fmt: skip


def _row(
    case: str,
    status: str,
    n_nodes: int,
    wall: float,
    iterations: int,
    chord_steps: int,
    timings: dict[str, float],
    lambda_d: float,
) -> dict[str, object]:
    return {
        "case": case,
        "status": status,
        "n_nodes": n_nodes,
        "wall_time_s": round(wall, 2),
        "newton_iterations": iterations,
        "chord_steps": chord_steps,
        "s_per_iteration": round(wall / max(iterations, 1), 4),
        **{k: round(v, 2) for k, v in timings.items()},
        "lambda_d": lambda_d,
    }


def main() -> None:
    rows = []
    # Warm-up: numba compiles (or loads from its disk cache) every kernel on first use,
    # the parallel ones too (the default mesh's gel is above PARALLEL_MIN_ELEMENTS);
    # none of that belongs in the first case's time.
    simulate(Config().with_updates({"load.displacement": 0.05}))
    for name, updates in CASES + BASELINES_IN_PROCESS:
        r = simulate(Config().with_updates(updates))
        row = _row(name, r.status, r.n_nodes, r.wall_time_s, r.newton_iterations,
                   r.chord_steps, dict(r.timings), r.lambda_d)  # fmt: skip
        rows.append(row)
        print(json.dumps(row), flush=True)
    for name, updates, switch in BASELINES_SWITCHED:
        os.environ[switch] = "1"
        try:
            r = simulate(Config().with_updates(updates))
        finally:
            os.environ.pop(switch)
        row = _row(name, r.status, r.n_nodes, r.wall_time_s, r.newton_iterations,
                   r.chord_steps, dict(r.timings), r.lambda_d)  # fmt: skip
        rows.append(row)
        print(json.dumps(row), flush=True)
    for name, run in BASELINES_SETTINGS:
        r = run()
        row = _row(name, r.status, r.n_nodes, r.wall_time_s, r.newton_iterations,
                   r.chord_steps, dict(r.timings), r.lambda_d)  # fmt: skip
        rows.append(row)
        print(json.dumps(row), flush=True)
    # numba is chosen at import: the numpy routines need a fresh process.
    rows.append(_in_fresh_process(BASELINE_NUMBA, "CONFINER_NO_NUMBA"))
    print(json.dumps(rows[-1]), flush=True)
    base = {r["case"]: r for r in rows}
    fast, slow = base["default mesh, ratio 1"], base["default mesh, ratio 1, superlu"]
    speedup = slow["linear_solve_s"] / max(fast["linear_solve_s"], 1e-9)
    print(f"linear solve, SuperLU / PARDISO time ratio (same run): {speedup:.2f}")
    threads = base[BASELINE_THREADS]["wall_time_s"] / max(fast["wall_time_s"], 1e-9)
    print(f"default solve, unrestricted / single-thread OpenBLAS wall ratio: {threads:.2f}")
    mkl = base[BASELINE_PARDISO]
    print(
        "default solve, PARDISO at MKL defaults / confiner's iparm: wall "
        f"{mkl['wall_time_s'] / max(fast['wall_time_s'], 1e-9):.2f}, linear solve "
        f"{mkl['linear_solve_s'] / max(fast['linear_solve_s'], 1e-9):.2f}"
    )
    full = base[BASELINE_CHORD]
    print(
        "default solve, Uzawa re-solves without / with chord steps: wall "
        f"{full['wall_time_s'] / max(fast['wall_time_s'], 1e-9):.2f}, Newton iterations "
        f"{full['newton_iterations']} / {fast['newton_iterations']} "
        f"(+{fast['chord_steps']} chord steps)"
    )
    plain = base[BASELINE_NUMBA]
    print(
        "default solve, numpy / compiled element and contact kernels: wall "
        f"{plain['wall_time_s'] / max(fast['wall_time_s'], 1e-9):.2f}, assembly "
        f"{plain['assembly_s'] / max(fast['assembly_s'], 1e-9):.2f}, line search "
        f"{plain['line_search_s'] / max(fast['line_search_s'], 1e-9):.2f}"
    )
    soft = base["default mesh, ratio 0.3"]
    seed = base["seed-sized mesh, ratio 1"]
    for case, row, what in (
        (BASELINE_ELEMENT_PSD, fast, "element-matrix / Gauss-point PSD projection"),
        (BASELINE_ELEMENT_PSD_SEED, seed, "element-matrix / Gauss-point PSD projection"),
        (BASELINE_SERIAL, fast, "serial / parallel element kernels"),
        (BASELINE_SERIAL_SEED, seed, "serial / parallel element kernels"),
        (BASELINE_EXACT, fast, "exact / projected Newton on indefinite tangents"),
        (BASELINE_EXACT_SOFT, soft, "exact / projected Newton on indefinite tangents"),
        (BASELINE_TENSOR, fast, "tensor / transition gel layout"),
        (BASELINE_TENSOR_SOFT, soft, "tensor / transition gel layout"),
        (BASELINE_3D_NEWTON, base["3D coarse mesh, ratio 1"],
         "Newton without / with tail chords, Krylov steps and predicted convexification"),
    ):  # fmt: skip
        other = base[case]
        print(
            f"{row['case']}, {what}: wall "
            f"{other['wall_time_s'] / max(row['wall_time_s'], 1e-9):.2f}, Newton iterations "
            f"{other['newton_iterations']} / {row['newton_iterations']}, nodes "
            f"{other['n_nodes']} / {row['n_nodes']}, lambda_d change "
            f"{100 * (row['lambda_d'] / other['lambda_d'] - 1):+.3f} %"
        )
    for row in (fast, seed):
        share = row["linear_solve_s"] / max(row["wall_time_s"], 1e-9)
        print(
            f"share of the {row['case']} solve in the linear solver (PARDISO): {100 * share:.0f} %"
        )
    save("latest.json", {"rows": rows})


if __name__ == "__main__":
    main()
