"""Forward solves started from the page: one worker thread each, progress, cancel.

The solve runs :func:`confiner.simulate` in a thread; its per-step callback
records the progress (piston travel, or force in pressure mode, as a fraction of
the target) and raises :class:`CancelledError` once a cancel was asked for, which ends
the solve at its next converged load step. One solve runs at a time.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from confiner._errors import UsageError

LOG = logging.getLogger("confiner.web")

FIELDS = {
    "modulus_ratio": "cell.modulus_ratio",
    "load_mode": "load.mode",
    "displacement": "load.displacement",
    "pressure_ratio": "load.pressure_ratio",
    "cell_shape": "geometry.cell_shape",
    "kinematics": "model.kinematics",
    "mesh_preset": "mesh.preset",
    "nu": "cell.nu",
}
"""Form field -> configuration key (see ``confiner config template``)."""

NUMBERS = ("modulus_ratio", "displacement", "pressure_ratio", "nu")

LABELS = {
    "modulus_ratio": "modulus ratio E_cell/E_gel",
    "displacement": "piston travel (D0)",
    "pressure_ratio": "piston pressure P/E_gel",
    "nu": "cell Poisson ratio",
}


class CancelledError(Exception):
    """Raised by the progress callback to stop a solve that was cancelled."""


def config_updates(fields: dict[str, str]) -> dict[str, Any]:
    """Configuration updates from the simulate form's fields.

    Raises
    ------
    UsageError
        An unknown field, or a number field that holds no number.

    Examples
    --------
    >>> config_updates({"modulus_ratio": "0.5", "mesh_preset": "coarse", "nu": ""})
    {'cell.modulus_ratio': 0.5, 'mesh.preset': 'coarse'}
    """
    updates: dict[str, Any] = {}
    for name, value in fields.items():
        if name not in FIELDS:
            raise UsageError(f"unknown field {name!r}; the fields are {', '.join(FIELDS)}")
        text = value.strip()
        if not text:
            continue
        if name in NUMBERS:
            try:
                number = float(text.replace(",", "."))
            except ValueError:
                raise UsageError(f"{LABELS[name]}: expected a number, got {value!r}") from None
            if not math.isfinite(number):
                raise UsageError(f"{LABELS[name]}: expected a finite number, got {value!r}")
            updates[FIELDS[name]] = number
        else:
            updates[FIELDS[name]] = text
    return updates


@dataclass
class SimulationRun:
    """A solve started from the page, read by the page's polling.

    Attributes
    ----------
    state : str
        ``running``, ``done`` (converged), ``failed`` (not converged or an error),
        ``cancelled``.
    progress : float
        Fraction of the load applied at the last converged step (0 to 1).
    steps : int
        Converged load steps so far.
    message : str
        Plain words for the page (why it failed, the cancel being honoured, ...).
    numbers : dict
        The result's numbers (dimensionless) once done.
    shape_png : pathlib.Path or None
        The deformed shape (``plot_deformed``) once done.
    """

    job_id: str
    folder: Path
    config: Any
    state: str = "running"
    progress: float = 0.0
    steps: int = 0
    message: str = ""
    numbers: dict[str, Any] = field(default_factory=dict)
    shape_png: Path | None = None
    started: float = field(default_factory=time.perf_counter)
    cancel_event: threading.Event = field(default_factory=threading.Event)
    thread: threading.Thread | None = None

    @property
    def elapsed_s(self) -> float:
        """Seconds since the start."""
        return time.perf_counter() - self.started

    def cancel(self) -> None:
        """Ask the solve to stop at its next converged step."""
        if self.state == "running":
            self.cancel_event.set()
            self.message = "cancelling: the solve stops at its next load step"

    def _target(self) -> float:
        from confiner.model._simulate import piston_area

        load = self.config.load
        if load.mode == "displacement":
            return float(load.displacement)
        return float(load.pressure_ratio * piston_area(self.config))

    def _callback(self, step: Any) -> None:
        if self.cancel_event.is_set():
            raise CancelledError
        done = step.load if self.config.load.mode == "displacement" else abs(step.piston_force)
        self.progress = min(1.0, max(self.progress, float(done) / self._target()))
        self.steps += 1

    def run(self, plot_lock: threading.Lock) -> None:
        """The worker thread's body: solve, then plot; never raises."""
        from confiner.model import simulate
        from confiner.plots import plot_deformed

        try:
            result = simulate(self.config, callback=self._callback)
            if result.steps:
                with plot_lock:
                    import matplotlib.pyplot as plt

                    fig = plot_deformed(result, self.folder / "shape.png")
                    plt.close(fig)
                self.shape_png = self.folder / "shape.png"
            self.numbers = {
                "status": result.status,
                "reason": result.reason,
                "lambda_d": result.lambda_d,
                "height": result.height,
                "contact_radius": result.contact_radius,
                "piston_force": result.piston_force,
                "piston_pressure": result.piston_pressure,
                "displacement": result.displacement,
                "volume_ratio": result.volume_ratio,
                "load_steps": result.load_steps,
                "newton_iterations": result.newton_iterations,
                "wall_time_s": result.wall_time_s,
            }
            if result.converged:
                self.state, self.progress = "done", 1.0
            else:
                self.state = "failed"
                self.message = (
                    f"the solve did not give an answer ({result.status}: {result.reason}); "
                    "the numbers below are of the last converged step, not an answer"
                )
        except CancelledError:
            self.state, self.message = "cancelled", "cancelled: no result"
        except Exception as exc:  # the page says it in words; the log keeps the trace
            LOG.exception("simulation %s failed", self.job_id)
            self.state = "failed"
            self.message = f"the solve stopped: {exc}"


class Simulations:
    """The solves of one server (one at a time)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self.current: SimulationRun | None = None
        self.plot_lock = threading.Lock()

    def start(self, job_id: str, folder: Path, fields: dict[str, str]) -> SimulationRun:
        """Validate the fields and start the solve in a worker thread.

        Raises
        ------
        UsageError
            A bad field, or a solve is running already.
        ConfigError
            A value outside its range (the message names key, value and range).
        """
        from confiner.config import Config

        config = Config().with_updates(config_updates(fields))
        with self._lock:
            if self.current is not None and self.current.state == "running":
                raise UsageError("a simulation is running already; wait for it or cancel it first")
            run = SimulationRun(job_id, folder, config)
            run.thread = threading.Thread(
                target=run.run, args=(self.plot_lock,), name=f"confiner-sim-{job_id[:8]}"
            )
            run.thread.daemon = True
            self.current = run
        run.thread.start()
        return run

    def stop(self, timeout_s: float = 30.0) -> None:
        """Cancel a running solve and wait for its thread (server shutdown)."""
        run = self.current
        if run is not None and run.thread is not None:
            run.cancel()
            run.thread.join(timeout_s)
