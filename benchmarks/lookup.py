"""Benchmark of the look-up identification path (run with ``make bench``).

Throughput of :func:`confiner.identify.identify_cells` (delta method and Monte
Carlo) on the shipped default curve, and, as the baseline measured in the same
run, a per-cell scalar root find (``scipy.optimize.brentq`` on the forward
interpolant), the obvious non-vectorised way. Then the master surface's inverse
(lambda_d and P/E_gel -> E_cell/E_gel, 25 ratios x 8 pressures, numba kernel and
its numpy form) and identification on it, each against the 1D look-up in the same
run. Results go to stdout and ``benchmarks/results/lookup.json``.
"""

from __future__ import annotations

import json
import time
import warnings
from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from confiner.curves import CurveInterpolant, default_curve
from confiner.identify import identify_cells


def _best_of(fn, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    curve = default_curve()
    interp = CurveInterpolant(curve)
    rng = np.random.default_rng(0)
    lo, hi = interp.lambda_range
    n = 1_000_000
    d0 = rng.uniform(10.0, 20.0, n)
    lam = rng.uniform(lo + 1e-3, hi - 1e-3, n)
    df, gel = d0 * lam, rng.choice([1.0, 5.0, 10.0, 30.0], n)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t_delta = _best_of(lambda: identify_cells(d0, df, gel, sigma_d_um=0.3, curve=interp))
        m = 2000
        t_mc = _best_of(
            lambda: identify_cells(
                d0[:m],
                df[:m],
                gel[:m],
                sigma_d_um=0.3,
                curve=interp,
                method="monte_carlo",
                n_samples=2000,
            ),
            repeat=1,
        )
        k = 2000
        lo_x, hi_x = interp.log_ratio_range

        def scalar() -> None:
            for i in range(k):
                brentq(
                    lambda x, i=i: float(interp.lambda_d(10.0**x)[()]) - lam[i],
                    lo_x,
                    hi_x,
                    xtol=1e-10,
                )

        t_scalar = _best_of(scalar, repeat=1)
    rows = {
        "table_id": curve.table_id,
        "delta_cells_per_s": n / t_delta,
        "monte_carlo_2000_samples_cells_per_s": m / t_mc,
        "scalar_brentq_cells_per_s": k / t_scalar,
        "speedup_vectorised_vs_scalar": (n / t_delta) / (k / t_scalar),
        **_surface_rows(interp, lam, d0, gel, rng),
    }
    for key, value in rows.items():
        print(f"{key:40s} {value:.4g}" if isinstance(value, float) else f"{key:40s} {value}")
    out = Path(__file__).parent / "results"
    out.mkdir(exist_ok=True)
    (out / "lookup.json").write_text(json.dumps(rows, indent=1))


def _surface_rows(interp, lam, d0, gel, rng) -> dict[str, float]:
    """The surface's inverse and identification, each against the 1D path, same run."""
    from confiner.curves import MasterSurface, SurfaceInterpolant, log_ratio_grid
    from confiner.curves._surface_interpolate import SurfaceCore
    from confiner.identify import identify_on_surface

    ratios = log_ratio_grid(100.0, 0.01, 6)
    pressures = np.array([0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1])
    grid = 1.0 + (0.8 + 4 * pressures) / (1.0 + 3.0 * ratios[:, None] ** 0.6 / (1 + 10 * pressures))
    surface = SurfaceInterpolant(
        MasterSurface.from_grid("load.pressure_ratio", ratios, pressures, grid)
    )
    n = len(lam)
    p = 10 ** rng.uniform(np.log10(0.002), -1.0, n)
    r = 10 ** rng.uniform(-1.9, 1.9, n)
    lam2 = 1.0 + (0.8 + 4 * p) / (1.0 + 3.0 * r**0.6 / (1 + 10 * p))
    surface.log10_ratio(lam2[:1000], p[:1000])  # compile (or load) the kernel first
    t_1d = _best_of(lambda: interp.log10_ratio(lam, warn=False), repeat=5)
    t_2d = _best_of(lambda: surface.log10_ratio(lam2, p, warn=False), repeat=5)
    SurfaceCore.compiled = False
    t_2d_numpy = _best_of(lambda: surface.log10_ratio(lam2, p, warn=False), repeat=2)
    SurfaceCore.compiled = True
    df = d0 * lam
    t_id_1d = _best_of(lambda: identify_cells(d0, df, gel, sigma_d_um=0.3, curve=interp))
    t_id_2d = _best_of(
        lambda: identify_on_surface(
            d0, d0 * lam2, gel, p * gel, surface=surface, sigma_d_um=0.3, sigma_e_gel_rel=0.05
        )
    )
    return {
        "curve_inverse_cells_per_s": n / t_1d,
        "surface_inverse_cells_per_s": n / t_2d,
        "surface_inverse_numpy_cells_per_s": n / t_2d_numpy,
        "surface_over_curve_inverse_time": t_2d / t_1d,
        "surface_delta_identify_cells_per_s": n / t_id_2d,
        "surface_over_curve_identify_time": t_id_2d / t_id_1d,
    }


if __name__ == "__main__":
    main()
