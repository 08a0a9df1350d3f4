"""The outputs over time: one row of measures per converged step of the piston program.

The columns every model has (:data:`confiner.results.HISTORY_COLUMNS`) come first; a
model adds its own:

- a callable ``interior_pressure(u) -> float`` on the model (an attribute or method;
  the pressure / E_gel of a cell interior held at constant volume) gives the column
  ``interior_pressure``;
- any body or global term of the problem with a ``history_columns(u) -> Mapping[str,
  float]`` method adds those columns (its names, dimensionless values).

Time is kept twice: ``time`` in units of the time scale t_s, ``time_s`` in seconds
(``load.time_scale_s``).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from confiner.model._build3d import model_mesh_3d
from confiner.model._measure3d import cell_height_3d, lateral_diameter_3d
from confiner.model._unit_cell import area_per_cell
from confiner.results import cell_height, lateral_diameter

if TYPE_CHECKING:
    from confiner.model._build import Model
    from confiner.solver import StepRecord

Array = NDArray[np.float64]


def _providers(model: Model) -> tuple[list[Any], Any]:
    """The parts of ``model`` with ``history_columns``, and its ``interior_pressure`` or None."""
    parts: Iterable[Any] = (*model.problem.bodies, *model.problem.terms)
    with_columns = [p for p in parts if callable(getattr(p, "history_columns", None))]
    pressure = getattr(model, "interior_pressure", None)
    return with_columns, pressure if callable(pressure) else None


class StepColumns:
    """The model's own columns, measured at each converged step while its state is live.

    Pass it (or a function calling it) as the step callback of a solve: a column may
    depend on more than the displacement (a multiplier, a material state), so it is
    read when the step converges, not after the solve. A step that is re-recorded at
    the same time (the final state after the contact iterations) replaces the first.

    Parameters
    ----------
    model : Model
    """

    def __init__(self, model: Model) -> None:
        self.model = model
        self.parts, self.pressure = _providers(model)
        self.by_time: dict[float, dict[str, float]] = {}

    @property
    def active(self) -> bool:
        """Whether the model adds any column."""
        return bool(self.parts) or self.pressure is not None

    def __call__(self, rec: StepRecord) -> None:
        """Measure the model's columns at the converged step ``rec``."""
        out: dict[str, float] = {}
        if self.pressure is not None:
            out["interior_pressure"] = float(self.pressure(rec.u))
        for part in self.parts:
            out.update({str(k): float(v) for k, v in part.history_columns(rec.u).items()})
        self.by_time[rec.time] = out


def history_rows(
    model: Model, steps: Sequence[StepRecord], columns: StepColumns | None = None
) -> tuple[dict[str, float], ...]:
    """One row per converged step: the columns of every model, then the model's own.

    Parameters
    ----------
    model : Model
        The solved model (its mesh measures the cell; its configuration gives the
        time scale and the piston area).
    steps : sequence of StepRecord
        The converged steps, in time order.
    columns : StepColumns, optional
        The model's own columns, measured during the solve (by step time).

    Returns
    -------
    tuple of dict
        Dimensionless values (D0, E_gel, t_s) except ``time_s`` (seconds).
    """
    if model.kinematics.dim == 3:
        faces = model_mesh_3d(model).faces["cell_surface"]
        diameter = functools.partial(lateral_diameter_3d, faces=faces)
        height = functools.partial(cell_height_3d, faces=faces)
    else:
        diameter = functools.partial(lateral_diameter, surface_edges=model.mesh.cell_surface_edges)
        height = functools.partial(cell_height, surface_edges=model.mesh.cell_surface_edges)
    scale = model.config.load.time_scale_s
    area = area_per_cell(model.config)
    rows = []
    for rec in steps:
        x = model.problem.positions(rec.u)
        row = {
            "time": rec.time,
            "time_s": rec.time * scale,
            "displacement": rec.load,
            "lambda_d": diameter(x),
            "height": height(x),
            "piston_force": rec.piston_force,
            "piston_pressure": rec.piston_force / area,
            "energy": rec.energy,
            "newton_iterations": rec.iterations,
        }
        if columns is not None:
            row.update(columns.by_time.get(rec.time, {}))
        rows.append(row)
    return tuple(rows)


def with_columns(
    columns: StepColumns, callback: Callable[[StepRecord], None] | None
) -> Callable[[StepRecord], None] | None:
    """A step callback that measures ``columns`` (if the model has any), then calls ``callback``."""
    if not columns.active:
        return callback

    def on_step(rec: StepRecord) -> None:
        columns(rec)
        if callback is not None:
            callback(rec)

    return on_step
