"""The cortex-shell cell and the resting sphere in 3D against the axisymmetric model.

Usage: ``python studies/hex3d_cortex_sphere.py CASE PRESET [REFINEMENT] [--out FILE]``,
CASE one of :data:`CASES` (the elongated cell in 3D alone). The comparison's gel
(3 D0 thick; axisymmetric radius / 3D box half-width 10 D0) pressed by 0.5 D0 over
unit time (the default ramp): the axisymmetric model (default mesh, at the same
``mesh.refinement``) and the 3D quarter model on PRESET; one JSON line per solve,
appended to FILE (docs/data/hex3d_cortex_sphere.jsonl holds the runs of docs/3d.md).
The default 3D mesh takes ~25 min for the cortex on one thread beside another solve.
"""

from __future__ import annotations

import argparse
from typing import Any

from _hex3d_record import append_record, solve_record

from confiner import Config

#: The cases, by name: the configuration keys of each.
CASES: dict[str, dict[str, Any]] = {
    "cortex": {"cell.model": "cortex_shell"},
    "cortex_sphere": {"cell.model": "cortex_shell", "geometry.cell_shape": "suspended_sphere"},
    "cortex_sphere_fluid": {
        "cell.model": "cortex_shell",
        "cell.interior": "fluid",
        "geometry.cell_shape": "suspended_sphere",
    },
    "sphere": {"geometry.cell_shape": "suspended_sphere"},
    "cortex_cap": {"cell.model": "cortex_shell", "geometry.cell_height": 0.3},
    "cortex_elongated": {"cell.model": "cortex_shell", "geometry.cell_aspect": 2.0},
    "cortex_elongated_1.5": {"cell.model": "cortex_shell", "geometry.cell_aspect": 1.5},
}

#: Cases the axisymmetric model cannot describe (3D only).
THREE_D_ONLY = frozenset({"cortex_elongated", "cortex_elongated_1.5"})


def main() -> None:
    """Solve the case axisymmetric and in 3D, one JSON line each."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", choices=sorted(CASES))
    parser.add_argument("preset", choices=("coarse", "default", "fine"))
    parser.add_argument("refinement", nargs="?", type=float, default=1.0)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    base = {
        **CASES[args.case],
        "geometry.gel_height": 3.0,
        "geometry.gel_radius": 10.0,
        "mesh.refinement": args.refinement,
    }
    runs = [("axisymmetric", "default"), ("3d", args.preset)]
    if args.case in THREE_D_ONLY:
        runs = runs[1:]
    for kin, preset in runs:
        config = Config().with_updates({**base, "model.kinematics": kin, "mesh.preset": preset})
        record = solve_record(
            config, case=args.case, kinematics=kin, preset=preset, refinement=args.refinement
        )
        append_record(record, args.out)


if __name__ == "__main__":
    main()
