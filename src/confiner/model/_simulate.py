"""The forward model: ``simulate(config) -> Result``."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from confiner._errors import ConvergenceError
from confiner.config import Config
from confiner.config._load_program import program_breakpoints
from confiner.model._build import Model, build_model
from confiner.model._build3d import model_mesh_3d
from confiner.model._cortex import interior_pressure
from confiner.model._history import StepColumns, history_rows, with_columns
from confiner.model._measure3d import (
    beyond_the_master,
    cell_height_3d,
    deepest_penetration_3d,
    footprint_3d,
    lateral_diameter_3d,
    lowest_point_3d,
)
from confiner.model._piston import PistonForceProblem
from confiner.model._unit_cell import area_per_cell, beyond_the_side
from confiner.results import (
    STATUS_CONVERGED,
    STATUS_FAILED,
    STATUS_INVALID,
    Result,
    ResultMesh,
    cell_height,
    contact_radius,
    lateral_diameter,
    sample_edges,
)
from confiner.results._validity import (
    MAX_PENETRATION,
    Penetration,
    deepest_penetration,
    polyline_self_intersections,
)
from confiner.solver import (
    LinearSolver,
    NewtonSettings,
    PistonProgram,
    RampResult,
    SteppingSettings,
    StepRecord,
    make_linear_solver,
    ramp,
)
from confiner.solver._force_program import force_program, scaled_program
from confiner.solver._low_rank import LowRankSolver
from confiner.solver._threads import blas_single_threaded
from confiner.solver._time_steps import program_stepping


def piston_area(config: Config) -> float:
    """Piston area / D0^2: pi R^2 (axisymmetric) or R per unit depth (plane strain half
    model), R the modelled gel's radius; a unit cell's is the area per cell
    (:func:`confiner.model._unit_cell.area_per_cell`)."""
    return area_per_cell(config)


#: The pressure mode drives the travel until the piston is stiffer than this share of
#: the gel slab's uniaxial-stress stiffness E_gel A / H (its confined-compression
#: stiffness on the glass is ~17 times that at nu = 0.49): far above a soft cell's
#: stiffness as it flattens (~0.05 E_gel D0 at E_cell/E_gel = 0.01 on the default
#: model, where the relative test alone handed over to the force at travel 0.25 D0,
#: 5 orders of magnitude below a target P/E_gel = 0.07, and the force ramp then failed).
ENGAGED_SHARE = 0.1


#: Preconditioned conjugate-gradient iterations a 3D Newton step may take on the last
#: factorisation before it factorises its own tangent (``NewtonSettings.krylov_steps``).
#: Off: on the acceptance solve (70,904 unknowns) 20 of them took 63 Newton iterations
#: instead of 42 (43 without a factorisation), the inexact steps contracting less than
#: the exact ones, for no measured gain (docs/3d.md, cost).
KRYLOV_STEPS_3D = 0


def solver_settings(config: Config) -> tuple[NewtonSettings, SteppingSettings]:
    """The Newton and load-stepping settings that ``config`` describes.

    Change them with :func:`dataclasses.replace` and pass them to :func:`solve`
    (the benchmarks' baselines do: exact Newton steps, full re-solves).
    """
    sc, cc = config.solver, config.contact
    # In 3D a factorisation costs more than everything else in a Newton step: reuse
    # it in the quadratic tail, and skip the exact one where it is predictably
    # indefinite (docs/3d.md, cost).
    three_d = config.model.kinematics == "3d"
    newton = NewtonSettings(
        residual_rtol=sc.residual_rtol,
        increment_atol=sc.increment_atol,
        max_iterations=sc.max_iterations,
        tail_chord=three_d,
        krylov_steps=KRYLOV_STEPS_3D if three_d else 0,
    )
    stepping = SteppingSettings(
        initial_step=sc.initial_step,
        min_step=sc.min_step,
        max_step=sc.max_step,
        gap_tolerance=cc.gap_tolerance,
        max_augmentations=cc.max_augmentations,
        ramp_penalty=cc.ramp_penalty,
        max_time_step=float("inf") if sc.max_time_step is None else sc.max_time_step,
        engaged_stiffness=ENGAGED_SHARE * piston_area(config) / config.geometry.gel_height,
        predict_indefinite=three_d,
        harden_on_failure=three_d,
    )
    return newton, stepping


def piston_program(config: Config) -> PistonProgram:
    """The load path of ``config``: its ``load.program`` or shorthand, by default a ramp of
    the travel (or of the pressure) over unit time."""
    times, values = program_breakpoints(config.load)
    kind = "travel" if config.load.mode == "displacement" else "pressure"
    return PistonProgram(times, values, kind)


def _measure(model: Model, ramp_result: RampResult) -> tuple[dict[str, Any], Penetration]:
    """The measured quantities of the final state, and its deepest penetration."""
    if model.kinematics.dim == 3:
        return _measure_3d(model, ramp_result)
    problem = model.problem
    u = problem.displacement(ramp_result.q, ramp_result.load)
    x = problem.positions(u)
    edges = model.mesh.cell_surface_edges
    _, f_int = problem.gradient(u)
    gc = model.gel_cell
    piston_force = problem.piston_force(f_int)
    # Physical potential energy: strain energy, minus the piston work in pressure mode
    # (the augmented-Lagrangian term is a numerical device, ~0 at closed gaps).
    energy = problem.energy(u).elastic
    if model.config.load.mode == "pressure":
        energy -= piston_force * ramp_result.load
    surface = sample_edges(x, model.mesh.cell_surface_edges, per_edge=8)
    penetration = deepest_penetration(x, problem.contacts, edges, model.mesh.gel_bottom_edges)
    return {
        "lambda_d": lateral_diameter(x, edges),
        "height": cell_height(x, edges),
        "contact_radius": contact_radius(gc.positions(x), gc.pressure(x)),
        "piston_force": piston_force,
        "piston_pressure": piston_force / piston_area(model.config),
        "displacement": ramp_result.load,
        "volume_ratio": model.cell_volume_ratio(u),
        "energy": energy,
        "min_jacobian": problem.min_jacobian(u),
        "max_penetration": penetration.depth,
        "lowest_point": float(surface[:, 1].min()),
        "self_intersections": polyline_self_intersections(surface),
        "interior_pressure": interior_pressure(model.bodies, problem.terms, problem.points, u),
    }, penetration


def _measure_3d(model: Model, ramp_result: RampResult) -> tuple[dict[str, Any], Penetration]:
    """The 3D form of :func:`_measure`: the force and the energy of the whole cell and
    gel (the symmetry model's times ``problem.force_scale``)."""
    problem = model.problem
    u = problem.displacement(ramp_result.q, ramp_result.load)
    x = problem.positions(u)
    mesh = model_mesh_3d(model)
    faces = mesh.faces["cell_surface"]
    _, f_int = problem.gradient(u)
    gc = model.gel_cell
    piston_force = problem.piston_force(f_int)  # the whole piston's (problem.force_scale)
    pos = gc.positions(x)
    radial = np.column_stack([np.hypot(pos[:, 0], pos[:, 1]), pos[:, 2]])
    penetration = deepest_penetration_3d(x, problem.contacts, mesh, gc)
    return {
        "lambda_d": lateral_diameter_3d(x, faces),
        "height": cell_height_3d(x, faces),
        "contact_radius": contact_radius(radial, gc.pressure(x)),
        "piston_force": piston_force,
        "piston_pressure": piston_force / piston_area(model.config),
        "displacement": ramp_result.load,
        "volume_ratio": model.cell_volume_ratio(u),
        "energy": problem.force_scale * problem.energy(u).elastic,
        "min_jacobian": problem.min_jacobian(u),
        "max_penetration": penetration.depth,
        "lowest_point": lowest_point_3d(x, faces),
        "self_intersections": 0,
        "interior_pressure": interior_pressure(model.bodies, problem.terms, problem.points, u),
        "footprint": footprint_3d(x, problem.points, faces, mesh.symmetry),
        "beyond_the_master": beyond_the_master(x, gc),
    }, penetration


def _validity(
    config: Config, measured: dict[str, Any], penetration: Penetration
) -> tuple[str, str] | None:
    """(status, reason) of an equilibrium that fails a validity check, else None."""
    if not measured["min_jacobian"] > 0.0:
        return STATUS_INVALID, f"an element is inverted (min J = {measured['min_jacobian']:.3g})"
    if measured["max_penetration"] > MAX_PENETRATION:
        return STATUS_INVALID, penetration.reason()
    crossing = beyond_the_side(config, measured["lambda_d"])
    if crossing is not None:
        return STATUS_INVALID, crossing
    if measured.get("beyond_the_master", 0.0) > 0.0:
        return STATUS_INVALID, (
            f"the gel-cell contact reaches {measured['beyond_the_master']:.3g} D0 beyond the "
            "gel's fine box, where its contact surface ends (3D, mesh.gel_layout = "
            "'transition'): this cell widens too far for the mesh; try mesh.gel_layout = "
            "'tensor'"
        )
    if measured["self_intersections"]:
        return STATUS_INVALID, (
            f"the cell surface crosses itself ({measured['self_intersections']} crossings): "
            "self-contact would be needed"
        )
    return None


def result_mesh(model: Model) -> ResultMesh:
    """The geometry of ``model`` that a result keeps."""
    mesh = model.mesh
    return ResultMesh(
        points=mesh.points,
        regions=dict(mesh.regions),
        cell_regions=mesh.cell_regions,
        cell_surface=mesh.cell_surface,
        kinematics=model.kinematics.name,
        element=getattr(mesh, "element", "quad9"),
    )


def solve(
    model: Model,
    *,
    program: PistonProgram | None = None,
    newton: NewtonSettings | None = None,
    stepping: SteppingSettings | None = None,
    linear_solver: LinearSolver | None = None,
    restrict_blas_threads: bool = True,
    raise_on_failure: bool = False,
    callback: Callable[[StepRecord], None] | None = None,
) -> Result:
    """Solve a built (or composed) model along its piston program.

    Parameters
    ----------
    model : Model
        From :func:`build_model` or :meth:`Model.assemble`.
    program : PistonProgram, optional
        The load path (default: the configuration's, :func:`piston_program`). A
        pressure program reaches its first value by a search over static solves
        (a model without history), then follows the program in time
        (:func:`confiner.solver._force_program.force_program`).
    newton, stepping : optional
        Solver settings (default: the configuration's, :func:`solver_settings`).
    linear_solver : LinearSolver, optional
        Default: ``solver.linear_solver`` of the configuration.
    restrict_blas_threads : bool
        Keep numpy's OpenBLAS at one thread during the solve (see
        :mod:`confiner.solver._threads`).
    raise_on_failure : bool
        Raise :class:`~confiner.ConvergenceError` instead of returning a result
        whose status is not ``"converged"``.
    callback : callable, optional
        Called with every converged load step (progress reporting).
    """
    start = time.perf_counter()
    config = model.config
    default_newton, default_stepping = solver_settings(config)
    newton = newton or default_newton
    stepping = stepping or default_stepping
    program = program or piston_program(config)
    stepping = program_stepping(stepping, program, model.problem.stateful)
    solver = linear_solver or make_linear_solver(config.solver.linear_solver)
    columns = StepColumns(model)
    callback = with_columns(columns, callback)
    if model.problem.terms:  # volume penalties: sparse + low-rank tangents
        solver = LowRankSolver(solver)
    with blas_single_threaded(restrict_blas_threads):
        if program.kind == "travel":
            ramp_result = ramp(model.problem, program, solver, newton, stepping, callback)
        else:
            ramp_result = force_program(
                PistonForceProblem(model.problem),
                scaled_program(program, piston_area(config)),
                0.5 * config.geometry.gel_height,
                solver,
                newton,
                stepping,
                callback,
            )
    mesh = model.mesh
    t = ramp_result.timings
    timings = {
        "assembly_s": t.assembly,
        "linear_solve_s": t.solve,
        "line_search_s": t.line_search,
        # Parts of the above (contact in assembly and line search, projection in assembly).
        "contact_s": model.problem.contact_time,
        "projection_s": model.problem.projection_time,
    }
    measured, penetration = _measure(model, ramp_result)
    # A validity measure of the 3D contact, not a result field.
    checks = {"beyond_the_master": measured.pop("beyond_the_master", 0.0)}
    status = STATUS_CONVERGED if ramp_result.converged else STATUS_FAILED
    reason = ramp_result.reason
    if ramp_result.converged:
        status, reason = _validity(config, measured | checks, penetration) or (status, reason)
    wall_time = time.perf_counter() - start
    timings["total_s"] = wall_time
    result = Result(
        config=config,
        status=status,
        reason=reason,
        **measured,
        penetrations=penetration.report(),
        newton_iterations=ramp_result.newton_iterations,
        chord_steps=ramp_result.chord_steps,
        convexified_steps=ramp_result.convexified_steps,
        load_steps=len(ramp_result.steps),
        augmentations=ramp_result.augmentations,
        wall_time_s=wall_time,
        n_nodes=mesh.n_points,
        n_elements=sum(len(cells) for cells in mesh.regions.values()),
        n_dofs=model.problem.n_free,
        timings=timings,
        history=history_rows(model, ramp_result.steps, columns),
        mesh=result_mesh(model),
        steps=tuple(ramp_result.steps),
    )
    if raise_on_failure and not result.converged:
        raise ConvergenceError(f"simulation {result.status}: {result.reason}", result)
    return result


def simulate(
    config: Config | None = None,
    *,
    raise_on_failure: bool = False,
    callback: Callable[[StepRecord], None] | None = None,
) -> Result:
    """Run the confiner forward model.

    Parameters
    ----------
    config : Config, optional
        Validated configuration (defaults: attached bonded hemisphere,
        axisymmetric, E_cell/E_gel = 1, nu = 0.49, piston travel 0.5 D0).
    raise_on_failure : bool
        Raise :class:`~confiner.ConvergenceError` instead of returning a result
        whose status is not ``"converged"``.
    callback : callable, optional
        Called with every converged load step (progress reporting).

    Returns
    -------
    Result
        Never an unconverged or invalid state disguised as an answer: check
        ``result.status`` (``"converged"``, ``"failed"`` or ``"invalid"``).

    Examples
    --------
    >>> from confiner import Config, simulate
    >>> result = simulate(Config().with_updates({"mesh.preset": "coarse"}))
    >>> result.status, round(result.lambda_d, 2)
    ('converged', 1.09)
    """
    start = time.perf_counter()
    config = config or Config()
    result = solve(build_model(config), raise_on_failure=raise_on_failure, callback=callback)
    # The wall time includes building the model, as it always has.
    wall_time = time.perf_counter() - start
    return result.replace(wall_time_s=wall_time, timings={**result.timings, "total_s": wall_time})
