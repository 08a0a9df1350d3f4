"""Range scan: one forward solve per case, JSON lines to stdout.

Usage: ``python studies/range_scan.py "cell.modulus_ratio=0.1,model.kinematics=plane_strain" ...``
(each argument is a comma-separated list of ``key=value`` overrides). Without
arguments it runs the cases of docs/data/range.md on the small model.
"""

from __future__ import annotations

import json
import sys

from confiner import Config, simulate
from confiner.config import parse_assignments

SMALL = "mesh.preset=coarse,geometry.gel_radius=10,geometry.gel_height=10"
DEFAULT_CASES = [
    *(f"{SMALL},cell.modulus_ratio={r}" for r in (100, 10, 1, 0.3, 0.1, 0.03, 0.01)),
    *(f"{SMALL},model.kinematics=plane_strain,cell.modulus_ratio={r}" for r in (1, 0.1, 0.01)),
    f"{SMALL},geometry.cell_base=sliding,cell.modulus_ratio=0.1",
    f"{SMALL},cell.nu=0.3,gel.nu=0.3,cell.modulus_ratio=0.1",
    f"{SMALL},cell.nu=0.499,gel.nu=0.499,cell.modulus_ratio=0.1",
]


def main(cases: list[str]) -> None:
    for case in cases or DEFAULT_CASES:
        r = simulate(Config().with_updates(parse_assignments(case.split(","))))
        row = {
            "case": case,
            "status": r.status,
            "reason": r.reason,
            "lambda_d": r.lambda_d,
            "height": r.height,
            "cr": r.contact_radius,
            "F": r.piston_force,
            "P": r.piston_pressure,
            "delta": r.displacement,
            "V": r.volume_ratio,
            "E": r.energy,
            "minJ": r.min_jacobian,
            "pen": r.max_penetration,
            "it": r.newton_iterations,
            "t": round(r.wall_time_s, 1),
            "nodes": r.n_nodes,
        }
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
