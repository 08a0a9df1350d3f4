"""The unit cell of a square array of cells in 3D against the axisymmetric unit cell.

Usage: ``python studies/hex3d_unit_cell.py [--spacings 1.5 2 3 5]
[--out docs/data/hex3d_unit_cell.jsonl]``. The attached bonded hemisphere, E_cell/E_gel
= 1, under a gel 3 D0 thick pressed by 0.25 D0 (at 0.5 D0 the gel of a dense culture
has no room left between the cells: the piston would sweep more volume than the gaps
hold), cells at centre distance ``spacing`` D0
(``geometry.cell_spacing``): in 3D the quarter model with symmetry planes at spacing / 2
(coarse mesh), in 2D the cylinder of the same area (default mesh). One JSON line each.
"""

from __future__ import annotations

import argparse

from _hex3d_record import append_record, solve_record

TRAVEL = 0.25


def main() -> None:
    from confiner import Config

    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--spacings", type=float, nargs="+", default=[1.5, 2.0, 3.0, 5.0])
    parser.add_argument("--out", default="docs/data/hex3d_unit_cell.jsonl")
    args = parser.parse_args()
    for spacing in args.spacings:
        for kinematics, preset in (("axisymmetric", "default"), ("3d", "coarse")):
            config = Config().with_updates(
                {
                    "model.kinematics": kinematics,
                    "mesh.preset": preset,
                    "mesh.gel_layout": "tensor",  # the layout of its records
                    "cell.modulus_ratio": 1.0,
                    "geometry.gel_height": 3.0,
                    "geometry.cell_spacing": spacing,
                    "load.displacement": TRAVEL,
                }
            )
            record = solve_record(
                config, spacing=spacing, travel=TRAVEL, kinematics=kinematics, preset=preset
            )
            append_record(record, args.out)


if __name__ == "__main__":
    main()
