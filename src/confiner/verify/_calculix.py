"""CalculiX cross-check: the same mesh, materials, contacts and load in ``ccx``.

The confiner mesh is written as CAX8 (axisymmetric) or CPE8 (plane strain)
elements: the quad9 centre node is dropped, the other eight keep their order
(VTK and Abaqus order agree). The glass is a thin fixed block under both bodies.
Contact is CalculiX's frictionless penalty surface-to-surface contact (gel bottom
-> cell, cell -> glass, gel -> glass). The material is CalculiX's
``*HYPERELASTIC, NEO HOOKE``, W = C10 (I1_bar - 3) + (J - 1)^2 / D1, with
C10 = mu / 2 and D1 = 2 / K (K = lambda + 2 mu / 3): the same small-strain moduli
as the seed's law, a different volumetric term and an isochoric I1 (the
difference is quantified in docs/verification.md). Results are read back from
the ``.dat`` file (``*NODE PRINT``) and measured with confiner's own operators.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from confiner.config import Config
from confiner.materials import lame_parameters
from confiner.model import build_model
from confiner.results import cell_height, lateral_diameter

Array = NDArray[np.float64]

# Corner pairs of each quad8 face (S1..S4), in element-local node numbers.
_FACES = ((0, 1), (1, 2), (2, 3), (3, 0))


def ccx_available() -> bool:
    """Whether the CalculiX solver ``ccx`` is on the PATH."""
    return shutil.which("ccx") is not None


def _faces(cells: NDArray[np.int64], edges: NDArray[np.int64]) -> list[tuple[int, int]]:
    """(element index, face number 1-4) of every boundary edge (corner, mid, corner)."""
    lookup: dict[frozenset[int], tuple[int, int]] = {}
    for e, c in enumerate(cells):
        for f, (a, b) in enumerate(_FACES):
            lookup[frozenset((int(c[a]), int(c[b])))] = (e, f + 1)
    return [lookup[frozenset((int(a), int(b)))] for a, _, b in edges]


def _material(name: str, youngs: float, nu: float) -> str:
    mu, lam = lame_parameters(youngs, nu)
    bulk = lam + 2.0 * mu / 3.0
    return f"*MATERIAL, NAME={name}\n*HYPERELASTIC, NEO HOOKE\n{mu / 2:.10g}, {2.0 / bulk:.10g}\n"


def write_calculix_input(config: Config, path: Path, penalty: float = 100.0) -> dict[str, object]:
    """Write ``path`` (.inp) for ``config``; returns the node/edge data needed to read results.

    Parameters
    ----------
    penalty : float
        Contact stiffness (pressure per overclosure) in units of E_gel / D0.
    """
    model = build_model(config)
    mesh = model.mesh
    kin = config.model.kinematics
    etype = "CAX8" if kin == "axisymmetric" else "CPE8"
    pts = mesh.points
    n = len(pts)
    lines = ["*HEADING", f"confiner cross-check {config.digest()}", "*NODE"]
    lines += [f"{i + 1}, {x:.12g}, {y:.12g}" for i, (x, y) in enumerate(pts)]
    # Glass: a fixed block z in [-0.2, 0] under everything, 2 x 1 quad8 per D0 near the cell.
    width = config.geometry.gel_radius * 1.05
    xs = np.unique(np.concatenate([np.linspace(0, 2.0, 41), np.geomspace(2.0, width, 30)]))
    nx = len(xs)
    gx = np.concatenate([xs, 0.5 * (xs[:-1] + xs[1:])])
    glass_nodes: dict[tuple[int, int], int] = {}
    nid = n
    for row, z in enumerate((-0.2, -0.1, 0.0)):
        for k, x in enumerate(gx):
            nid += 1
            glass_nodes[(row, k)] = nid
            lines.append(f"{nid}, {x:.12g}, {z:.12g}")
    cells = [c[:8] for c in np.concatenate([mesh.cell_cells, mesh.gel_cells])]
    lines.append(f"*ELEMENT, TYPE={etype}, ELSET=CELL")
    n_cell = len(mesh.cell_cells)
    eid = 0
    for c in cells[:n_cell]:
        eid += 1
        lines.append(f"{eid}, " + ", ".join(str(int(v) + 1) for v in c))
    lines.append(f"*ELEMENT, TYPE={etype}, ELSET=GEL")
    for c in cells[n_cell:]:
        eid += 1
        lines.append(f"{eid}, " + ", ".join(str(int(v) + 1) for v in c))
    lines.append(f"*ELEMENT, TYPE={etype}, ELSET=GLASS")
    glass_first = eid + 1
    for k in range(nx - 1):
        eid += 1
        m = nx + k  # mid-side index along x
        corners = [
            glass_nodes[(0, k)],
            glass_nodes[(0, k + 1)],
            glass_nodes[(2, k + 1)],
            glass_nodes[(2, k)],
        ]
        mids = [
            glass_nodes[(0, m)],
            glass_nodes[(1, k + 1)],
            glass_nodes[(2, m)],
            glass_nodes[(1, k)],
        ]
        lines.append(f"{eid}, " + ", ".join(map(str, corners + mids)))
    used_glass = set()
    for k in range(nx - 1):
        used_glass.update({glass_nodes[(r, k)] for r in (0, 2)})
        used_glass.update({glass_nodes[(r, k + 1)] for r in (0, 2)})
        used_glass.update(
            {
                glass_nodes[(0, nx + k)],
                glass_nodes[(2, nx + k)],
                glass_nodes[(1, k)],
                glass_nodes[(1, k + 1)],
            }
        )

    def nset(name: str, ids: NDArray[np.int64] | list[int]) -> None:
        lines.append(f"*NSET, NSET={name}")
        ids = [int(i) for i in ids]
        for s in range(0, len(ids), 12):
            lines.append(", ".join(str(i) for i in ids[s : s + 12]))

    nset("CELLSURF", mesh.cell_surface + 1)
    nset("GELTOP", mesh.gel_top + 1)
    nset("AXIS", np.concatenate([mesh.cell_axis, mesh.gel_axis]) + 1)
    nset("BASE", mesh.cell_base + 1)
    nset("GLASSN", sorted(used_glass))

    def surface(name: str, faces: list[tuple[int, int]], offset: int) -> None:
        lines.append(f"*SURFACE, NAME={name}, TYPE=ELEMENT")
        lines.extend(f"{e + offset}, S{f}" for e, f in faces)

    cell_cells = mesh.cell_cells
    gel_cells = mesh.gel_cells
    surface("SCELL", _faces(cell_cells, mesh.cell_surface_edges), 1)
    surface("SGEL", _faces(gel_cells, mesh.gel_bottom_edges), 1 + n_cell)
    lines.append("*SURFACE, NAME=SGLASS, TYPE=ELEMENT")
    lines += [f"{glass_first + k}, S3" for k in range(nx - 1)]
    lines.append(_material("MCELL", config.modulus_ratio, config.cell.nu).rstrip())
    lines.append(_material("MGEL", 1.0, config.gel.nu).rstrip())
    lines.append("*MATERIAL, NAME=MGLASS\n*ELASTIC\n1e4, 0.3")  # rigid next to the gel
    lines += [
        "*SOLID SECTION, ELSET=CELL, MATERIAL=MCELL",
        "*SOLID SECTION, ELSET=GEL, MATERIAL=MGEL",
        "*SOLID SECTION, ELSET=GLASS, MATERIAL=MGLASS",
    ]
    h = 0.05
    k_pen = penalty * max(config.modulus_ratio, 1.0) / h
    for name in ("SI",):
        lines += [
            f"*SURFACE INTERACTION, NAME={name}",
            "*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR",
            f"{k_pen:.6g}",
        ]
    for slave, master in (("SGEL", "SCELL"), ("SCELL", "SGLASS"), ("SGEL", "SGLASS")):
        lines += ["*CONTACT PAIR, INTERACTION=SI, TYPE=SURFACE TO SURFACE", f"{slave}, {master}"]
    delta = config.load.displacement
    lines += [
        "*BOUNDARY",
        "GLASSN, 1, 2",
        "AXIS, 1, 1",
        "BASE, 1, 2" if config.geometry.cell_base == "bonded" else "BASE, 2, 2",
        "GELTOP, 1, 1",
        "*STEP, NLGEOM, INC=2000",
        "*STATIC",
        "0.02, 1.0, 1e-7, 0.05",
        "*BOUNDARY",
        f"GELTOP, 2, 2, {-delta:.10g}",
        "*NODE PRINT, NSET=CELLSURF",
        "U",
        "*NODE PRINT, NSET=GELTOP, TOTALS=ONLY",
        "RF",
        "*END STEP",
    ]
    path.write_text("\n".join(lines) + "\n")
    return {"model": model}


@dataclass
class CalculixResult:
    """What a CalculiX run gave, measured like confiner's results."""

    converged: bool
    message: str
    lambda_d: float
    height: float
    piston_force: float
    wall_time_s: float


def _last_block(text: str, header: str) -> list[list[float]]:
    blocks = [m.start() for m in re.finditer(re.escape(header), text)]
    if not blocks:
        return []
    rows: list[list[float]] = []
    for line in text[blocks[-1] :].splitlines()[1:]:
        parts = line.split()
        if not parts:
            if rows:
                break
            continue
        try:
            rows.append([float(p) for p in parts])
        except ValueError:
            break
    return rows


def run_calculix(
    config: Config,
    workdir: Path,
    penalty: float = 100.0,
    timeout: float = 3600.0,
    threads: int = 2,
) -> CalculixResult:
    """Write, run and read one CalculiX solve of ``config`` in ``workdir``.

    Raises ``subprocess.TimeoutExpired`` when ``ccx`` runs past ``timeout`` seconds.
    """
    workdir.mkdir(parents=True, exist_ok=True)
    inp = workdir / "confiner.inp"
    info = write_calculix_input(config, inp, penalty)
    model = info["model"]
    t0 = time.perf_counter()
    proc = subprocess.run(
        ["ccx", "-i", "confiner"],
        cwd=workdir,
        capture_output=True,
        text=True,
        timeout=timeout,
        env={"OMP_NUM_THREADS": str(threads), "PATH": "/usr/bin:/bin"},
    )
    wall = time.perf_counter() - t0
    out = proc.stdout + proc.stderr
    dat = workdir / "confiner.dat"
    text = dat.read_text() if dat.exists() else ""
    finished = "Job finished" in out and "*ERROR" not in out
    if not finished:
        errors = [ln.strip() for ln in out.splitlines() if "ERROR" in ln]
        tail = f"exit code {proc.returncode}; " + (
            errors[-1] if errors else " ".join(out.strip().splitlines()[-3:])
        )
        nan = float("nan")
        return CalculixResult(False, f"ccx did not finish: {tail}", nan, nan, nan, wall)
    return read_calculix(model, text, wall)


def read_calculix(model: object, text: str, wall: float = float("nan")) -> CalculixResult:
    """Measure a finished run's ``.dat`` text (last increment) with confiner's operators."""
    nan = float("nan")
    disp = _last_block(text, "displacements (vx,vy,vz) for set CELLSURF")
    forces = _last_block(text, "total force (fx,fy,fz) for set GELTOP")
    u = np.zeros(2 * model.mesh.n_points)  # type: ignore[attr-defined]
    for row in disp:
        node = int(row[0]) - 1
        u[2 * node], u[2 * node + 1] = row[1], row[2]
    x = model.problem.positions(u)  # type: ignore[attr-defined]
    edges = model.mesh.cell_surface_edges  # type: ignore[attr-defined]
    fz = -forces[-1][1] if forces else nan
    if model.config.model.kinematics == "axisymmetric":  # type: ignore[attr-defined]
        # CalculiX expands CAX elements into a 2-degree wedge and reports its forces.
        fz *= 180.0
    return CalculixResult(
        True, "converged", lateral_diameter(x, edges), cell_height(x, edges), fz, wall
    )
