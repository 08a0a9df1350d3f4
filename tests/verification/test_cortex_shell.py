"""The cortex shell on a free sphere: Laplace's law and the pressurised thin shell.

- Tension: a free sphere of one law with the surface energy T A(u) on its outer
  surface stays round and carries the uniform pressure 2T/R (R its current radius;
  Laplace), measured as the interior's mean pressure (the virial of its nodal forces).
- Shell: the cortex alone (neo-Hooke, nu = 0.4999, mixed formulation), inflated by a
  cavity pressure p (energy -p V on the cortex's inner wall, the enclosed-volume code),
  against the exact incompressible thick-shell solution (FE error) and the thin
  membrane p = (2 mu t / R)(1/lambda - 1/lambda^7) at the mid-surface (the thickness
  error); at small strain against u = p R^2 (1 - nu) / (2 E t) and Lamé's thick sphere
  (nu = 0.3), the thin formula's error falling as O(t/R).
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem import Axisymmetric, CavityPressure, SurfaceTension
from confiner.fem._enclosed_volume import EnclosedVolume, closed_boundary_edges
from confiner.fem._volume_penalty import VolumePenalty
from confiner.materials import NeoHooke, NewtonianFluid
from confiner.model._cortex import interior_pressure
from tests.verification._free_sphere import (
    equator_node,
    equilibrium,
    free_sphere,
    radius,
    sphere_with_cortex,
    surface_edges,
)


def test_tension_pressurises_a_free_sphere_by_laplaces_law(record) -> None:
    T = 0.05
    cell, parts = sphere_with_cortex(0.013)
    law = NeoHooke.from_youngs(1.0, 0.49)
    tension = SurfaceTension(cell.points, surface_edges(cell), Axisymmetric(), T)
    problem, bodies = free_sphere(
        cell,
        [
            (cell.cells[parts["cortex"]], law, "displacement"),
            (cell.cells[parts["interior"]], law, "displacement"),
        ],
        [tension],
    )
    u = equilibrium(problem)
    radii = [radius(cell, u, node) for node in cell.surface]
    R = float(np.mean(radii))
    assert R < 0.5  # it shrank: the interior is compressible (nu = 0.49)
    assert max(radii) - min(radii) < 1e-5 * R  # round (1.6e-6: mid vs end nodes of the arcs)
    p = interior_pressure({"interior": bodies[1]}, [tension], cell.points, u)
    error = abs(p / (2 * T / R) - 1)
    record(
        "cortex tension: free sphere's interior pressure vs 2T/R (coarse)",
        f"{error:.1e}",
        "Laplace 2T/R",
        "1e-5",
        "quadratic arcs (area to 3e-6)",
    )
    assert error < 1e-5


def _inflate(thickness: float, pressures, nu: float, formulation: str):
    """(p, inner radius a, outer radius b) at each pressure, ramped in order."""
    cell, parts = sphere_with_cortex(thickness)
    wall = closed_boundary_edges(cell.cells[parts["interior"]])
    cavity = CavityPressure(EnclosedVolume(cell.points, wall, Axisymmetric()), 0.0)
    law = NeoHooke.from_youngs(1.0, nu)
    problem, _ = free_sphere(cell, [(cell.cells[parts["cortex"]], law, formulation)], [cavity])
    inner, outer = equator_node(cell, np.unique(wall)), equator_node(cell, cell.surface)
    q, out = None, []
    for p in pressures:
        cavity.pressure = p
        u = equilibrium(problem, q)
        q = u[problem.free_dofs]
        out.append((p, radius(cell, u, inner), radius(cell, u, outer)))
    return out


def _thick_incompressible(a: float, A: float, B: float, mu: float) -> float:
    """Exact pressure of an incompressible neo-Hooke sphere A..B inflated to inner radius a:
    p = 2 mu [(1/l_b - 1/l_a) + (1/l_b^4 - 1/l_a^4)/4], l = r/R, b^3 = B^3 + a^3 - A^3."""
    b = (B**3 + a**3 - A**3) ** (1 / 3)
    la, lb = a / A, b / B
    return 2 * mu * ((1 / lb - 1 / la) + 0.25 * (1 / lb**4 - 1 / la**4))


@pytest.mark.parametrize("t", [0.005, 0.013, 0.05])
def test_inflated_cortex_against_thick_shell_and_membrane_theory(t, record) -> None:
    nu = 0.4999
    mu = 1.0 / (2 * (1 + nu))
    A, B = 0.5 - t, 0.5
    R = 0.5 * (A + B)
    # The membrane's pressure maximum is at lambda = 7^(1/6) = 1.38, p ~ 0.83 t here.
    fem_errors, membrane_errors = [], []
    for p, a, b in _inflate(t, [0.1 * t, 0.3 * t, 0.5 * t, 0.7 * t], nu, "mixed"):
        fem_errors.append(abs(p / _thick_incompressible(a, A, B, mu) - 1))
        lam = 0.5 * (a + b) / R
        membrane_errors.append(abs(p / (2 * mu * t / R * (1 / lam - 1 / lam**7)) - 1))
    stretch = a / A
    record(
        f"cortex shell t = {t}: FE vs exact thick incompressible sphere",
        f"{max(fem_errors):.1e}",
        f"closed form, lambda up to {stretch:.3f}",
        "4e-4",
        "nu = 0.4999: mu / K = 2e-4",
    )
    record(
        f"cortex shell t = {t}: FE vs thin membrane (mid-surface)",
        f"{max(membrane_errors):.1e}",
        "(2 mu t/R)(1/l - 1/l^7)",
        "1e-3",
        "thickness error O((t/R)^2) at the mid-surface",
    )
    assert stretch > 1.15
    assert max(fem_errors) < 4e-4
    assert max(membrane_errors) < 1e-3


def test_small_strain_shell_and_the_thickness_error() -> None:
    """nu = 0.3: the FE against Lamé's thick sphere; the thin formula's error is O(t/R)."""
    nu, thin_errors, ratios = 0.3, [], []
    for t in (0.005, 0.013, 0.05):
        p = 1e-6 * t
        ((_, a, b),) = _inflate(t, [p], nu, "displacement")
        A, B = 0.5 - t, 0.5
        # Lamé: u(r) = p A^3 / (E (B^3 - A^3)) [(1 - 2 nu) r + (1 + nu) B^3 / (2 r^2)].
        lame = p * A**3 / (B**3 - A**3)
        u_a = lame * ((1 - 2 * nu) * A + (1 + nu) * B**3 / (2 * A**2))
        u_b = lame * ((1 - 2 * nu) * B + (1 + nu) * B / 2)
        assert a - A == pytest.approx(u_a, rel=2e-4)  # linearised FE: the mesh error only
        assert b - B == pytest.approx(u_b, rel=2e-4)
        R = 0.5 * (A + B)
        thin = p * R**2 * (1 - nu) / (2 * t)
        thin_errors.append(abs(0.5 * (a - A + b - B) / thin - 1))
        ratios.append(t / R)
    rate = np.polyfit(np.log(ratios), np.log(thin_errors), 1)[0]
    assert 0.9 < rate < 1.1, rate
    assert thin_errors[0] < 0.01  # t/R = 0.01


def test_a_fluid_interior_under_tension_holds_the_laplace_pressure(record) -> None:
    """Fluid interior, stiff cortex (E = 10), tension T: the volume is held, so the cortex
    stays unstrained and the interior carries the whole Laplace pressure 2T/R: the
    volume constraint's multiplier plus the fluid's Gauss-point bulk share (1e-3 of it).
    The cortex is nearly incompressible (nu = 0.4999): at nu = 0.49 it thins under the
    pressure and its hoop stress raises the interior's by 2e-3 (a physical effect)."""
    T = 0.05
    cell, parts = sphere_with_cortex(0.013)
    fluid = NewtonianFluid.for_cell(0.04, 10.0)
    wall = closed_boundary_edges(cell.cells[parts["interior"]])
    hold = VolumePenalty(
        EnclosedVolume(cell.points, wall, Axisymmetric()), 1e3, fluid.bulk_modulus, "interior"
    )
    tension = SurfaceTension(cell.points, surface_edges(cell), Axisymmetric(), T)
    problem, bodies = free_sphere(
        cell,
        [
            (cell.cells[parts["cortex"]], NeoHooke.from_youngs(10.0, 0.4999), "displacement"),
            (cell.cells[parts["interior"]], fluid, "displacement"),
        ],
        [tension, hold],
    )
    assert bodies[1].stateful
    problem.begin_step(np.zeros(problem.n_dofs), 1.0)
    u = equilibrium(problem)
    R = float(np.mean([radius(cell, u, node) for node in cell.surface]))
    p = interior_pressure({"interior": bodies[1]}, [tension, hold], cell.points, u)
    error = abs(p / (2 * T / R) - 1)
    record(
        "cortex tension, fluid interior: its pressure vs 2T/R (coarse)",
        f"{error:.1e}",
        "Laplace 2T/R",
        "1e-4",
        "the cortex's compressibility (1 - 2 nu) and the volume error",
    )
    assert abs(hold.volume_ratio(u) - 1) < 1e-5
    assert error < 1e-4
