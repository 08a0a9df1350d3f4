"""Adaptive load stepping along the physical path: the piston program in time."""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from confiner.solver._anderson import AndersonMixer
from confiner.solver._linear import LinearSolver
from confiner.solver._newton import NewtonSettings, Timings, newton_solve
from confiner.solver._program import PistonProgram
from confiner.solver._protocol import NonlinearProblem
from confiner.solver._time_steps import step_bounds

Array = NDArray[np.float64]

#: Each Newton iteration is logged at DEBUG level (``confiner simulate -vv``).
_LOG = logging.getLogger("confiner.solver")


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
    stiffening : float
        Pressure mode: the travel is ramped in displacement control until the
        piston's stiffness (force per travel over the last step) exceeds this
        multiple of its first step's, then the force is ramped ...
    engaged_stiffness : float
        ... and exceeds this absolute stiffness (piston force per travel, E_gel D0 in
        axisymmetry): a share of the gel slab's own stiffness, so that a soft cell
        stiffening as it flattens (force growing faster than the travel) does not
        pass for the gel reaching the glass (0: the relative test alone).
    stall_ratio : float
        Final Uzawa loop: a KKT residual above this fraction of the one two
        updates earlier is a stall (the multipliers cycle) ...
    penalty_growth : float
        ... and multiplies every contact penalty by this factor.
    max_time_step : float
        Largest step in time (the program's units); with it a long segment (a hold)
        is stepped finely enough for a history-dependent law (see :func:`step_bounds`).
    equilibrate_each_step : bool
        Run the contact's Uzawa loop to ``gap_tolerance`` after every step (at the
        full penalties), so that every recorded step is an equilibrium and a
        history-dependent law commits its state from one: the outputs over time
        (:func:`confiner.solver._time_steps.program_stepping` sets it for a program
        in time). Otherwise only the final state is.
    predict_indefinite : bool
        Take a load step's first Newton step with the convexified tangent straight
        away where the last step's first tangent was indefinite (saves the exact
        tangent's factorisation; the 3D models turn it on).
    harden_on_failure : bool
        With ``ramp_penalty`` < 1: the first load step that fails restores the full
        penalties for the rest of the ramp and is retried at its size before it is
        cut back (straight after its first attempt: not from the last state at the
        softened penalties, as a failed step is otherwise). A soft cell under the gel
        in 3D, E_cell/E_gel = 0.1: at 0.3 of the penalty the steps to 0.5 D0 of
        travel crawled, the tangent indefinite; at the full penalty the ramp goes
        through. The 3D models turn it on.
    """

    initial_step: float = 0.1
    min_step: float = 1e-4
    max_step: float = 0.25
    grow: float = 1.5
    easy_iterations: int = 6
    gap_tolerance: float = 1e-7
    max_augmentations: int = 30
    extrapolate: bool = True
    augment_each_step: bool = True
    anderson_depth: int = 5
    chord_resolves: bool = True
    ramp_penalty: float = 1.0
    stiffening: float = 10.0
    engaged_stiffness: float = 0.0
    stall_ratio: float = 0.9
    penalty_growth: float = 4.0
    max_time_step: float = float("inf")
    equilibrate_each_step: bool = False
    predict_indefinite: bool = False
    harden_on_failure: bool = False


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
    #: Whether the last solve from a fresh tangent found its first tangent indefinite.
    first_indefinite: bool = False
    #: The full penalties while the ramp runs at softened ones that a failed step may
    #: restore (``SteppingSettings.harden_on_failure``), else None.
    full_penalties: list[Array] | None = None

    def solve(self, start: Array, load: float, chord: bool = False):
        log = _LOG.debug if _LOG.isEnabledFor(logging.DEBUG) else None
        if log is not None:
            log(f"load {load:.6g}: Newton from {'the last factorisation' if chord else 'start'}")
        # A load step's first tangent is indefinite where its predecessor's was (a soft
        # cell's surface under the gel): with ``predict_indefinite`` it is convexified
        # without factorising the exact one first.
        convex_first = self.stepping.predict_indefinite and self.first_indefinite and not chord
        result = newton_solve(
            self.problem,
            start,
            load,
            self.linear_solver,
            self.newton,
            log=log,
            chord=chord,
            convex_first=convex_first,
        )
        if result.converged and result.first_indefinite is not None:
            self.first_indefinite = result.first_indefinite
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
        still = not problem.stateful and program.value(time0) == program.value(time1)
        largest, smallest = step_bounds(st, span, still)
        q_prev: Array | None = None
        t = 0.0
        dt = dt_prev = largest if still else min(st.initial_step, largest)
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
            if not result.converged and start is not q and self.full_penalties is None:
                result = self.solve(q, load)
            failure = None if result.converged else result.reason
            q_new = result.q
            if failure is None and st.equilibrate_each_step:
                self.before_update = None  # a fresh multiplier history at each step
                q_new, failure = self.equilibrate(q_new, load)
            if failure is not None:
                problem.restore(saved)
                if self.full_penalties is not None:
                    _LOG.info(
                        "load %.6g: %s; the full contact penalties from here on, the step "
                        "retried", load, failure,
                    )  # fmt: skip
                    problem.set_penalties(self.full_penalties)
                    self.full_penalties = None
                    continue
                dt *= 0.5
                if dt < smallest:
                    reached = time0 + t * span
                    reason = (
                        f"load step fell below {smallest:g} of the segment at load "
                        f"{program.value(reached):.6g}: {failure}"
                    )
                    return q, reached, reason
                continue
            q_prev, q = q, q_new
            t += dt
            dt_prev = dt
            if st.augment_each_step and not st.equilibrate_each_step:
                self.before_update = problem.multipliers()
                problem.update_multipliers(problem.displacement(q, load))
            rec = self.record(q, load, result.iterations, time)
            if stop is not None and stop(rec):
                return q, time, None
            if result.iterations <= st.easy_iterations:
                dt = min(dt * st.grow, largest)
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
        history: list[float] = []  # KKT residuals since the penalties last changed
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
            history.append(kkt)
            if len(history) > 2 and kkt > st.stall_ratio * history[-3]:
                # No progress over two updates: the multipliers cycle. The contact holds
                # a state of negative stiffness k (a soft cell squeezed between gel and
                # glass), and an Uzawa update multiplies an error by k / (k + p), which
                # is below -1 when -k > p / 2. Stiffer penalties make it a contraction
                # (the method of multipliers' penalty increase; the KKT state, and so
                # the answer, does not depend on the penalty).
                problem.set_penalties([st.penalty_growth * p for p in problem.penalties()])
                mixer = AndersonMixer(st.anderson_depth, 1.0 / _flat(problem.penalties()))
                history.clear()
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
    # Softened penalties during the ramp only when no step is equilibrated: then
    # nothing else changes them until the final loop. With equilibrated steps the
    # Uzawa loops may grow them (a stall), and that growth is kept: resetting it
    # before the final loop restarted Newton from a state the original penalties
    # do not hold (a liquid drop between plates, penalty grown 256-fold in the holds).
    softened = stepping.ramp_penalty != 1.0 and not stepping.equilibrate_each_step
    if softened:
        problem.set_penalties([stepping.ramp_penalty * p for p in full])
        if stepping.harden_on_failure:
            s.full_penalties = full
    q = np.zeros(problem.n_free)
    try:
        for time0, time1 in program.segments():
            q, reached, failure = s.advance(q, time0, time1, program)
            if failure is not None:
                return s.result(q, program.value(reached), False, failure)
    finally:
        if softened:
            problem.set_penalties(full)
    final_load, end = program.final_value, program.end_time
    if stepping.ramp_penalty != 1.0 or stepping.equilibrate_each_step:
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
) -> RampResult:
    """Ramp a dead piston force from 0 to ``target_force`` (the pressure mode).

    ``problem`` is force-controlled (:class:`confiner.model._piston.PistonForceProblem`):
    its load is the piston force and its last unknown the piston's displacement, so
    each Newton solve finds the travel with the rest of the state (the ramp and the
    final Uzawa loop of :func:`ramp`). The result, the step records and the callback
    speak the base problem's language: its free DOFs and the travel as the load.
    A travel beyond ``max_load`` (D0) fails.
    """
    if problem.stateful:
        raise ValueError(
            "a pressure target is reached by a force ramp of static solves; a "
            "history-dependent material needs a travel program"
        )

    def as_travel(rec: StepRecord) -> StepRecord:
        # The gel top moves by -delta: the load of a step is its travel.
        travel = float(-rec.u[problem.loaded_dofs[0]])  # type: ignore[attr-defined]
        return StepRecord(travel, rec.iterations, rec.piston_force, rec.energy, rec.u, rec.time)

    def report(rec: StepRecord) -> None:
        if callback is not None:
            callback(as_travel(rec))

    result = _force_ramp(problem, target_force, max_load, linear_solver, newton, stepping, report)
    result.steps = [as_travel(rec) for rec in result.steps]
    return in_base_terms(problem, result, result.q, max_load)


def in_base_terms(
    problem: NonlinearProblem, result: RampResult, q: Array, max_load: float
) -> RampResult:
    """``result`` of a force-controlled ``problem`` ending at ``q``, in the base problem's
    terms: its free DOFs as the state and the travel as the load; a travel beyond
    ``max_load`` (D0) fails."""
    travel = problem.travel(q)  # type: ignore[attr-defined]
    result.q = problem.base_unknowns(q)  # type: ignore[attr-defined]
    result.load = travel
    if result.converged and travel > max_load:
        result.converged = False
        result.reason = (
            f"the piston travel {travel:.4g} D0 exceeds the largest allowed {max_load:g} D0"
        )
    return result


def _force_ramp(
    problem: NonlinearProblem,
    target_force: float,
    max_travel: float,
    linear_solver: LinearSolver,
    newton: NewtonSettings,
    stepping: SteppingSettings,
    callback: StepCallback,
) -> RampResult:
    """Displacement control while the piston is soft, then the force ramp.

    The travel is ramped (stable before the gel bears on anything but the cell)
    until the piston force reaches the target or the piston stiffens
    ``stepping.stiffening``-fold over its first step and beyond
    ``stepping.engaged_stiffness`` (the gel reaching the glass:
    from here a step in travel is a large step in force, and the force is the
    better-conditioned load); then the force is ramped from that state. Pseudo-time:
    the travel (D0) while it is driven, then from 1 to 2 while the force goes from
    the engaged one to the target.
    """
    base = problem.base  # type: ignore[attr-defined]
    engage = _Solver(base, linear_solver, newton, stepping, callback)
    first: list[float] = []

    def soft_enough(rec: StepRecord) -> bool:
        if rec.piston_force >= target_force:
            return True
        previous = engage.steps[-2] if len(engage.steps) > 1 else None
        if previous is None:
            first.append(rec.piston_force / rec.load)
            return False
        stiffness = (rec.piston_force - previous.piston_force) / (rec.load - previous.load)
        relative = stepping.stiffening * max(first[0], 1e-300)
        return stiffness > max(relative, stepping.engaged_stiffness)

    travel_program = PistonProgram((0.0, max_travel), (0.0, max_travel))
    q, travel = np.zeros(base.n_free), 0.0
    failure = None
    while travel < max_travel and not (engage.steps and soft_enough(engage.steps[-1])):
        end = min(travel + 0.5, max_travel)
        q, travel, failure = engage.advance(q, travel, end, travel_program, stop=soft_enough)
        if failure is not None:
            break
    if (
        failure is None
        and len(engage.steps) > 1
        and engage.steps[-1].piston_force > target_force > engage.steps[-2].piston_force
    ):
        # The last travel step overshot the target: the force ramp starts from the step
        # before (loading up to the target), not from the overshoot (unloading a soft
        # cell squeezed between gel and glass failed: E_cell/E_gel = 0.07, P/E_gel =
        # 0.0033, line search failed on the way down). The contact multipliers stay
        # those of the last update, an estimate the final Uzawa loop corrects.
        engage.steps.pop()
        travel = engage.steps[-1].load
        q = engage.steps[-1].u[base.free_dofs].copy()
    s = _Solver(problem, linear_solver, newton, stepping, callback)
    s.iterations, s.timings = engage.iterations, engage.timings
    s.convexified_steps, s.chord_steps = engage.convexified_steps, engage.chord_steps
    s.steps = list(engage.steps)
    if failure is not None:
        return s.result(problem.unknowns(q, travel), 0.0, False, failure)  # type: ignore[attr-defined]
    q_f = problem.unknowns(q, travel)  # type: ignore[attr-defined]
    force = engage.steps[-1].piston_force
    # The force program: from the engaged force at pseudo-time 1 to the target at 2
    # (down to it only if the first travel step overshot).
    force_program = PistonProgram((0.0, 1.0, 2.0), (0.0, force, target_force), kind="pressure")
    q_f, _, failure = s.advance(q_f, 1.0, 2.0, force_program)
    if failure is not None:
        return s.result(q_f, target_force, False, failure)
    q_f, failure = s.equilibrate(q_f, target_force)
    if failure is not None:
        return s.result(q_f, target_force, False, failure)
    if s.steps:
        s.steps.pop()
    s.record(q_f, target_force, 0, 2.0)
    return s.result(q_f, target_force, True, "converged")
