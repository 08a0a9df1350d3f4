"""Checks every forward result must pass (verification.md 5.2, 5.8-5.10) on the small model."""

import numpy as np
import pytest

from confiner import simulate
from confiner.model import build_model
from confiner.results import lateral_diameter
from confiner.solver import NewtonSettings, SteppingSettings, make_linear_solver, ramp
from tests.conftest import small_config


def test_result_is_a_valid_equilibrium(small_result, small_model, record) -> None:
    r = small_result
    assert r.status == "converged", r.reason
    model = small_model
    x = model.problem.positions(r.steps[-1].u)
    record(
        "no penetration, non-negative contact pressure (small model, ratio 1)",
        f"max penetration {r.max_penetration:.1e} D0, min pressure "
        f"{model.gel_cell.pressure(x).min():.1e}, min J {r.min_jacobian:.3f}",
        "verification.md 5.10",
        "penetration 1e-3 D0, pressure >= 0",
        "issue 2 validity bound; the weighted (mortar) gaps are closed to 1e-7 D0, "
        "pointwise gaps between the nodes stay open or shut to ~1e-4",
    )
    kkt = model.problem.max_complementarity(r.steps[-1].u)
    record(
        "contact KKT residual at the result (penetration and pressure on open gaps)",
        f"{kkt:.1e} D0",
        "contact.gap_tolerance 1e-7 D0",
        "<= 1e-7",
        "the stopping rule of the Uzawa loop, both sides of the complementarity",
    )
    assert kkt <= r.config.contact.gap_tolerance
    assert r.min_jacobian > 0.5  # E_cell/E_gel = 1: mild strains everywhere
    assert r.max_penetration < 1e-3  # issue 2 validity bound
    assert r.self_intersections == 0  # the cell surface never folds into itself
    # nu = 0.49 body at ~20% compression: small but real volume loss (< 3%)
    assert 0.97 < r.volume_ratio < 1.0
    assert np.all(model.gel_cell.pressure(x) >= 0.0)
    assert r.history[-1]["displacement"] == pytest.approx(0.5)
    forces = [h["piston_force"] for h in r.history]
    assert np.all(np.diff(forces) > 0)  # the piston force grows along the ramp


def test_newton_converges_quadratically(record) -> None:
    """Residual norms in the last iterations of a step fall at least quadratically.

    Order estimate p = log(r3 / r2) / log(r2 / r1) over the last three residuals;
    a consistent tangent gives p ~ 2 (a wrong one gives p ~ 1). This checks the
    exact tangent, so the convexification of indefinite tangents is off here
    (with it on, the last steps are exact too: see the next test).

    One step's estimate is noisy: a contact point that changes side of its
    activation kink in the last iterations costs one of them its quadratic rate.
    Measured on the first contact step of the small model at travels 0.04, 0.045,
    0.05, 0.055, 0.06 D0: 2.35, 5.54, 4.27, 1.10, 2.51 (the default quartic master
    curve; with a consistent one: 3.01, 2.99, 1.65, 2.75, 1.41), so the median of the
    five is tested.
    """
    from confiner.solver import newton_solve

    orders = []
    for travel in (0.04, 0.045, 0.05, 0.055, 0.06):
        model = build_model(small_config())
        log: list[float] = []
        result = newton_solve(
            model.problem,
            np.zeros(model.problem.n_free),
            travel,
            make_linear_solver(),
            NewtonSettings(convexify=False),
            log=lambda line, log=log: log.append(float(line.split("|R| ")[1].split()[0])),
        )
        assert result.converged
        r1, r2, r3 = log[-3:]
        orders.append(float(np.log(r3 / r2) / np.log(r2 / r1)))
    order = float(np.median(orders))
    record(
        "Newton convergence order (last three residuals of a contact step, median of 5 travels)",
        f"{order:.2f}",
        "2 for a consistent tangent, 1 for an inconsistent one",
        "> 1.8",
        "",
    )
    assert order > 1.8, orders


def test_convexified_steps_hand_over_to_exact_newton_near_the_solution(record) -> None:
    """Projected Newton where the tangent is indefinite, exact Newton at the end.

    The first contact step of the small model has an indefinite tangent (PARDISO's
    inertia); that step is taken with the convexified tangent, the last ones with
    the exact tangent, whose residuals then contract superlinearly; the solve ends
    at the same equilibrium as exact Newton.
    """
    pytest.importorskip("pypardiso")
    kinds: list[str] = []
    residuals: list[float] = []

    def log(line: str) -> None:
        kinds.append(line.split()[0])
        residuals.append(float(line.split("|R| ")[1].split()[0]))

    from confiner.solver import newton_solve

    problem = build_model(small_config()).problem
    results, energies = {}, {}
    for convexify in (True, False):
        results[convexify] = newton_solve(
            problem,
            np.zeros(problem.n_free),
            0.05,
            make_linear_solver("pardiso"),
            NewtonSettings(convexify=convexify),
            log=log if convexify else None,
        )
        energies[convexify] = problem.energy(problem.displacement(results[convexify].q, 0.05)).total
    assert results[True].converged and results[False].converged
    assert results[True].convexified >= 1 and "convexified" in kinds
    assert kinds[-3:] == ["newton"] * 3
    r1, r2, r3 = residuals[-3:]
    assert r3 / r2 < 0.1 * (r2 / r1)  # superlinear contraction
    change = abs(energies[True] / energies[False] - 1.0)
    step = np.abs(results[True].q - results[False].q).max()
    record(
        "convexified Newton, first contact step of the small model",
        f"{results[True].iterations} iterations ({results[True].convexified} convexified) "
        f"vs {results[False].iterations} exact; energy {change:.1e}, max |dq| {step:.1e} D0",
        "exact Newton from the same start",
        "1e-9 energy",
        "",
    )
    assert change < 1e-9
    assert step < 1e-6


def test_rerun_is_reproducible(small_result, record) -> None:
    again = simulate(small_config())
    record(
        "rerun in the same process",
        f"lambda_d {abs(again.lambda_d / small_result.lambda_d - 1):.1e}, "
        f"energy {abs(again.energy / small_result.energy - 1):.1e}",
        "the first run",
        "1e-9",
        "same code and data; threaded PARDISO may differ across processes (~1e-6 in energy)",
    )
    assert again.lambda_d == pytest.approx(small_result.lambda_d, rel=1e-9)
    assert again.energy == pytest.approx(small_result.energy, rel=1e-9)


def test_rerun_on_another_round_off_path_is_reproducible(record) -> None:
    """A soft cell (E_cell/E_gel = 0.1) solved twice with the modulus changed by 1e-9:
    a round-off-sized change that reroutes the path (other iteration counts and step
    sizes), with a true effect on lambda_d of ~1e-10. Both runs must land on the same
    state to within what the contact tolerance leaves (issue 2: reruns reproducible
    to 1e-6). With the old one-sided stop at 1e-4 D0 this spread was 2e-4 at 0.01."""
    a = simulate(small_config(**{"cell.modulus_ratio": 0.1}))
    b = simulate(small_config(**{"cell.modulus_ratio": 0.1 * (1 + 1e-9)}))
    assert a.converged and b.converged, (a.reason, b.reason)
    spread = abs(b.lambda_d / a.lambda_d - 1)
    record(
        "rerun on another round-off path (ratio 0.1 vs 0.1 (1 + 1e-9))",
        f"lambda_d {spread:.1e} ({a.newton_iterations} vs {b.newton_iterations} Newton iterations)",
        "the first run",
        "1e-6",
        "issue 2 reproducibility; the KKT tolerance 1e-7 D0 bounds it (measured 5e-8 at 0.01)",
    )
    assert b.lambda_d == pytest.approx(a.lambda_d, rel=1e-6)


def test_scaling_every_modulus_leaves_lambda_d_unchanged(small_result, record) -> None:
    """Multiply both materials and every contact penalty by k: same deformation, k x energy."""
    k = 7.0
    model = build_model(small_config())
    for body in model.problem.bodies:
        body.material = body.material.scaled(k)
    for contact in model.problem.contacts:
        contact.penalty = contact.penalty * k
    res = ramp(
        model.problem,
        0.5,
        make_linear_solver(),
        NewtonSettings(residual_atol=1e-9 * k),
        SteppingSettings(),
    )
    assert res.converged, res.reason
    u = model.problem.displacement(res.q, 0.5)
    lam = lateral_diameter(model.problem.positions(u), model.mesh.cell_surface_edges)
    record(
        "scale invariance: every modulus x 7",
        f"lambda_d {abs(lam / small_result.lambda_d - 1):.1e}, energy / 7 "
        f"{abs(model.problem.energy(u).elastic / (k * small_result.energy) - 1):.1e}",
        "the unscaled run",
        "1e-8 / 1e-7",
        "verification.md 5.8; same iterates up to round-off",
    )
    # same path, same iterates up to round-off: 1e-8 (verification.md 5.8)
    assert lam == pytest.approx(small_result.lambda_d, rel=1e-8)
    assert model.problem.energy(u).elastic == pytest.approx(k * small_result.energy, rel=1e-7)


def test_scaling_every_length_leaves_lambda_d_unchanged(record) -> None:
    """The same model built in units of D0 / 15 (a 15 um cell in um): lambda_d in D0,
    the energy x 15^3 (axisymmetric volume), every tolerance with a length in it scaled.

    Fixed load steps and the contact KKT residual closed to 1e-7 D0 (the default) in
    both runs: round-off can flip a discrete decision (a step's iteration count and
    so the next step size, or where the Uzawa loop stops), which moves the final
    state within that tolerance. With the former one-sided stop at 1e-4 D0 this moved
    lambda_d by ~2e-5 in about one run in four (also single-threaded): path
    dependence bounded by the contact tolerance, not a length scale.
    """
    k = 15.0
    fixed = {"initial_step": 0.125, "max_step": 0.125, "grow": 1.0}

    def solve(scale: float) -> tuple[float, float]:
        model = build_model(small_config(), length_scale=scale)
        res = ramp(
            model.problem,
            0.5 * scale,
            make_linear_solver(),
            NewtonSettings(residual_atol=1e-9 * scale**2, increment_atol=1e-6 * scale),
            SteppingSettings(gap_tolerance=1e-7 * scale, max_augmentations=200, **fixed),
        )
        assert res.converged, res.reason
        u = model.problem.displacement(res.q, 0.5 * scale)
        lam = lateral_diameter(model.problem.positions(u), model.mesh.cell_surface_edges)
        return lam / scale, model.problem.energy(u).elastic / scale**3

    (lam1, e1), (lam_k, e_k) = solve(1.0), solve(k)
    record(
        "scale invariance: every length x 15 (fixed load steps, gaps to 1e-7 D0)",
        f"lambda_d {abs(lam_k / lam1 - 1):.1e}, energy / 15^3 {abs(e_k / e1 - 1):.1e}",
        "the run in D0",
        "1e-8 / 1e-7",
        "verification.md 5.8; same iterates up to round-off",
    )
    assert lam_k == pytest.approx(lam1, rel=1e-8)
    assert e_k == pytest.approx(e1, rel=1e-7)


def test_pressure_mode_recovers_the_displacement_solution(record) -> None:
    """Displacement control at 0.6 D0 -> piston pressure P; pressure control at P -> 0.6 D0."""
    disp = simulate(small_config(**{"load.displacement": 0.6}))
    pres = simulate(
        small_config(**{"load.mode": "pressure", "load.pressure_ratio": disp.piston_pressure})
    )
    assert pres.status == "converged", pres.reason
    record(
        "pressure load at the pressure of a 0.6 D0 displacement run",
        f"travel {abs(pres.displacement / 0.6 - 1):.1e}, lambda_d "
        f"{abs(pres.lambda_d / disp.lambda_d - 1):.1e}",
        "the displacement run",
        "1e-5 / 1e-6",
        "contact KKT tolerance 1e-7 D0 (x ~10 in travel, as 1e-4 gave 1e-3) and the "
        "pressure search's force tolerance 1e-5; 10x margin",
    )
    assert pres.piston_pressure == pytest.approx(disp.piston_pressure, rel=1e-5)
    # The far-field gel rests on the glass: F(delta) is stiff (~M pi R^2 / H). With the
    # former 1e-4 D0 penetration stop the travel differed by ~1e-3 and lambda_d by
    # ~1e-5; the contact tolerance is now 1e-7 D0 (measured 2e-10 / 5e-9).
    assert pres.displacement == pytest.approx(0.6, rel=1e-5)
    assert pres.lambda_d == pytest.approx(disp.lambda_d, rel=1e-6)


def test_contact_gradient_and_hessian_match_finite_differences(
    small_result, small_model, record
) -> None:
    """Weighted-gap contact at a real contact state: exact derivatives vs central FD."""
    model = small_model
    problem = model.problem
    u = small_result.steps[-1].u
    contact = model.gel_cell

    def grad(uu: np.ndarray, direction: np.ndarray | None = None) -> np.ndarray:
        out = np.zeros(problem.n_dofs)
        for dofs, g, h in contact.contribution(problem.positions(uu)).blocks:
            values = g if direction is None else np.einsum("kab,kb->ka", h, direction[dofs])
            out += np.bincount(dofs.ravel(), weights=values.ravel(), minlength=problem.n_dofs)
        return out

    d = np.zeros(problem.n_dofs)
    d[problem.free_dofs] = np.random.default_rng(0).normal(size=problem.n_free) * 1e-3
    h = 1e-5
    e_plus = contact.contribution(problem.positions(u + h * d)).energy
    e_minus = contact.contribution(problem.positions(u - h * d)).energy
    slope = grad(u) @ d
    # central differences, h = 1e-5 on a C1 energy with smooth active set: ~1e-8 relative
    assert (e_plus - e_minus) / (2 * h) == pytest.approx(slope, rel=1e-6)
    fd = (grad(u + h * d) - grad(u - h * d)) / (2 * h)
    exact = grad(u, d)
    record(
        "contact energy gradient / Hessian at a real contact state",
        f"{abs((e_plus - e_minus) / (2 * h) / slope - 1):.1e} / "
        f"{np.abs(fd - exact).max() / np.abs(exact).max():.1e}",
        "central finite differences, h = 1e-5",
        "1e-6",
        "FD truncation on a C1 energy",
    )
    assert np.abs(fd - exact).max() < 1e-6 * np.abs(exact).max()
