"""The spherical cap in 3D against the axisymmetric cap: which mesh carries the error.

Usage:

- ``python studies/hex3d_cap.py axisymmetric GEL_RADIUS REFINEMENT [--out FILE]``: the
  axisymmetric cap (default mesh at ``mesh.refinement``) on a gel disc of that radius;
- ``python studies/hex3d_cap.py 3d CORE SHELL GEL_SIZE GEL_NEAR_DEPTH [GEL_NEAR_RADIUS]
  [--out FILE]``:
  the 3D quarter cap on the default 3D mesh with its cell's core and shell elements
  and its gel's fine size, fine box depth and fine box radius replaced (the default:
  8 4 0.0625 0.125 1).

Both: the cap of h0 = 0.3 (``geometry.cell_height``), E_cell/E_gel = 1, bonded, the
comparison's gel (3 D0 thick; the 3D box's half-width 10 D0), pressed by 0.5 D0: the
gel lands on the glass around the cell, so the squeezed gel's pressure depends on its
extent, and the disc of the box's area (radius 20 / sqrt(pi) = 11.28 D0) is the
like-for-like axisymmetric reference. One JSON line per solve, appended to FILE
(docs/data/hex3d_cap.jsonl holds the runs of docs/3d.md). A 3D solve takes 10-40 min
on one thread.
"""

from __future__ import annotations

import argparse
import dataclasses

from _hex3d_record import append_record, solve_record

from confiner import Config

#: The cap and the comparison's gel.
CAP = {"geometry.cell_height": 0.3, "geometry.gel_height": 3.0, "geometry.gel_radius": 10.0}


def main() -> None:
    """Solve one axisymmetric or 3D cap and append its record."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("kinematics", choices=("axisymmetric", "3d"))
    parser.add_argument("numbers", nargs="+", type=float)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    if args.kinematics == "axisymmetric":
        radius, refinement = args.numbers
        config = Config().with_updates(
            {**CAP, "geometry.gel_radius": radius, "mesh.refinement": refinement}
        )
        record = solve_record(
            config, case="cap", kinematics="axisymmetric", gel_radius=radius,
            refinement=refinement,
        )  # fmt: skip
    else:
        import confiner.mesh._confiner_mesh3d as mesh3d

        core, shell, gel_size, depth, *rest = args.numbers
        near_radius = rest[0] if rest else mesh3d.MESH_PRESETS_3D["default"].gel_near_radius
        spec = dataclasses.replace(
            mesh3d.MESH_PRESETS_3D["default"],
            cell_core=int(core), cell_shell=int(shell), gel_size=gel_size,
            gel_near_depth=depth, gel_near_radius=near_radius,
        )  # fmt: skip
        mesh3d.MESH_PRESETS_3D["coarse"] = spec  # this process's "coarse": the probe's mesh
        config = Config().with_updates({**CAP, "model.kinematics": "3d", "mesh.preset": "coarse"})
        record = solve_record(
            config, case="cap", kinematics="3d", cell=f"{int(core)}/{int(shell)}",
            gel_size=gel_size, gel_near_depth=depth, gel_near_radius=near_radius,
        )  # fmt: skip
    append_record(record, args.out)


if __name__ == "__main__":
    main()
