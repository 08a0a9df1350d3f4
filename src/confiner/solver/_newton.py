"""Newton-Raphson with an energy line search and validity checks."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from confiner.solver._linear import LinearSolver
from confiner.solver._low_rank import shift_diagonal
from confiner.solver._protocol import NonlinearProblem

Array = NDArray[np.float64]


#: Relative size of an energy change the energy's evaluation still resolves: a step
#: whose predicted decrease is below it is judged by the residual instead.
ENERGY_RESOLUTION = 1e-10


@dataclass(frozen=True)
class NewtonSettings:
    """Convergence criteria and limits of one Newton solve.

    Parameters
    ----------
    residual_rtol : float
        Converged when ||R|| <= residual_rtol * ||f_int|| (all DOFs, reactions included)
        or ||R|| <= residual_atol ...
    residual_atol : float
        Absolute residual tolerance (units E_gel D0^2), above the round-off floor of
        the assembled forces, or the last step's Newton decrement -R.dq is below
        1e-14 |E| (energy round-off) with ||R|| within 1e3 of the tolerance ...
    increment_atol : float
        ... and the last increment's largest component is below this (in D0).
    max_iterations : int
        Iterations before the solve is declared failed.
    min_jacobian : float
        Smallest admissible volume ratio at any node, sample or Gauss point.
    line_search_steps : int
        Halvings of the step before the line search gives up.
    max_chord_steps : int
        Chord steps (old factorisation) at most per solve, when asked for.
    chord_contraction : float
        Chord steps continue while each cuts the residual norm by this factor.
    convexify : bool
        Where the tangent is indefinite, take the Newton step with its
        convexified form instead (every element and contact block projected onto
        the PSD cone, see :meth:`NonlinearProblem.tangent`) ...
    crawl_steps : int
        ... unless that many convexified steps in a row have each cut the residual
        by less than ``crawl_ratio``: then the exact tangent is shifted just enough
        to be positive definite (:func:`_shifted_exact_step`) until a step is taken
        whose tangent is positive definite (0: never).
    crawl_ratio : float
        See ``crawl_steps``.
    tail_chord : bool
        After an exact Newton step that cut the residual by ``chord_contraction``
        or more (the quadratic tail), try chord steps with its factorisation
        before the next tangent: a back-substitution each instead of a tangent and
        a factorisation, for as long as each cuts the residual by
        ``chord_contraction``. The 3D models turn it on (a factorisation costs
        more there than the residuals and line search of a step).
    krylov_steps : int
        Where an exact tangent would be factorised after the first iteration, first
        try conjugate gradients on it, preconditioned by the last factorisation, for
        at most this many iterations (0: never): the exact Newton step without a
        factorisation where the tangent changed little. A direction of non-positive
        curvature, or no convergence to ``krylov_rtol``, falls back to the
        factorisation (and its inertia, and the convexified tangent).
    krylov_rtol : float
        The preconditioned step's relative residual.
    """

    residual_rtol: float = 1e-9
    residual_atol: float = 1e-9
    increment_atol: float = 1e-6
    max_iterations: int = 50
    min_jacobian: float = 1e-3
    line_search_steps: int = 14
    max_chord_steps: int = 10
    chord_contraction: float = 0.1
    convexify: bool = True
    crawl_steps: int = 5
    crawl_ratio: float = 0.5
    tail_chord: bool = False
    krylov_steps: int = 0
    krylov_rtol: float = 1e-3


#: Shifts tried by :func:`_shifted_exact_step`, as multiples of diag(|K|).
SHIFTS = tuple(10.0**k for k in range(-8, 1))


@dataclass
class Timings:
    """Wall-time split of a solve (seconds)."""

    assembly: float = 0.0
    solve: float = 0.0
    contact: float = 0.0
    line_search: float = 0.0

    def add(self, other: Timings) -> None:
        """Accumulate another record."""
        self.assembly += other.assembly
        self.solve += other.solve
        self.contact += other.contact
        self.line_search += other.line_search


@dataclass
class NewtonResult:
    """Outcome of a Newton solve at fixed load and multipliers."""

    q: Array
    converged: bool
    iterations: int
    residual: float
    reason: str
    timings: Timings = field(default_factory=Timings)
    chord_steps: int = 0
    #: Iterations whose step came from the convexified tangent.
    convexified: int = 0
    #: Iterations whose step came from preconditioned conjugate gradients (no
    #: factorisation, see ``NewtonSettings.krylov_steps``).
    krylov: int = 0
    #: Whether the first iteration's tangent was indefinite (so convexified); None
    #: where the first step was a chord step.
    first_indefinite: bool | None = None


def _indefinite(linear_solver: LinearSolver, slope: float) -> bool:
    """Whether the last factorised tangent is indefinite.

    From the factorisation's inertia where the solver gives it (PARDISO);
    otherwise only a step that does not descend tells.
    """
    negative = linear_solver.negative_eigenvalues
    if negative is None:
        return not (np.isfinite(slope) and slope < 0.0)
    return negative > 0


def _preconditioned_step(
    linear_solver: LinearSolver, K: Any, R: Array, rtol: float, max_iterations: int
) -> tuple[Array | None, bool]:
    """Conjugate gradients on K dq = -R preconditioned by the last factorisation.

    Returns (dq, indefinite): dq None where the residual stays above ``rtol`` |R|
    after ``max_iterations`` or a direction of non-positive curvature appears; then
    ``indefinite`` says whether it did (p^T K p <= 0 proves K is not positive
    definite).
    """
    r = -R.copy()
    z = linear_solver.solve_again(r)
    if z is None:
        return None, False
    x = np.zeros_like(R)
    p = z.copy()
    rz = float(r @ z)
    if not (np.isfinite(rz) and rz > 0.0):
        return None, False  # the preconditioner itself is not positive definite
    target = rtol * float(np.linalg.norm(R))
    for _ in range(max_iterations):
        Kp = K @ p
        curvature = float(p @ Kp)
        if not np.isfinite(curvature):
            return None, False
        if curvature <= 0.0:
            return None, True
        step = rz / curvature
        x += step * p
        r -= step * Kp
        if float(np.linalg.norm(r)) <= target:
            return x, False
        z = linear_solver.solve_again(r)
        assert z is not None
        rz_new = float(r @ z)
        if not (np.isfinite(rz_new) and rz_new > 0.0):
            return None, False
        p = z + (rz_new / rz) * p
        rz = rz_new
    return None, False


def _shifted_exact_step(
    linear_solver: LinearSolver, K: Any, R: Array, start: int
) -> tuple[Array, float, int]:
    """The step of the exact tangent shifted by the smallest ``SHIFTS[k] diag(|K|)``,
    ``k >= start``, whose factorisation has no negative eigenvalue (a
    Levenberg-Marquardt step): (step, slope R.dq, k), or the last one tried.

    Where the convexified tangent is much stiffer than the exact one along a soft
    mode (projected Newton then crawls: on a very soft cell pinched at its rim,
    637 of 734 iterations lowered the energy by ~1e-8 each), the shifted exact
    tangent keeps that mode soft and its step follows it.
    """
    diag = np.abs(K.diagonal()) + 1e-300
    k = start
    while True:
        dq = -linear_solver.solve(shift_diagonal(K, SHIFTS[k] * diag), R)
        slope = float(R @ dq)
        negative = linear_solver.negative_eigenvalues
        definite = negative == 0 if negative is not None else slope < 0.0
        if (definite and np.isfinite(slope) and slope < 0.0) or k == len(SHIFTS) - 1:
            return dq, slope, k
        k += 1


def newton_solve(
    problem: NonlinearProblem,
    q0: Array,
    load: float,
    linear_solver: LinearSolver,
    settings: NewtonSettings,
    log: Callable[[str], None] | None = None,
    chord: bool = False,
    convex_first: bool = False,
) -> NewtonResult:
    """Minimise the total energy at fixed load from the start point ``q0``.

    With ``chord``, the solve first reuses the linear solver's last factorisation
    (chord, or modified-Newton, steps: one back-substitution each instead of a
    tangent assembly and a factorisation) while each full step is accepted and
    cuts the residual by ``settings.chord_contraction``; then full Newton steps.
    Meant for re-solves after a small change of the problem (a multiplier
    update) from an equilibrium whose tangent was just factorised. The
    convergence test is the same either way.

    With ``convex_first`` the first iteration takes the convexified tangent
    straight away, without factorising the exact one to find it indefinite (for
    a load step whose predecessor's first tangent was indefinite: the result's
    ``first_indefinite``).

    Where the tangent is indefinite (``settings.convexify``; PARDISO's inertia
    shows negative eigenvalues), the step is taken with the convexified
    tangent: projected Newton. The exact Newton step of an indefinite tangent
    heads for a saddle of the quadratic model, and on a soft cell it folded
    surface elements at full length, so that the line search crawled at
    1/8-steps for 15-40 iterations per load step (a soft cell's surface
    elements under compression, and the contact pressure on the curved cell
    surface, have negative stiffness). Near a stable equilibrium the tangent
    is positive definite and the exact step (quadratic convergence) is used.
    """
    timings = Timings()
    q = q0.copy()
    u = problem.displacement(q, load)
    if problem.min_jacobian(u) <= settings.min_jacobian:
        return NewtonResult(q, False, 0, np.inf, "start point has an inverted element", timings)
    energy = problem.energy(u).total
    t0 = time.perf_counter()
    R, f_int = problem.gradient(u)
    timings.assembly += time.perf_counter() - t0
    res_norm = float(np.linalg.norm(R))
    iteration = 0  # full Newton iterations (a tangent and a factorisation each)
    chord_steps = 0
    convexified = 0
    chord_ok = chord
    crawling = 0  # convexified steps in a row that barely cut the residual
    shift = 0  # where the next shifted exact step starts in SHIFTS
    first_indefinite: bool | None = None
    krylov = 0
    # The last factorisation can precondition the exact tangent (see krylov_steps).
    krylov_ok = chord
    while True:
        convexified_now = False
        shifted_now = False
        krylov_now = False
        use_chord = chord_ok and chord_steps < settings.max_chord_steps
        if use_chord:
            t0 = time.perf_counter()
            back = linear_solver.solve_again(R)
            timings.solve += time.perf_counter() - t0
            if back is None:
                use_chord = chord_ok = False
            else:
                dq = -back
                slope = float(R @ dq)
                if not (np.isfinite(slope) and slope < 0.0):
                    use_chord = chord_ok = False
        if not use_chord:
            if iteration >= settings.max_iterations:
                return NewtonResult(
                    q, False, iteration, res_norm, "too many iterations", timings, chord_steps,
                    convexified,
                )  # fmt: skip
            iteration += 1
            predicted = convex_first and settings.convexify and iteration == 1
            t0 = time.perf_counter()
            K = (
                problem.tangent(u, geometric=True, convex=True)
                if predicted
                else problem.tangent(u, geometric=True)
            )
            timings.assembly += time.perf_counter() - t0
            t0 = time.perf_counter()
            convex_assembly = 0.0
            if settings.krylov_steps and krylov_ok and not predicted and (iteration > 1 or chord):
                step_k, indefinite = _preconditioned_step(
                    linear_solver, K, R, settings.krylov_rtol, settings.krylov_steps
                )
                if indefinite and settings.convexify:
                    # Proven indefinite: convexify without factorising the exact tangent
                    # (the iterations on the convexified one, which is positive
                    # semi-definite, cannot meet negative curvature).
                    t1 = time.perf_counter()
                    K = problem.tangent(u, geometric=True, convex=True)
                    convex_assembly = time.perf_counter() - t1
                    timings.assembly += convex_assembly
                    predicted = True  # taken as a convexified step below
                    step_k, _ = _preconditioned_step(
                        linear_solver, K, R, settings.krylov_rtol, settings.krylov_steps
                    )
                if step_k is not None and float(R @ step_k) < 0.0:
                    dq, slope, krylov_now = step_k, float(R @ step_k), True
                    krylov += 1
                else:
                    krylov_ok = False  # until the next positive definite factorisation
            try:
                if not krylov_now:
                    dq = -linear_solver.solve(K, R)
                    slope = float(R @ dq)
                crawl = 0 < settings.crawl_steps <= crawling
                if predicted:
                    convexified += 1
                    convexified_now = True
                elif krylov_now:
                    pass  # positive curvature throughout: the exact step
                elif settings.convexify and crawl and _indefinite(linear_solver, slope):
                    dq, slope, k = _shifted_exact_step(linear_solver, K, R, shift)
                    shift = max(k - 1, 0)
                    shifted_now = True
                elif settings.convexify and _indefinite(linear_solver, slope):
                    t1 = time.perf_counter()
                    K = problem.tangent(u, geometric=True, convex=True)
                    convex_assembly = time.perf_counter() - t1
                    timings.assembly += convex_assembly
                    dq = -linear_solver.solve(K, R)
                    slope = float(R @ dq)
                    convexified += 1
                    convexified_now = True
                if not np.isfinite(slope) or slope >= 0.0:
                    # Still no descent (or no convexification): shift the tangent by
                    # tau * diag(|K|) until the step descends (Levenberg-Marquardt).
                    diag = np.abs(K.diagonal()) + 1e-300
                    for tau in (1e-6, 1e-4, 1e-2, 1.0):
                        dq = -linear_solver.solve(shift_diagonal(K, tau * diag), R)
                        slope = float(R @ dq)
                        if np.isfinite(slope) and slope < 0.0:
                            break
            except RuntimeError as exc:  # singular factorisation
                return NewtonResult(
                    q, False, iteration, res_norm, f"linear solve failed: {exc}", timings,
                    chord_steps, convexified,
                )  # fmt: skip
            timings.solve += time.perf_counter() - t0 - convex_assembly
            if iteration == 1 and first_indefinite is None:
                first_indefinite = convexified_now or shifted_now
            if not (krylov_now or convexified_now or shifted_now):
                krylov_ok = True  # an exact, positive definite factorisation
            if not np.isfinite(slope) or slope >= 0.0:
                return NewtonResult(
                    q, False, iteration, res_norm, "no descent direction", timings, chord_steps,
                    convexified,
                )  # fmt: skip
        t0 = time.perf_counter()
        accepted = False
        folds = False  # the last trial was rejected for a fold (det F at the floor)
        alpha = 1.0
        # A chord step is taken whole or not at all: if the old factorisation does not
        # give a full step that lowers the energy, a fresh tangent will do better.
        for _ in range(1 if use_chord else settings.line_search_steps):
            q_try = q + alpha * dq
            u_try = problem.displacement(q_try, load)
            # A trial with J <= 0 at a node, sample or Gauss point has infinite energy
            # and is rejected before any stress is evaluated at it (log J of a negative
            # J: NaN forces and a RuntimeWarning, which the test suite turns into an
            # error; seen in about one fast-suite run in four on the E_cell/E_gel =
            # 0.01 regression case while only the 5x5 samples were checked). The
            # energy guard stays for problems whose check is coarser.
            e_try = np.inf
            folds = not problem.min_jacobian(u_try) > settings.min_jacobian  # NaN folds too
            if not folds:
                e_try = problem.energy(u_try).total
            if np.isfinite(e_try):
                roundoff = 1e-12 * max(1.0, abs(energy))
                if e_try <= energy + 1e-4 * alpha * slope + roundoff:
                    accepted = True
                    break
                R_try, _ = problem.gradient(u_try)
                if np.linalg.norm(R_try) < 0.5 * res_norm and e_try <= energy + roundoff:
                    accepted = True
                    break
                # The predicted decrease is below what the energy resolves (its sum over
                # the elements carries ~1e-12 of round-off): the residual is the merit.
                # The absolute floor of ``roundoff`` hides this at the model's own scale;
                # the same model in um (lengths x 15, energy x 3375) rejected exact
                # Newton steps at |R| 2e-5 down to alpha 6e-5 and cut the load step back.
                if -slope <= ENERGY_RESOLUTION * abs(energy) and np.linalg.norm(R_try) < res_norm:
                    accepted = True
                    break
            alpha *= 0.5
        timings.line_search += time.perf_counter() - t0
        if log is not None:
            kind = "chord" if use_chord else "newton"
            kind = "convexified" if convexified_now else "shifted" if shifted_now else kind
            kind = "krylov" if not use_chord and krylov_now else kind
            log(
                f"{kind} {iteration}: |R| {res_norm:.3e} slope {slope:.3e} "
                f"alpha {alpha:.3g} accepted {accepted} energy {energy:.12e}"
            )
        if not accepted:
            if use_chord:
                chord_ok = False
                continue
            return NewtonResult(
                q,
                False,
                iteration,
                res_norm,
                (
                    f"line search failed: the shortest step still folds an element (det F "
                    f"<= {settings.min_jacobian:g} at a node or sample point)"
                    if folds
                    else "line search failed"
                ),
                timings,
                chord_steps,
                convexified,
            )
        chord_steps += use_chord
        q, u, energy = q_try, u_try, e_try
        previous = res_norm
        t0 = time.perf_counter()
        R, f_int = problem.gradient(u)
        timings.assembly += time.perf_counter() - t0
        res_norm = float(np.linalg.norm(R))
        if use_chord and res_norm > settings.chord_contraction * previous:
            chord_ok = False  # contracting too slowly: back to full Newton steps
        elif (
            settings.tail_chord
            and not (use_chord or convexified_now or shifted_now)
            and alpha == 1.0
            and res_norm <= settings.chord_contraction * previous
        ):
            chord_ok = True  # the quadratic tail: its factorisation will do for a while
        if convexified_now:
            crawling = crawling + 1 if res_norm > settings.crawl_ratio * previous else 0
        elif not (use_chord or shifted_now):
            crawling = 0  # a positive definite tangent: projected Newton again
        scale = max(float(np.linalg.norm(f_int)), 1e-14)
        step = alpha * float(np.abs(dq).max())
        # Above round-off: 100 x eps x |sum of absolute element forces| (big far-field
        # elements with 2 pi r weights put the floor near 1e-9 on fine meshes).
        floor = 100.0 * problem.roundoff_floor
        tol = max(settings.residual_rtol * scale, settings.residual_atol, floor)
        small = res_norm <= tol
        # Energy criterion: the Newton decrement -R.dq of the step just taken (twice the
        # predicted energy gain) below 1e-14 |E| is far under the energy's round-off
        # (~1e-11 |E| measured): the residual has reached its noise floor (it hovered
        # at 1.1e-9 against a 1e-9 tolerance on a 17k-node mesh, contact forces adding
        # round-off the element-force floor does not count).
        at_noise = -slope <= 1e-14 * abs(energy) and res_norm <= 1e3 * tol
        if (small or at_noise) and step <= settings.increment_atol:
            return NewtonResult(
                q,
                True,
                iteration,
                res_norm / scale,
                "converged",
                timings,
                chord_steps,
                convexified,
                krylov=krylov,
                first_indefinite=first_indefinite,
            )
        if not np.isfinite(res_norm):
            return NewtonResult(
                q,
                False,
                iteration,
                res_norm,
                "residual is not finite",
                timings,
                chord_steps,
                convexified,
            )
