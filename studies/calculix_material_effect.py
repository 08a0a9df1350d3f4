"""How much of the CalculiX difference is the material law?

Solves the small model with confiner twice: with the seed's neo-Hooke (eq. 5) and
with CalculiX's (isochoric I1, (J - 1)^2 / D1; same small-strain moduli), swapping
the material of both bodies after the model is built. Prints JSON lines; compare
with docs/data/calculix_runs.jsonl.
Usage: ``PYTHONPATH=. python studies/calculix_material_effect.py [ratio ...]``.
"""

from __future__ import annotations

import json
import sys

from confiner.materials import IsochoricNeoHooke
from confiner.model import build_model, solver_settings
from confiner.results import lateral_diameter
from confiner.solver import make_linear_solver, ramp
from tests.conftest import small_config


def solve(ratio: float, law: str) -> dict[str, float | str]:
    config = small_config(**{"cell.modulus_ratio": ratio})
    model = build_model(config)
    if law == "calculix":
        model.cell.material = IsochoricNeoHooke.from_youngs(ratio, config.cell.nu)
        model.gel.material = IsochoricNeoHooke.from_youngs(1.0, config.gel.nu)
    newton, stepping = solver_settings(config)
    res = ramp(model.problem, config.load.displacement, make_linear_solver(), newton, stepping)
    u = model.problem.displacement(res.q, res.load)
    lam = lateral_diameter(model.problem.positions(u), model.mesh.cell_surface_edges)
    _, f_int = model.problem.gradient(u)
    return {
        "ratio": ratio,
        "law": law,
        "status": res.reason,
        "lambda_d": lam,
        "piston_force": model.problem.piston_force(f_int),
    }


if __name__ == "__main__":
    for r in [float(v) for v in sys.argv[1:]] or [1.0, 10.0]:
        for law in ("seed", "calculix"):
            print(json.dumps(solve(r, law)), flush=True)
