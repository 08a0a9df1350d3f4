"""Benchmark of the look-up identification path (run with ``make bench``).

Throughput of :func:`confiner.identify.identify_cells` (delta method and Monte
Carlo) on the shipped default curve, and, as the baseline measured in the same
run, a per-cell scalar root find (``scipy.optimize.brentq`` on the forward
interpolant), the obvious non-vectorised way. Results go to stdout and
``benchmarks/results/lookup.json``.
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
    }
    for key, value in rows.items():
        print(f"{key:40s} {value:.4g}" if isinstance(value, float) else f"{key:40s} {value}")
    out = Path(__file__).parent / "results"
    out.mkdir(exist_ok=True)
    (out / "lookup.json").write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
