"""The forward model: ``simulate(config) -> Result``."""

from __future__ import annotations

import os
import time
from collections.abc import Callable

import numpy as np

from confiner._errors import ConvergenceError
from confiner.config import Config
from confiner.model._build import Model, build_model
from confiner.results import (
    STATUS_CONVERGED,
    STATUS_FAILED,
    STATUS_INVALID,
    Result,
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
    NewtonSettings,
    RampResult,
    SteppingSettings,
    StepRecord,
    make_linear_solver,
    ramp,
    ramp_to_force,
)
from confiner.solver._threads import blas_single_threaded


def piston_area(config: Config) -> float:
    """Piston area / D0^2: pi R^2 (axisymmetric) or R per unit depth (plane strain half model)."""
    radius = config.geometry.gel_radius
    return float(np.pi * radius**2) if config.model.kinematics == "axisymmetric" else radius


def _settings(config: Config) -> tuple[NewtonSettings, SteppingSettings]:
    sc, cc = config.solver, config.contact
    newton = NewtonSettings(
        residual_rtol=sc.residual_rtol,
        increment_atol=sc.increment_atol,
        max_iterations=sc.max_iterations,
        # The benchmark's baseline switch: exact (possibly indefinite) Newton steps.
        convexify=os.environ.get("CONFINER_NO_CONVEXIFY") != "1",
    )
    stepping = SteppingSettings(
        initial_step=sc.initial_step,
        min_step=sc.min_step,
        max_step=sc.max_step,
        gap_tolerance=cc.gap_tolerance,
        max_augmentations=cc.max_augmentations,
        # The benchmark's baseline switch: every Uzawa re-solve with full Newton steps.
        chord_resolves=os.environ.get("CONFINER_NO_CHORD") != "1",
        ramp_penalty=cc.ramp_penalty,
    )
    return newton, stepping


def _measure(model: Model, ramp_result: RampResult, result: Result) -> Penetration:
    problem = model.problem
    u = problem.displacement(ramp_result.q, ramp_result.load)
    x = problem.positions(u)
    edges = model.mesh.cell_surface_edges
    _, f_int = problem.gradient(u)
    result.lambda_d = lateral_diameter(x, edges)
    result.height = cell_height(x, edges)
    gc = model.gel_cell
    result.contact_radius = contact_radius(gc.positions(x), gc.pressure(x))
    result.piston_force = problem.piston_force(f_int)
    result.piston_pressure = result.piston_force / piston_area(model.config)
    result.displacement = ramp_result.load
    result.volume_ratio = model.cell.volume(u) / model.cell.reference_volume()
    # Physical potential energy: strain energy, minus the piston work in pressure mode
    # (the augmented-Lagrangian term is a numerical device, ~0 at closed gaps).
    result.energy = problem.energy(u).elastic
    if model.config.load.mode == "pressure":
        result.energy -= result.piston_force * result.displacement
    result.min_jacobian = problem.min_jacobian(u)
    penetration = deepest_penetration(x, problem.contacts, edges, model.mesh.gel_bottom_edges)
    result.max_penetration = penetration.depth
    surface = sample_edges(x, model.mesh.cell_surface_edges, per_edge=8)
    result.lowest_point = float(surface[:, 1].min())
    result.self_intersections = polyline_self_intersections(surface)
    return penetration


def _history(model: Model, steps: list[StepRecord]) -> list[dict[str, float]]:
    edges = model.mesh.cell_surface_edges
    out = []
    for rec in steps:
        x = model.problem.positions(rec.u)
        out.append(
            {
                "displacement": rec.load,
                "piston_force": rec.piston_force,
                "energy": rec.energy,
                "newton_iterations": rec.iterations,
                "lambda_d": lateral_diameter(x, edges),
                "height": cell_height(x, edges),
            }
        )
    return out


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
    config = config or Config()
    start = time.perf_counter()
    model = build_model(config)
    newton, stepping = _settings(config)
    solver = make_linear_solver(config.solver.linear_solver)
    with blas_single_threaded():
        if config.load.mode == "displacement":
            ramp_result = ramp(
                model.problem, config.load.displacement, solver, newton, stepping, callback
            )
        else:
            target = config.load.pressure_ratio * piston_area(config)
            ramp_result = ramp_to_force(
                model.problem,
                target,
                0.5 * config.geometry.gel_height,
                solver,
                newton,
                stepping,
                callback,
            )
    mesh = model.mesh
    result = Result(
        config=config,
        status=STATUS_CONVERGED if ramp_result.converged else STATUS_FAILED,
        reason=ramp_result.reason,
        newton_iterations=ramp_result.newton_iterations,
        chord_steps=ramp_result.chord_steps,
        convexified_steps=ramp_result.convexified_steps,
        load_steps=len(ramp_result.steps),
        augmentations=ramp_result.augmentations,
        n_nodes=mesh.n_points,
        n_elements=len(mesh.cell_cells) + len(mesh.gel_cells),
        n_dofs=model.problem.n_free,
        model=model,
        steps=ramp_result.steps,
    )
    t = ramp_result.timings
    result.timings = {
        "assembly_s": t.assembly,
        "linear_solve_s": t.solve,
        "line_search_s": t.line_search,
        # Parts of the above (contact in assembly and line search, projection in assembly).
        "contact_s": model.problem.contact_time,
        "projection_s": model.problem.projection_time,
    }
    penetration = _measure(model, ramp_result, result)
    result.history = _history(model, ramp_result.steps)
    if result.converged:
        if not result.min_jacobian > 0.0:
            result.status = STATUS_INVALID
            result.reason = f"an element is inverted (min J = {result.min_jacobian:.3g})"
        elif result.max_penetration > MAX_PENETRATION:
            result.status = STATUS_INVALID
            result.reason = penetration.reason()
        elif result.self_intersections:
            result.status = STATUS_INVALID
            result.reason = (
                f"the cell surface crosses itself ({result.self_intersections} crossings): "
                "self-contact would be needed"
            )
    result.wall_time_s = time.perf_counter() - start
    result.timings["total_s"] = result.wall_time_s
    if raise_on_failure and not result.converged:
        raise ConvergenceError(f"simulation {result.status}: {result.reason}", result)
    return result
