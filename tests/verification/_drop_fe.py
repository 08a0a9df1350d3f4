"""The FE liquid drop between two frictionless plates (checked against ``_drop.py``).

Half the drop, by its mid-plane symmetry: the hemisphere's mesh mirrored (z -> 1/2 - z),
so that its pole rests on a rigid frictionless plate at z = 0 (the glass contact along
the edges, :class:`confiner.contact.SampledPlaneContact`, 4 points per edge) and its flat
face is the mid-plane, z prescribed (it travels down by ``d``: h = 1 - 2 d), r free. The
drop is a Newtonian liquid (:class:`confiner.materials.NewtonianFluid`: the step's
viscous potential from the committed state, a Gauss-point bulk modulus and a tiny
elastic shear), its volume held by the seed's volume penalty
(:class:`confiner.fem._volume_penalty.VolumePenalty`, p = 1e3), its free surface under
the tension T (:class:`confiner.fem.SurfaceTension`). Units: D0 = 1, T = 1 (stresses in
T / D0, times in eta D0 / T).

Why a liquid on a path in time: a liquid's equilibrium does not depend on where its
material points went, so the surface nodes may move along the surface freely, and with
an elastic shear far below T / D0 as the only resistance they do (the elements next to
the rolling contact line collapse). The viscosity resists that motion within each step
(eta / dt), so the mesh follows a viscous squeeze flow, and during each hold the
viscous stress relaxes away: the held state tends to the static drop, whose only
memory of the reference is the conditioning shear ``shear`` (1e-4 T / D0).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from confiner.contact import SampledPlaneContact, edge_samples
from confiner.fem import Axisymmetric, Region, SolidBody, SurfaceTension
from confiner.fem._enclosed_volume import EnclosedVolume, closed_boundary_edges
from confiner.fem._volume_penalty import VolumePenalty
from confiner.materials import NeoHooke, NewtonianFluid
from confiner.mesh import CELL_SHAPES, MESH_PRESETS, with_cortex
from confiner.mesh._confiner_mesh import _counter_clockwise
from confiner.model import Problem
from confiner.model._cortex import interior_pressure
from confiner.solver import NewtonSettings, PistonProgram, SteppingSettings, make_linear_solver
from confiner.solver._low_rank import LowRankSolver
from confiner.solver._stepping import StepRecord, ramp

#: The holds at each station (eta D0 / T): each ten times the last.
HOLDS = (1.0, 10.0, 100.0, 1000.0)
#: The plates' approach speed (D0 per eta D0 / T): a capillary number eta v / T of 0.1.
SPEED = 0.1
#: The plate's penalty scale (T / D0): stiff from the start. Softer (100), the Uzawa
#: loop's stall rule multiplied it by 256 during the holds (the contact line is a state
#: of negative stiffness), and ``ramp`` put it back before the final re-solve, which
#: then failed from multipliers that no longer matched.
PLATE_PENALTY = 3e4
#: The longest time step (eta D0 / T).
MAX_TIME_STEP = 100.0
#: Newton's tolerances: the residual 10 x tighter than the default, the last increment
#: 10 x looser: in a long hold the surface nodes' tangential modes keep a stiffness of
#: order (eta / dt) h^2 only (a liquid), where a step of round-off residual can exceed
#: the default 1e-6 D0. (Set together with :data:`PLATE_PENALTY`, which was what made
#: the final re-solve fail; the increment test's own share was not measured.)
NEWTON = NewtonSettings(residual_rtol=1e-10, increment_atol=1e-5)


@dataclass
class FEDrop:
    """The half drop's problem and the parts that are measured."""

    problem: Problem
    points: np.ndarray
    surface: np.ndarray
    plate: SampledPlaneContact
    body: SolidBody
    enclosed: EnclosedVolume
    surface_edges: int


@dataclass(frozen=True)
class DropState:
    """A measured state of the FE drop (D0, T / D0, T D0); ``volume`` the whole drop's."""

    h: float
    time: float
    force: float
    pressure: float
    contact_radius: float
    equator_radius: float
    volume: float
    min_jacobian: float


def fe_drop(
    refine: float = 1.0,
    shear: float = 1e-4,
    bulk: float = 100.0,
    cortex: tuple[float, float] | None = None,
) -> FEDrop:
    """The half drop on the coarse hemisphere mesh refined by ``refine``.

    ``shear`` is the liquid's conditioning shear modulus and ``bulk`` its Gauss-point
    bulk modulus (T / D0); the volume penalty's modulus is ``bulk`` too (p K = 1e5).
    ``cortex`` = (thickness t / D0, modulus E / (T / D0)): the cortex-shell cell instead,
    a conformal elastic layer (:func:`confiner.mesh.with_cortex`, neo-Hooke of shear
    modulus E / 3 and bulk modulus ``bulk``) around the liquid, the tension on its outside.
    """
    spec = MESH_PRESETS["coarse"]
    cell = CELL_SHAPES["attached_hemisphere"](spec.refined(refine) if refine != 1.0 else spec)
    is_cortex = np.zeros(len(cell.cells), dtype=bool)
    if cortex is not None:
        cell, parts = with_cortex(cell, cortex[0])
        is_cortex = parts["cortex"]
    points = cell.points.copy()
    points[:, 1] = 0.5 - points[:, 1]
    cells = _counter_clockwise(points, cell.cells)
    surface = cell.surface[::-1]  # from the pole (on the plate) to the mid-plane's rim
    edges = np.column_stack([surface[0:-1:2], surface[1::2], surface[2::2]])
    kin = Axisymmetric()
    body = SolidBody(
        Region(points, cells[~is_cortex], name="drop"),
        kin,
        NewtonianFluid(1.0, bulk, shear),
        name="drop",
    )
    bodies = [body]
    if cortex is not None:
        law = NeoHooke(mu=cortex[1] / 3.0, lmbda=bulk)
        bodies.append(SolidBody(Region(points, cells[is_cortex], name="cortex"), kin, law))
    tension = SurfaceTension(points, edges, kin, 1.0, name="drop tension")
    volume = VolumePenalty(
        EnclosedVolume(points, closed_boundary_edges(cells[~is_cortex]), kin),
        1e3,
        bulk,
        name="interior",
    )
    samples = edge_samples(points, edges, kin, per_edge=4)
    plate = SampledPlaneContact("drop-plate", samples, PLATE_PENALTY / samples.size)
    n = len(points)
    prescribed = np.zeros(2 * n, dtype=bool)
    pattern = np.zeros(2 * n)
    prescribed[2 * cell.axis] = True
    prescribed[2 * cell.base + 1] = True
    pattern[2 * cell.base + 1] = -1.0
    problem = Problem(
        points, bodies, [plate], prescribed, pattern, 2 * cell.base + 1, terms=[tension, volume]
    )
    whole = EnclosedVolume(points, closed_boundary_edges(cells), kin)
    return FEDrop(problem, points, surface, plate, body, whole, len(edges))


def contact_line(r: float, gap: float, pressure: float) -> float:
    """The contact radius a from a free-surface point (r, gap) just beyond it.

    The Young-Laplace meridian leaves the plate tangentially (contact angle 180
    degrees); by arc length s from the contact line psi' = k and psi'' = -k / a
    (k = p / T), so z = k s^2 / 2 - k s^3 / (6 a) and r = a + s - k^2 s^3 / 6, to O(s^4).

    Examples
    --------
    A point at s = 0.05 from a contact line at a = 0.3, k = 4, on the expansion:

    >>> a, k, s = 0.3, 4.0, 0.05
    >>> round(contact_line(a + s - k * k * s**3 / 6, k * s**2 / 2 - k * s**3 / (6 * a), k), 12)
    0.3
    """
    k, a = pressure, r
    for _ in range(30):
        s = np.sqrt(2.0 * gap / k)
        for _ in range(30):
            s = np.sqrt(2.0 * (gap + k * s**3 / (6.0 * a)) / k)
        a = r - s + k * k * s**3 / 6.0
    return float(a)


def measure(drop: FEDrop, u: np.ndarray, d: float, time: float = float("nan")) -> DropState:
    """The plate force, interior pressure, contact and equator radii at ``u`` (travel ``d``).

    The force is what the plate's contact points carry (their pressures over their
    weights); the contact radius comes from the first sample point beyond the loaded
    ones by the meridian's expansion (:func:`contact_line`), with the FE's own pressure.
    """
    x = drop.problem.positions(u)
    pressure = drop.plate.pressure(x)
    pos = drop.plate.positions(x)
    loaded = pressure > 0.0
    p_int = interior_pressure({"interior": drop.body}, drop.problem.terms, drop.points, u)
    last = float(pos[loaded, 0].max())
    beyond = np.flatnonzero(~loaded & (pos[:, 0] > last))
    first = beyond[np.argmin(pos[beyond, 0])]
    return DropState(
        h=1.0 - 2.0 * d,
        time=time,
        force=float(np.sum(drop.plate.surface.weight * pressure)),
        pressure=p_int,
        contact_radius=contact_line(pos[first, 0], pos[first, 1], p_int),
        equator_radius=float(x[drop.surface, 0].max()),
        volume=2.0 * drop.enclosed.volume(u),
        min_jacobian=drop.problem.min_jacobian(u),
    )


def squeeze_program(
    heights: Sequence[float], holds: Sequence[float] = HOLDS
) -> tuple[PistonProgram, dict[float, float]]:
    """Travel to each plate gap h (D0) at :data:`SPEED`, then hold for each of ``holds``.

    Returns the program and the gap h at the end of every hold, by its time.

    Examples
    --------
    >>> program, ends = squeeze_program([0.8], holds=[1.0, 10.0])
    >>> program.times, program.values, ends
    ((0.0, 1.0, 2.0, 12.0), (0.0, 0.1, 0.1, 0.1), {2.0: 0.8, 12.0: 0.8})
    """
    times, values, ends, t, d0 = [0.0], [0.0], {}, 0.0, 0.0
    for h in heights:
        d = round(0.5 * (1.0 - h), 12)
        t = round(t + (d - d0) / SPEED, 12)
        times.append(t)
        values.append(d)
        for hold in holds:
            t = round(t + hold, 12)
            times.append(t)
            values.append(d)
            ends[t] = h
        d0 = d
    return PistonProgram(tuple(times), tuple(values)), ends


def squeeze(
    drop: FEDrop, heights: Sequence[float], holds: Sequence[float] = HOLDS
) -> dict[float, list[DropState]]:
    """The drop pressed to each of ``heights`` and held: its state at the end of each hold.

    Raises ``AssertionError`` if a step fails.
    """
    program, ends = squeeze_program(heights, holds)
    states: dict[float, DropState] = {}

    def keep(rec: StepRecord) -> None:
        for t in ends:
            if abs(rec.time - t) < 1e-9:
                states[t] = measure(drop, rec.u, rec.load, rec.time)

    stepping = SteppingSettings(
        max_time_step=MAX_TIME_STEP, equilibrate_each_step=True, gap_tolerance=1e-7
    )
    solver = LowRankSolver(make_linear_solver("auto"))
    result = ramp(drop.problem, program, solver, NEWTON, stepping, keep)
    assert result.converged, result.reason
    return {h: [states[t] for t in sorted(ends) if ends[t] == h] for h in heights}
