"""The 3D quarter model against the axisymmetric model (issue 17, the seed's question).

Usage: ``python studies/hex3d_vs_axisym.py [--ratios 1 10 0.3 0.1] [--presets coarse
default] [--layout transition] [--out docs/data/hex3d_vs_axisym.jsonl]`` (a preset
``name@r`` is that preset at ``mesh.refinement = r``, e.g. ``coarse@0.5``; ``--layout``
the 3D gel's ``mesh.gel_layout``, recorded as ``gel_layout``: records without it are
the tensor layout's, confiner 0.3's first 3D table; ``cell`` and ``gel_size`` the 3D
mesh the preset stood for, as the presets change: a rerun solves a preset again when
its mesh has changed; ``glass`` what the glass holds of the 3D cell, ``GLASS``: records
without it held its nodes). The attached bonded hemisphere
under a gel of height 3 D0, free sides, pressed by 0.5 D0: in 3D a square gel box of
half-width 10 D0 (quarter model), in 2D a cylinder of radius 10 and 11.28 D0 (the
box's area; the two 2D radii bracket the box, and differ by 1e-4 in lambda_d). One
JSON line per solve, appended as it finishes (a rerun skips the cases on file).

``--cell CORE/SHELL`` solves the 3D model only, on a study cell of that many core and
shell elements under the default preset's gel (recorded as the preset ``study
(C/S split cell)``), with ``--set KEY=VALUE`` settings of its own (recorded with
``.`` as ``_``), e.g. ``--cell 12/5 --ratios 0.1 --set contact.ramp_penalty=1``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from _hex3d_record import append_record, solve_record

GEL_HEIGHT, HALF_WIDTH, AREA_RADIUS = 3.0, 10.0, 11.28

#: What the glass holds of the 3D cell, by ``contact.glass`` (the records' ``glass``).
GLASS = {"edges": "control points", "nodes": "nodes"}


def case(
    kinematics: str, ratio: float, preset: str, radius: float, layout: str = "transition"
) -> dict[str, object]:
    from confiner import Config

    name, _, refinement = preset.partition("@")  # "coarse@0.5": a preset at a refinement
    config = Config().with_updates(
        {
            "model.kinematics": kinematics,
            "cell.modulus_ratio": ratio,
            "mesh.preset": name,
            "mesh.refinement": float(refinement or 1.0),
            "geometry.gel_height": GEL_HEIGHT,
            "geometry.gel_radius": radius,
            "mesh.gel_layout": layout,
        }
    )
    fields = {"kinematics": kinematics, "modulus_ratio": ratio, "preset": preset}
    fields["gel_radius"] = radius
    if kinematics == "3d":
        fields["gel_layout"] = layout
        fields["cell"], fields["gel_size"] = mesh_of(preset, layout)
        fields["glass"] = GLASS[config.contact.glass]
    return solve_record(config, **fields)


def mesh_of(preset: str, layout: str) -> tuple[str, float]:
    """The 3D mesh a preset (``name@r``) stands for now: "core/shell" and the gel's
    element size at the cell (recorded, as the presets change between versions);
    "8/4 split" is the cell with its bonded rim's corner split (``rim_split``)."""
    from confiner.mesh import MESH_PRESETS_3D, TENSOR_PRESETS_3D

    name, _, refinement = preset.partition("@")
    spec = (TENSOR_PRESETS_3D if layout == "tensor" else MESH_PRESETS_3D)[name]
    spec = spec.refined(float(refinement or 1.0))
    split = " split" if spec.rim_split else ""
    return f"{spec.cell_core}/{spec.cell_shell}{split}", spec.gel_size


def _layout(record: dict[str, object]) -> str:
    return str(record.get("gel_layout", "tensor"))


def _mesh(record: dict[str, object]) -> str:
    """The 3D mesh's label: preset (cell, gel size), the glass where recorded."""
    glass = f"; glass: {record['glass']}" if "glass" in record else ""
    return f"{record['preset']} ({record['cell']}, {record['gel_size']:g}{glass})"


def table(records: list[dict[str, object]]) -> str:
    """The comparison as a markdown table: per ratio the 2D band and each 3D mesh."""
    rows = [
        "| E_cell/E_gel | 2D lambda_d (R = 10 .. 11.28) | 3D gel | 3D mesh | DOF | 3D lambda_d | "
        "3D - 2D | (lambda_d - 1) 3D / 2D | 3D height (2D) | penetration | status | Newton | "
        "wall |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    ratios = sorted({float(r["modulus_ratio"]) for r in records}, reverse=True)  # type: ignore[arg-type]
    for ratio in ratios:
        ref = [
            r for r in records if r["kinematics"] == "axisymmetric" and r["modulus_ratio"] == ratio
        ]
        if len(ref) < 2:
            continue
        lo, hi = sorted(float(r["lambda_d"]) for r in ref)  # type: ignore[arg-type]
        h2 = float(ref[0]["height"])  # type: ignore[arg-type]
        three = [r for r in records if r["kinematics"] == "3d" and r["modulus_ratio"] == ratio]
        for r in sorted(three, key=lambda rec: (_layout(rec), int(rec["n_dofs"]))):  # type: ignore[call-overload]
            lam = float(r["lambda_d"])  # type: ignore[arg-type]
            mid = 0.5 * (lo + hi)
            if r["status"] == "failed":  # its last state is not the full travel's
                rows.append(
                    f"| {ratio:g} | {lo:.5f} .. {hi:.5f} | {_layout(r)} | "
                    f"{_mesh(r)} | {r['n_dofs']} | "
                    f"- | - | - | - | - | failed: {r['reason']} | {r['newton_iterations']} | "
                    f"{float(r['wall_s']):.0f} s |"  # type: ignore[arg-type]
                )
                continue
            rows.append(
                f"| {ratio:g} | {lo:.5f} .. {hi:.5f} | {_layout(r)} | "
                f"{_mesh(r)} | {r['n_dofs']} | "
                f"{lam:.5f} | {100 * (lam - mid) / mid:+.2f} % | {(lam - 1) / (mid - 1):.3f} | "
                f"{float(r['height']):.4f} "  # type: ignore[arg-type]
                f"({h2:.4f}) | {float(r['max_penetration']):.1e} | {r['status']} | "  # type: ignore[arg-type]
                f"{r['newton_iterations']} | "
                f"{float(r['wall_s']):.0f} s |"  # type: ignore[arg-type]
            )
    return "\n".join(rows)


def study_cell_case(ratio: float, cell: str, extra: dict[str, object]) -> dict[str, object]:
    """The 3D model on the default preset's gel with a study cell ``"CORE/SHELL"``."""
    import dataclasses

    from confiner import Config
    from confiner.mesh import _confiner_mesh3d

    core, shell = (int(n) for n in cell.split("/"))
    presets = _confiner_mesh3d.MESH_PRESETS_3D
    saved = presets["fine"]
    presets["fine"] = dataclasses.replace(presets["default"], cell_core=core, cell_shell=shell)
    try:
        config = Config().with_updates(
            {
                "model.kinematics": "3d",
                "cell.modulus_ratio": ratio,
                "mesh.preset": "fine",
                "geometry.gel_height": GEL_HEIGHT,
                "geometry.gel_radius": HALF_WIDTH,
                "mesh.gel_layout": "transition",
                **extra,
            }
        )
        label, gel = mesh_of("fine", "transition")
        fields: dict[str, object] = {
            "kinematics": "3d",
            "modulus_ratio": ratio,
            "preset": f"study ({label} cell)",
            "gel_radius": HALF_WIDTH,
            "gel_layout": "transition",
            "cell": label,
            "gel_size": gel,
            "glass": GLASS[config.contact.glass],
            **{k.replace(".", "_"): v for k, v in extra.items()},
        }
        return solve_record(config, **fields)
    finally:
        presets["fine"] = saved


def _setting(text: str) -> tuple[str, object]:
    key, _, value = text.partition("=")
    try:
        return key, float(value)
    except ValueError:
        return key, value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--ratios", type=float, nargs="+", default=[1.0, 10.0, 0.3, 0.1])
    parser.add_argument("--presets", nargs="+", default=["coarse", "default"])
    parser.add_argument("--out", default="docs/data/hex3d_vs_axisym.jsonl")
    parser.add_argument("--layout", default="transition", choices=["transition", "tensor"])
    parser.add_argument("--table", action="store_true", help="print the markdown table only")
    parser.add_argument("--cell", metavar="CORE/SHELL", help="a study cell, 3D only")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args()
    out = Path(args.out)
    if args.table:
        print(table([json.loads(line) for line in out.read_text().splitlines()]))
        return
    if args.cell:
        extra = dict(_setting(text) for text in args.set)
        for ratio in args.ratios:
            append_record(study_cell_case(ratio, args.cell, extra), out)
        return
    done = set()
    if out.exists():
        for line in out.read_text().splitlines():
            rec = json.loads(line)
            layout = _layout(rec) if rec["kinematics"] == "3d" else "transition"
            mesh = (rec["cell"], rec["gel_size"]) if rec["kinematics"] == "3d" else None
            done.add(
                (rec["kinematics"], rec["modulus_ratio"], rec["preset"], rec["gel_radius"], layout,
                 mesh)
            )  # fmt: skip
    todo = []
    for ratio in args.ratios:
        todo += [("axisymmetric", ratio, "default", HALF_WIDTH, "transition")]
        todo += [("axisymmetric", ratio, "default", AREA_RADIUS, "transition")]
        todo += [("3d", ratio, preset, HALF_WIDTH, args.layout) for preset in args.presets]
    for key in todo:
        mesh = mesh_of(key[2], key[4]) if key[0] == "3d" else None
        if (*key, mesh) in done:
            continue
        append_record(case(*key), out)


if __name__ == "__main__":
    main()
