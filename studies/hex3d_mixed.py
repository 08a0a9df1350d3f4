"""The mixed formulation in 3D against the axisymmetric one (issue 17).

Usage: ``python studies/hex3d_mixed.py > docs/data/hex3d_mixed.jsonl``. The attached
bonded hemisphere at E_cell/E_gel = 1, nu = 0.499 in cell and gel, under a gel 3 D0
thick (axisymmetric radius / 3D box half-width 10 D0) pressed by 0.5 D0: the
axisymmetric model (default mesh) and the 3D quarter model (coarse mesh), each with the
mixed and the displacement formulation. One JSON line per solve.
"""

from __future__ import annotations

from _hex3d_record import append_record, solve_record

from confiner import Config


def main() -> None:
    """Solve the four cases, one JSON line each."""
    base = {
        "cell.modulus_ratio": 1.0,
        "geometry.gel_height": 3.0,
        "geometry.gel_radius": 10.0,
        "cell.nu": 0.499,
        "gel.nu": 0.499,
    }
    for kin, preset in (("axisymmetric", "default"), ("3d", "coarse")):
        for fm in ("mixed", "displacement"):
            config = Config().with_updates(
                {
                    **base,
                    "model.kinematics": kin,
                    "mesh.preset": preset,
                    "mesh.gel_layout": "tensor",  # the layout of its records
                    "cell.formulation": fm,
                    "gel.formulation": fm,
                }
            )
            append_record(solve_record(config, kinematics=kin, preset=preset, formulation=fm), None)


if __name__ == "__main__":
    main()
