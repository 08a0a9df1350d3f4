"""Soft-soft Hertz split and the finite-layer correction (verification.md 5.6, 5.7).

Both use the sliding-base hemisphere (half of a sphere between two plates) under a
small piston travel, on a mesh refined at the pole for this study only: the Hertz
contact radius a = sqrt(R delta) = 0.05 D0 at delta/R = 0.01 spans ~4 gel elements.

* Soft-soft (5.6): cell and gel both compliant, nu = 0.49, piston travel delta = 0.01 R.
  The travel is the sum of the cell's compression (measured at its base, the
  sphere's symmetry plane) and the gel's indentation (relative to the piston, the
  far field of a gel 2 D0 thick: h/a = 40). Hertz: F = 4/3 E* sqrt(R) delta^1.5 with
  1/E* = (1 - nu^2) (1/E_cell + 1/E_gel), and the cell takes the share
  delta_cell/delta = E*(1 - nu^2)/E_cell: 0.5 for equal moduli, 0.909 for a gel 10x stiffer.
* Finite layer (5.7): a nearly rigid cell (1000 x the gel) indents a gel layer of
  thickness h bonded to the piston, chi = sqrt(R delta)/h = 0.2, nu = 0.49:
  F / F_Hertz = 1.2774 (Dimitriadis et al. 2002, bonded layer).

Tolerances are verification.md's 5 %: a finite sphere is a few % stiffer than
Hertz at 1 % compression (test_hertz.py: F/F_H = 1.043 at d/R = 0.01), and the
mesh resolves the contact with ~4 elements. Measured on this mesh refined 1x / 1.5x /
2x (6k / 14k / 24k nodes): soft-soft F/F_H 1.026 / 1.025 / 1.029 (equal moduli) and
1.034 / 1.031 / 1.035 (gel 10x), delta_cell/delta 0.4996 / 0.4971 / 0.4966 and
0.9057 / 0.9078 / 0.9078; finite layer 1.2851 / 1.2817 / 1.2806. So the mesh moves
the figures by < 0.5 %, well inside the tolerance; what remains is the finite
sphere (soft-soft) and the truncated series of the reference (layer).
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config, simulate
from confiner.mesh import MESH_PRESETS, MeshSpec

R, NU = 0.5, 0.49
DELTA = 0.01 * R
POLE_REFINED = MeshSpec(cell_core=12, cell_shell=6, gel_size=0.0125, gel_near_radius=0.3,
                        gel_near_depth=0.15, gel_growth=1.3, gel_max_size=0.5)  # fmt: skip


def _run(monkeypatch, ratio: float, gel_height: float, gel_radius: float):
    monkeypatch.setitem(MESH_PRESETS, "fine", POLE_REFINED)
    cfg = Config().with_updates({
        "mesh.preset": "fine", "geometry.gel_height": gel_height,
        "geometry.gel_radius": gel_radius, "geometry.cell_base": "sliding",
        "cell.modulus_ratio": ratio, "cell.nu": NU, "gel.nu": NU,
        "load.displacement": DELTA, "solver.initial_step": 0.5, "solver.max_step": 0.5,
    })  # fmt: skip
    r = simulate(cfg)
    assert r.converged, r.reason
    return r


@pytest.mark.parametrize(("gel_over_cell", "share"), [(1.0, 0.5), (10.0, 10.0 / 11.0)])
def test_soft_soft_force_and_deflection_split(monkeypatch, record, gel_over_cell, share):
    ratio = 1.0 / gel_over_cell  # E_cell / E_gel
    r = _run(monkeypatch, ratio, gel_height=2.0, gel_radius=2.0)
    e_star = 1.0 / ((1 - NU**2) * (1.0 / ratio + 1.0))
    f_hertz = 4.0 / 3.0 * e_star * np.sqrt(R) * DELTA**1.5
    cell_share = (R - r.height) / DELTA
    record(
        f"soft-soft Hertz, E_gel/E_cell = {gel_over_cell:g}, delta/R = 0.01",
        f"F/F_Hertz {r.piston_force / f_hertz:.4f}, delta_cell/delta {cell_share:.4f}",
        f"F with E*; delta_cell/delta = {share:.4f}",
        "5 %",
        "finite sphere a few % stiffer than Hertz; ~4 elements across the contact",
    )
    assert r.piston_force == pytest.approx(f_hertz, rel=0.05)
    assert cell_share == pytest.approx(share, rel=0.05)


def test_finite_layer_correction(monkeypatch, record):
    chi = 0.2
    h = np.sqrt(R * DELTA) / chi
    r = _run(monkeypatch, 1e3, gel_height=h, gel_radius=2.0)
    indentation = DELTA - (R - r.height)  # the nearly rigid cell gives ~1e-3 of it
    f_hertz = 4.0 / 3.0 * 1.0 / (1 - NU**2) * np.sqrt(R) * indentation**1.5
    ratio = r.piston_force / f_hertz
    record(
        "finite layer: rigid sphere on a bonded gel layer, chi = 0.2, nu = 0.49",
        f"F/F_Hertz {ratio:.4f}",
        "1.2774 (Dimitriadis et al. 2002, bonded)",
        "5 %",
        "verification.md 5.7; series truncation and mesh",
    )
    assert ratio == pytest.approx(1.2774, rel=0.05)
