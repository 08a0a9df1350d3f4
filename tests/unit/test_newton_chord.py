"""Chord steps (the last factorisation reused) reach the same minimiser as Newton."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
import scipy.sparse as sp

from confiner.solver import NewtonSettings, make_linear_solver, newton_solve


@dataclass
class _Energy:
    total: float


class _QuarticProblem:
    """E(q) = sum(q^2 / 2 + c q^4 / 4) - b.q on a chain of springs (a smooth convex energy)."""

    roundoff_floor = 0.0

    def __init__(self, n: int, b_scale: float) -> None:
        rng = np.random.default_rng(3)
        self.b = b_scale * rng.normal(size=n)
        self.c = 0.5 + rng.random(n)
        self.L = sp.diags([-0.5, 2.0, -0.5], [-1, 0, 1], shape=(n, n)).tocsr()
        self.tangents = 0

    def displacement(self, q: np.ndarray, load: float) -> np.ndarray:
        return q.copy()

    def min_jacobian(self, u: np.ndarray) -> float:
        return 1.0

    def energy(self, u: np.ndarray) -> _Energy:
        return _Energy(float(0.5 * u @ (self.L @ u) + np.sum(self.c * u**4) / 4 - self.b @ u))

    def gradient(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        R = self.L @ u + self.c * u**3 - self.b
        return R, self.L @ u + self.c * u**3

    def tangent(self, u: np.ndarray, geometric: bool = True) -> sp.csr_matrix:
        self.tangents += 1
        return (self.L + sp.diags(3.0 * self.c * u**2)).tocsr()


@pytest.mark.parametrize("name", ["superlu", "auto"])
def test_a_re_solve_after_a_small_change_uses_chord_steps(name: str) -> None:
    settings = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10)
    solver = make_linear_solver(name)
    first = _QuarticProblem(50, 1.0)
    start = newton_solve(first, np.zeros(50), 1.0, solver, settings)  # type: ignore[arg-type]
    assert start.converged and start.chord_steps == 0
    # A small change of the problem (as a multiplier update is), re-solved both ways.
    changed = _QuarticProblem(50, 1.0)
    changed.b = first.b * (1.0 + 1e-3)
    chord = newton_solve(changed, start.q, 1.0, solver, settings, chord=True)  # type: ignore[arg-type]
    fresh = _QuarticProblem(50, 1.0)
    fresh.b = changed.b
    newton = newton_solve(fresh, start.q, 1.0, make_linear_solver(name), settings)  # type: ignore[arg-type]
    assert chord.converged and newton.converged
    assert chord.chord_steps >= 1
    assert chord.iterations < newton.iterations  # fewer factorisations
    assert changed.tangents == chord.iterations
    assert np.allclose(chord.q, newton.q, rtol=0, atol=1e-10)


def test_chord_steps_stop_when_they_contract_slowly() -> None:
    """A big change: the old factorisation contracts poorly, so Newton takes over."""
    settings = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10)
    solver = make_linear_solver("superlu")
    first = _QuarticProblem(50, 0.1)
    start = newton_solve(first, np.zeros(50), 1.0, solver, settings)  # type: ignore[arg-type]
    changed = _QuarticProblem(50, 3.0)  # far stronger load: the tangent changes a lot
    chord = newton_solve(changed, start.q, 1.0, solver, settings, chord=True)  # type: ignore[arg-type]
    assert chord.converged
    assert chord.chord_steps <= 2
    R, _ = changed.gradient(chord.q)
    assert np.linalg.norm(R) < 1e-10


def test_tail_chord_steps_reach_the_same_minimiser_with_fewer_tangents() -> None:
    """``tail_chord``: after an exact step that contracted strongly, the next steps reuse
    its factorisation while they contract; same minimiser, fewer tangents."""
    plain = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10)
    tail = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10, tail_chord=True)
    a, b = _QuarticProblem(50, 2.0), _QuarticProblem(50, 2.0)
    newton = newton_solve(a, np.zeros(50), 1.0, make_linear_solver("superlu"), plain)  # type: ignore[arg-type]
    chord = newton_solve(b, np.zeros(50), 1.0, make_linear_solver("superlu"), tail)  # type: ignore[arg-type]
    assert newton.converged and chord.converged
    assert newton.chord_steps == 0 and chord.chord_steps >= 1
    assert b.tangents == chord.iterations < a.tangents == newton.iterations
    assert np.allclose(chord.q, newton.q, rtol=0, atol=1e-10)
    R, _ = b.gradient(chord.q)
    assert np.linalg.norm(R) <= 1e-12


class _DoubleWell(_QuarticProblem):
    """E = sum(c q^4 / 4 - q^2 / 2) - b.q + chain: indefinite at q = 0."""

    def __init__(self) -> None:
        super().__init__(20, 0.3)
        self.L = 0.1 * self.L
        self.requests: list[bool] = []

    def energy(self, u: np.ndarray) -> _Energy:
        e = 0.5 * u @ (self.L @ u) + np.sum(self.c * u**4 / 4 - u**2 / 2) - self.b @ u
        return _Energy(float(e))

    def gradient(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        f = self.L @ u + self.c * u**3 - u
        return f - self.b, f

    def tangent(self, u: np.ndarray, geometric: bool = True, convex: bool = False):  # type: ignore[override]
        self.requests.append(convex)
        d = 3.0 * self.c * u**2 - 1.0
        return (self.L + sp.diags(np.maximum(d, 0.0) if convex else d)).tocsr()


def test_convex_first_skips_the_exact_tangent_of_the_first_iteration() -> None:
    """``convex_first``: the first iteration asks for the convexified tangent only (no
    exact factorisation to find it indefinite), the rest as usual; the same minimiser.
    Without it the first iteration factorises the exact tangent, finds it indefinite
    (PARDISO's inertia) and reports that."""
    settings = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10)
    q0 = np.full(20, 0.05)
    usual, predicted = _DoubleWell(), _DoubleWell()
    first = newton_solve(usual, q0, 1.0, make_linear_solver("auto"), settings)  # type: ignore[arg-type]
    second = newton_solve(
        predicted, q0, 1.0, make_linear_solver("auto"), settings, convex_first=True
    )  # type: ignore[arg-type]
    assert first.converged and second.converged
    assert usual.requests[:2] == [False, True] and first.first_indefinite
    assert predicted.requests[0] is True and second.convexified >= 1
    assert len(predicted.requests) < len(usual.requests)
    assert np.allclose(first.q, second.q, rtol=0, atol=1e-9)


class _CountingSolver:
    """A linear solver that counts its factorisations."""

    def __init__(self, name: str) -> None:
        self.inner = make_linear_solver(name)
        self.name = self.inner.name
        self.factorisations = 0

    @property
    def negative_eigenvalues(self):  # type: ignore[no-untyped-def]
        return self.inner.negative_eigenvalues

    def solve(self, K, b):  # type: ignore[no-untyped-def]
        self.factorisations += 1
        return self.inner.solve(K, b)

    def solve_again(self, b):  # type: ignore[no-untyped-def]
        return self.inner.solve_again(b)


@pytest.mark.parametrize("problem", ["convex", "double well"])
def test_krylov_steps_take_the_newton_step_without_a_factorisation(problem: str) -> None:
    """``krylov_steps``: after the first iteration, conjugate gradients preconditioned by
    the last factorisation give the Newton step of the new tangent (a direction of
    negative curvature sends the step to the convexified tangent instead); the same
    minimiser with fewer factorisations."""
    plain = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10)
    krylov = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10, krylov_steps=20)
    results = []
    for settings in (plain, krylov):
        p = _QuarticProblem(50, 2.0) if problem == "convex" else _DoubleWell()
        q0 = np.zeros(50) if problem == "convex" else np.full(20, 0.05)
        solver = _CountingSolver("auto")
        result = newton_solve(p, q0, 1.0, solver, settings)  # type: ignore[arg-type]
        assert result.converged
        R, _ = p.gradient(result.q)
        assert np.linalg.norm(R) <= 1e-12
        results.append((result, solver.factorisations))
    (first, n_plain), (second, n_krylov) = results
    assert first.krylov == 0 and second.krylov >= 1
    assert n_krylov < n_plain
    assert np.allclose(first.q, second.q, rtol=0, atol=1e-9)


def test_krylov_step_that_meets_negative_curvature_convexifies_without_factorising() -> None:
    """Conjugate gradients on an indefinite tangent meet p^T K p <= 0, which proves it
    indefinite: the step is taken on the convexified tangent, and the exact one is
    never factorised."""
    settings = NewtonSettings(residual_atol=1e-12, increment_atol=1e-10, krylov_steps=20)
    solver = _CountingSolver("auto")
    well = _DoubleWell()
    settled = newton_solve(well, np.full(20, 0.05), 1.0, solver, settings)  # type: ignore[arg-type]
    assert settled.converged  # its last factorisation: a positive definite tangent
    well.requests.clear()
    before = solver.factorisations
    log: list[str] = []
    # From the indefinite start again, re-solving on the last factorisation (as an Uzawa
    # re-solve does).
    again = newton_solve(well, np.full(20, 0.05), 1.0, solver, settings, log=log.append, chord=True)  # type: ignore[arg-type]
    # A minimum (of the double well's many: the path differs from the first solve's).
    assert again.converged
    R, _ = well.gradient(again.q)
    assert np.linalg.norm(R) <= 1e-12
    assert np.linalg.eigvalsh(well.tangent(again.q).toarray()).min() > 0.0
    first = next(line for line in log if not line.startswith("chord"))
    assert first.startswith(("convexified 1", "krylov 1"))
    # The first iteration's exact tangent was assembled, found indefinite by the
    # iterations, and not factorised: the convexified one was taken instead.
    assert well.requests[:2] == [False, True]
    assert again.convexified >= 1 and again.krylov >= 1
    assert solver.factorisations - before < again.iterations


class _FoldingProblem(_QuarticProblem):
    """The quartic chain whose minimiser lies where an element would fold: min_jacobian
    is 1 - max(q) / q_fold, so every state with a component at q_fold or beyond is out
    of bounds, while the energy keeps falling towards the minimiser beyond it."""

    def __init__(self, q_fold: float) -> None:
        super().__init__(5, 5.0)
        self.b = np.full(5, 5.0)
        self.q_fold = q_fold

    def min_jacobian(self, u: np.ndarray) -> float:
        return 1.0 - float(np.max(u)) / self.q_fold


def test_a_line_search_stopped_by_a_fold_says_so() -> None:
    """Newton heads past the fold (the minimiser has q > q_fold): the line search shrinks
    its steps to stay unfolded until none is left, and the reason names the fold."""
    problem = _FoldingProblem(q_fold=0.5)
    settings = NewtonSettings(residual_atol=1e-12, increment_atol=1e-14, max_iterations=200)
    result = newton_solve(problem, np.zeros(5), 1.0, make_linear_solver("superlu"), settings)  # type: ignore[arg-type]
    assert not result.converged
    assert result.reason.startswith("line search failed: the shortest step still folds an element")
    assert problem.min_jacobian(result.q) > settings.min_jacobian
    # Without the fold the same problem converges: the message is the fold's alone.
    free = _FoldingProblem(q_fold=1e9)
    assert newton_solve(free, np.zeros(5), 1.0, make_linear_solver("superlu"), settings).converged  # type: ignore[arg-type]
