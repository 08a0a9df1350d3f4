"""Exact inverse for one cell: forward FE solves until lambda_d matches the measurement.

The unknown is x = log10(E_cell/E_gel); g(x) = lambda_d(x) - lambda_measured is
decreasing in x. The master curve gives a starting guess and a narrow bracket;
the bracket is widened geometrically if needed, then closed with the Illinois
variant of regula falsi (superlinear, never leaves the bracket) until
|g| <= lambda_tol. Every solve is a full load ramp (the physical branch).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from confiner.config import Config
from confiner.curves import CurveInterpolant, MasterCurve, curve_base_config, default_curve
from confiner.results import Result

LOG10_RATIO_LIMITS = (-2.5, 2.5)
"""Search limits in log10(E_cell/E_gel): 0.003 to 300."""


@dataclass
class ExactIdentification:
    """Result of :func:`identify_one`.

    Attributes
    ----------
    status : str
        ``ok``, ``out_of_range`` (no modulus in the search limits gives the
        diameter), ``failed`` (a forward solve failed; see ``reason``) or
        ``invalid_input: <reason>``.
    e_cell_pa : float
        Identified cell modulus (Pa); NaN unless ``ok``.
    modulus_ratio : float
        E_cell/E_gel.
    lambda_d_target, lambda_d : float
        Measured Df/D0 and the forward model's at the answer.
    n_solves : int
        Forward FE solves used.
    bisection_solves_estimate : int
        Solves plain bisection in log ratio over the seed-like bracket
        [0.01, 100] E_gel would need for the same tolerance (counted on the
        master curve as a surrogate of the FE model).
    solves : list of dict
        Every forward solve: ratio, lambda_d, status, wall time.
    """

    status: str
    reason: str
    e_cell_pa: float
    modulus_ratio: float
    lambda_d_target: float
    lambda_d: float
    n_solves: int
    bisection_solves_estimate: int
    wall_time_s: float
    solves: list[dict[str, Any]] = field(default_factory=list)
    result: Result | None = field(default=None, repr=False)


def bisection_solve_count(
    interp: CurveInterpolant, lambda_target: float, lambda_tol: float, bracket=(-2.0, 2.0)
) -> int:
    """Solves a seed-style bisection in log ratio needs to hit ``lambda_target`` within tol.

    Counts the two bracket ends plus each midpoint, evaluated on the curve.
    """
    lo, hi = bracket
    count = 2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        count += 1
        value = float(interp.lambda_d(10.0**mid)[()])
        if not math.isfinite(value) or abs(value - lambda_target) <= lambda_tol:
            return count
        if value > lambda_target:  # too soft: go stiffer
            lo = mid
        else:
            hi = mid
    return count


def identify_one(
    d0_um: float,
    df_um: float,
    e_gel_kpa: float,
    *,
    config: Config | None = None,
    curve: MasterCurve | None = None,
    lambda_tol: float = 1e-4,
    max_solves: int = 20,
    progress: Callable[[dict[str, Any]], None] | None = None,
) -> ExactIdentification:
    """Identify one cell's modulus with forward FE solves (no table interpolation error).

    Parameters
    ----------
    d0_um, df_um : float
        Initial and confined diameter (µm).
    e_gel_kpa : float
        Gel modulus (kPa).
    config : Config, optional
        Model configuration (moduli are set by the search). Default ``Config()``.
    curve : MasterCurve, optional
        Warm start; default: the shipped curve for ``config`` if there is one.
    lambda_tol : float
        Stop when |lambda_d - Df/D0| <= lambda_tol.
    max_solves : int
        Give up (status ``failed``) after this many forward solves.
    progress : callable, optional
        Called with each forward solve's summary.

    Returns
    -------
    ExactIdentification
    """
    from confiner.model import simulate

    start = time.perf_counter()
    config = curve_base_config(config or Config())
    values = np.array([d0_um, df_um, e_gel_kpa], dtype=float)
    names = ("d0_um", "df_um", "e_gel_kpa")
    bad = [
        f"{n} must be a positive number"
        for n, v in zip(names, values, strict=True)
        if not (math.isfinite(v) and v > 0)
    ]
    target = float(values[1] / values[0]) if not bad else math.nan
    if curve is None:
        try:
            curve = default_curve(config)
        except LookupError:
            curve = None
    interp = CurveInterpolant(curve) if curve is not None else None
    estimate = bisection_solve_count(interp, target, lambda_tol) if interp and not bad else 0

    solves: list[dict[str, Any]] = []
    results: dict[float, Result] = {}

    def done(status: str, reason: str, x: float = math.nan) -> ExactIdentification:
        res = results.get(x)
        ratio = 10.0**x if status == "ok" else math.nan
        return ExactIdentification(
            status=status,
            reason=reason,
            e_cell_pa=ratio * 1e3 * float(values[2]),
            modulus_ratio=ratio,
            lambda_d_target=target,
            lambda_d=res.lambda_d if res is not None else math.nan,
            n_solves=len(solves),
            bisection_solves_estimate=estimate,
            wall_time_s=time.perf_counter() - start,
            solves=solves,
            result=res,
        )

    if bad:
        return done("invalid_input: " + "; ".join(bad), "; ".join(bad))

    class _SolveFailedError(Exception):
        pass

    def g(x: float) -> float:
        if len(solves) >= max_solves:
            raise _SolveFailedError(f"no answer within {max_solves} forward solves")
        res = simulate(config.with_updates({"cell.modulus_ratio": 10.0**x}))
        results[x] = res
        entry = {
            "ratio": 10.0**x,
            "lambda_d": res.lambda_d,
            "status": res.status,
            "wall_time_s": res.wall_time_s,
        }
        solves.append(entry)
        if progress is not None:
            progress(entry)
        if not res.converged:
            raise _SolveFailedError(f"forward solve at E_cell/E_gel = {10.0**x:.4g}: {res.reason}")
        return res.lambda_d - target

    lo_lim, hi_lim = LOG10_RATIO_LIMITS
    if interp is not None:
        x_guess, inside = interp.log10_ratio(target, extrapolate=True, warn=False)
        x0 = float(np.clip(x_guess, lo_lim, hi_lim))
        width = 0.02 if bool(inside) else 0.2
    else:
        x0, width = 0.0, 0.5
    try:
        g0 = g(x0)
        if abs(g0) <= lambda_tol:
            return done("ok", "converged", x0)
        # g decreases with x: g0 > 0 means too soft, the root is at larger x.
        direction = 1.0 if g0 > 0 else -1.0
        a, ga = x0, g0
        b = x0
        gb = g0
        step = width
        while ga * gb > 0:
            b = float(np.clip(a + direction * step, lo_lim, hi_lim))
            gb = g(b)
            if abs(gb) <= lambda_tol:
                return done("ok", "converged", b)
            if ga * gb > 0:
                if b in (lo_lim, hi_lim):
                    side = "stiffer" if direction > 0 else "softer"
                    return done(
                        "out_of_range",
                        f"lambda_d = {target:.5g} needs a cell {side} than "
                        f"E_cell/E_gel = {10.0**b:g} (search limit)",
                    )
                a, ga = b, gb
                step *= 4.0
        # Illinois regula falsi on the bracket [a, b] (ga * gb < 0); g() raises
        # _SolveFailedError after max_solves.
        while True:
            x = (a * gb - b * ga) / (gb - ga)
            gx = g(x)
            if abs(gx) <= lambda_tol:
                return done("ok", "converged", x)
            if gx * gb < 0:
                a, ga = b, gb
            else:
                ga *= 0.5
            b, gb = x, gx
    except _SolveFailedError as exc:
        return done("failed", str(exc))
