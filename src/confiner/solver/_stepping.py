"""Adaptive load stepping along the physical path: the piston program in time."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from confiner.solver._anderson import AndersonMixer
from confiner.solver._linear import LinearSolver
from confiner.solver._newton import NewtonSettings, Timings, newton_solve
from confiner.solver._program import PistonProgram
from confiner.solver._protocol import NonlinearProblem

Array = NDArray[np.float64]


@dataclass(frozen=True)
class SteppingSettings:
    """Load-step control and augmented-Lagrangian contact settings.

    Parameters
    ----------
    initial_step : float
        First increment as a fraction of the program segment (the whole ramp of a
        one-segment program).
    min_step : float
        Smallest increment (fraction of the segment) before the ramp fails.
    max_step : float
        Largest increment (fraction of the segment).
    grow : float
        Step growth after an easy step.
    easy_iterations : int
        Newton iterations at or below which a step counts as easy.
    gap_tolerance : float
        Largest contact KKT residual accepted at the final state (D0): every
        penetration, and every gap held open by a pressure, is below it.
    max_augmentations : int
        Augmented-Lagrangian (Uzawa) updates at the final load.
    extrapolate : bool
        Start each step from the linear extrapolation of the last two states.
    force_rtol : float
        Relative tolerance on the piston force in pressure mode.
    augment_each_step : bool
        One Uzawa update of the contact multipliers after every converged step
        (otherwise only at the final load).
    anderson_depth : int
        History of the Anderson acceleration of the final Uzawa iterations
        (0: plain Uzawa).
    chord_resolves : bool
        Start each Uzawa re-solve with chord steps on the last factorisation
        (see :func:`newton_solve`).
    ramp_penalty : float
        Factor on the contact penalties during the load ramp; the final Uzawa
        loop runs at the full penalties.
    """

    initial_step: float = 0.1
    min_step: float = 1e-4
    max_step: float = 0.25
    grow: float = 1.5
    easy_iterations: int = 6
    gap_tolerance: float = 1e-7
    max_augmentations: int = 30
    extrapolate: bool = True
    force_rtol: float = 1e-5
    augment_each_step: bool = True
    anderson_depth: int = 5
    chord_resolves: bool = True
    ramp_penalty: float = 1.0


@dataclass(frozen=True)
class StepRecord:
    """One converged load step.

    Attributes
    ----------
    load : float
        Piston travel / D0.
    iterations : int
        Newton iterations of the step.
    piston_force : float
        Force on the piston / (E_gel D0^2).
    energy : float
        Total potential energy.
    u : ndarray
        Full displacement vector.
    time : float
        Time at the end of the step (the program's time; a ramp runs from 0 to 1).
    """

    load: float
    iterations: int
    piston_force: float
    energy: float
    u: Array
    time: float = float("nan")


@dataclass
class RampResult:
    """Outcome of a load ramp."""

    q: Array
    load: float
    converged: bool
    reason: str
    newton_iterations: int = 0
    steps: list[StepRecord] = field(default_factory=list)
    augmentations: int = 0
    timings: Timings = field(default_factory=Timings)
    #: Newton steps taken with an earlier factorisation (not in ``newton_iterations``).
    chord_steps: int = 0
    #: Newton iterations whose step came from the convexified tangent.
    convexified_steps: int = 0


StepCallback = Callable[[StepRecord], None]


def _flat(parts: list[Array]) -> Array:
    """One vector of the per-contact-set arrays (empty if there are none)."""
    return np.concatenate([np.zeros(0), *parts])


@dataclass
class _Solver:
    """Shared state of one ramp: the problem, settings and running totals."""

    problem: NonlinearProblem
    linear_solver: LinearSolver
    newton: NewtonSettings
    stepping: SteppingSettings
    callback: StepCallback | None
    iterations: int = 0
    chord_steps: int = 0
    convexified_steps: int = 0
    augmentations: int = 0
    timings: Timings = field(default_factory=Timings)
    steps: list[StepRecord] = field(default_factory=list)
    #: Multipliers before the last Uzawa update (for a damped re-solve).
    before_update: list[Array] | None = None

    def solve(self, start: Array, load: float, chord: bool = False):
        result = newton_solve(
            self.problem, start, load, self.linear_solver, self.newton, chord=chord
        )
        self.iterations += result.iterations
        self.chord_steps += result.chord_steps
        self.convexified_steps += result.convexified
        self.timings.add(result.timings)
        return result

    def record(self, q: Array, load: float, iterations: int, time: float) -> StepRecord:
        problem = self.problem
        u = problem.displacement(q, load)
        _, f_int = problem.gradient(u)
        rec = StepRecord(
            load, iterations, problem.piston_force(f_int), problem.energy(u).total, u, time
        )
        self.steps.append(rec)
        if self.callback is not None:
            self.callback(rec)
        return rec

    def result(self, q: Array, load: float, ok: bool, reason: str) -> RampResult:
        return RampResult(
            q,
            load,
            ok,
            reason,
            self.iterations,
            self.steps,
            self.augmentations,
            self.timings,
            self.chord_steps,
            self.convexified_steps,
        )

    def advance(
        self,
        q: Array,
        time0: float,
        time1: float,
        program: PistonProgram,
        stop: Callable[[StepRecord], bool] | None = None,
    ) -> tuple[Array, float, str | None]:
        """Step along ``program`` from ``time0`` to ``time1``.

        Returns (q, time reached, failure reason or None). Each step saves the
        problem's step state and restores it when the step is cut back.
        """
        problem, st = self.problem, self.stepping
        span = time1 - time0
        q_prev: Array | None = None
        t, dt, dt_prev = 0.0, st.initial_step, st.initial_step
        while t < 1.0 - 1e-12:
            dt = min(dt, 1.0 - t)
            time = time0 + (t + dt) * span
            load = program.value(time)
            saved = problem.snapshot()
            problem.begin_step(problem.displacement(q, program.value(time0 + t * span)), time)
            start = q
            if st.extrapolate and q_prev is not None:
                guess = q + (dt / dt_prev) * (q - q_prev)
                if (
                    problem.min_jacobian(problem.displacement(guess, load))
                    > self.newton.min_jacobian
                ):
                    start = guess
            result = self.solve(start, load)
            if not result.converged and start is not q:
                result = self.solve(q, load)
            if not result.converged:
                problem.restore(saved)
                dt *= 0.5
                if dt < st.min_step:
                    reached = time0 + t * span
                    reason = (
                        f"load step fell below {st.min_step:g} of the load at load "
                        f"{program.value(reached):.6g}: {result.reason}"
                    )
                    return q, reached, reason
                continue
            q_prev, q = q, result.q
            t += dt
            dt_prev = dt
            if st.augment_each_step:
                self.before_update = problem.multipliers()
                problem.update_multipliers(problem.displacement(q, load))
            rec = self.record(q, load, result.iterations, time)
            if stop is not None and stop(rec):
                return q, time, None
            if result.iterations <= st.easy_iterations:
                dt = min(dt * st.grow, st.max_step)
        return q, time1, None

    def resolve(self, q: Array, load: float, before: list[Array] | None, depth: int = 0):
        """Re-solve at fixed load after a multiplier update from ``before`` to the current ones.

        If Newton fails, the update is applied in halves (continuation in the
        multipliers, up to 3 levels): a large Uzawa jump on a soft cell can move
        the state further than one Newton solve reaches (seen on the 1.5x refined
        mesh at E_cell/E_gel = 0.01).
        """
        # The multipliers moved a little from an equilibrium whose tangent was just
        # factorised: chord steps with that factorisation first.
        result = self.solve(q, load, chord=self.stepping.chord_resolves)
        if result.converged or before is None or depth >= 3:
            return result
        after = self.problem.multipliers()
        middle = [0.5 * (a + b) for a, b in zip(before, after, strict=True)]
        self.problem.set_multipliers(middle)
        half = self.resolve(q, load, before, depth + 1)
        if not half.converged:
            self.problem.set_multipliers(after)
            return half
        self.problem.set_multipliers(after)
        return self.resolve(half.q, load, middle, depth + 1)

    def equilibrate(self, q: Array, load: float) -> tuple[Array, str | None]:
        """Uzawa iterations at fixed load until gaps and multipliers are complementary.

        Stops when the largest KKT residual (the next Uzawa step, in D0: a
        penetration, or a pressure holding open surfaces apart) is below
        ``stepping.gap_tolerance``. The multiplier sequence is Anderson
        accelerated (``stepping.anderson_depth``): plain Uzawa converges
        linearly, at ~0.84 per update on the default model, where the
        node-to-node oscillation of the contact pressure is a stiff mode.
        """
        problem, st = self.problem, self.stepping
        before = self.before_update
        shapes = [len(m) for m in problem.multipliers()]
        cuts = np.cumsum(shapes)[:-1]
        mixer = AndersonMixer(st.anderson_depth, 1.0 / _flat(problem.penalties()))
        if before is not None:
            # The ramp's last update is the first pair of the fixed-point history.
            mixer.mix(_flat(before), _flat(problem.multipliers()))
        best = np.inf
        plain: Array | None = None  # the unaccelerated update, while an accelerated one is tried
        for _ in range(st.max_augmentations):
            self.augmentations += 1
            result = self.resolve(q, load, before)
            if not result.converged and plain is not None:
                # The accelerated multipliers were out of Newton's reach: fall back to
                # the plain Uzawa update and restart the history from it.
                problem.set_multipliers(np.split(plain, cuts))
                mixer.reset()
                result = self.resolve(q, load, before)
            if not result.converged:
                return q, f"augmented-Lagrangian re-solve failed: {result.reason}"
            q = result.q
            u = problem.displacement(q, load)
            current = problem.multipliers()
            kkt = problem.max_complementarity(u)
            if kkt <= st.gap_tolerance:
                return q, None
            if kkt > 2.0 * best:
                mixer.reset()  # the accelerated sequence went astray: restart plainly
            best = min(best, kkt)
            update = _flat(problem.uzawa_multipliers(u))
            mixed = np.maximum(mixer.mix(_flat(current), update), 0.0)
            plain = None if np.array_equal(mixed, update) else update
            before = current
            problem.set_multipliers(np.split(mixed, cuts))
        return q, (
            f"contact KKT residual above {st.gap_tolerance:g} D0 after "
            f"{st.max_augmentations} augmentations"
        )


def ramp(
    problem: NonlinearProblem,
    program: PistonProgram | float,
    linear_solver: LinearSolver,
    newton: NewtonSettings,
    stepping: SteppingSettings,
    callback: StepCallback | None = None,
) -> RampResult:
    """Drive the piston travel along ``program`` with adaptive steps and cut-backs.

    Each linear piece of the program is stepped in turn (a float is a ramp from 0
    to that travel over unit time). After every converged step the contact
    multipliers get one Uzawa update; at the end of the program they are updated
    until the largest penetration is below ``stepping.gap_tolerance``,
    re-equilibrating each time.
    """
    if not isinstance(program, PistonProgram):
        program = PistonProgram.ramp(float(program))
    if program.kind != "travel":
        raise ValueError("ramp drives a travel program; a pressure target goes to ramp_to_force")
    s = _Solver(problem, linear_solver, newton, stepping, callback)
    full = problem.penalties()
    if stepping.ramp_penalty != 1.0:
        problem.set_penalties([stepping.ramp_penalty * p for p in full])
    q = np.zeros(problem.n_free)
    try:
        for time0, time1 in program.segments():
            q, reached, failure = s.advance(q, time0, time1, program)
            if failure is not None:
                return s.result(q, program.value(reached), False, failure)
    finally:
        problem.set_penalties(full)
    final_load, end = program.final_value, program.end_time
    if stepping.ramp_penalty != 1.0:
        s.before_update = None  # the last ramp update belongs to other penalties
    q, failure = s.equilibrate(q, final_load)
    if failure is not None:
        return s.result(q, final_load, False, failure)
    if s.steps:
        s.steps.pop()
    s.record(q, final_load, 0, end)
    return s.result(q, final_load, True, "converged")


def ramp_to_force(
    problem: NonlinearProblem,
    target_force: float,
    max_load: float,
    linear_solver: LinearSolver,
    newton: NewtonSettings,
    stepping: SteppingSettings,
    callback: StepCallback | None = None,
    max_secant: int = 30,
    chunk: float = 0.5,
) -> RampResult:
    """Find the piston travel at which the piston force equals ``target_force``.

    The piston is driven in displacement control (stable even before the gel
    touches anything), in chunks of ``chunk`` D0, until the force passes the
    target; the travel is then
    refined by the Illinois variant of regula falsi, each trial re-solved from the
    bracketing state below it and equilibrated, to ``stepping.force_rtol``.
    """
    if problem.stateful:
        raise ValueError(
            "a pressure target is found by a search over static solves; a history-dependent "
            "material needs a travel program"
        )
    s = _Solver(problem, linear_solver, newton, stepping, callback)
    # Pseudo-time is the travel itself (D0): steps carry time = load.
    travel = PistonProgram((0.0, max_load), (0.0, max_load))
    q, load = np.zeros(problem.n_free), 0.0
    while load < max_load - 1e-12 and not (s.steps and s.steps[-1].piston_force >= target_force):
        chunk_end = min(load + chunk, max_load)
        q, load, failure = s.advance(
            q, load, chunk_end, travel, stop=lambda r: r.piston_force >= target_force
        )
        if failure is not None:
            return s.result(q, load, False, failure)
    if not s.steps or s.steps[-1].piston_force < target_force:
        return s.result(
            q,
            load,
            False,
            f"piston force {s.steps[-1].piston_force if s.steps else 0.0:.6g} stays below "
            "the target "
            f"{target_force:.6g} up to the largest travel {max_load:g} D0",
        )
    hi = s.steps[-1]
    lo = (
        s.steps[-2]
        if len(s.steps) > 1
        else StepRecord(0.0, 0, 0.0, 0.0, np.zeros(problem.n_dofs), 0.0)
    )
    q_lo = lo.u[problem.free_dofs]
    mult_lo = problem.multipliers()  # multipliers near the upper state; good start for trials
    f_lo, f_hi = lo.piston_force - target_force, hi.piston_force - target_force
    side = 0
    for _ in range(max_secant):
        trial = lo.load + f_lo * (lo.load - hi.load) / (f_hi - f_lo)
        problem.set_multipliers(mult_lo)
        s.before_update = None  # no Uzawa update leads to these multipliers
        result = s.solve(q_lo, trial)
        if not result.converged:
            return s.result(q_lo, lo.load, False, f"pressure search: {result.reason}")
        q_t, failure = s.equilibrate(result.q, trial)
        if failure is not None:
            return s.result(q_t, trial, False, f"pressure search: {failure}")
        rec = s.record(q_t, trial, result.iterations, trial)
        f_t = rec.piston_force - target_force
        if abs(f_t) <= stepping.force_rtol * target_force:
            return s.result(q_t, trial, True, "converged")
        if f_t < 0:
            lo, q_lo, f_lo = rec, q_t, f_t
            mult_lo = problem.multipliers()
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            hi, f_hi = rec, f_t
            if side == 1:
                f_lo *= 0.5
            side = 1
    return s.result(q_lo, lo.load, False, "pressure search did not converge")
