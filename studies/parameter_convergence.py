"""Contact-parameter and load-step convergence of lambda_d (small model; JSON to stdout).

Usage: ``python studies/parameter_convergence.py [--ratio 1]``.
"""

from __future__ import annotations

import argparse
import json

from confiner import Config, simulate

SMALL = {"mesh.preset": "coarse", "geometry.gel_radius": 10.0, "geometry.gel_height": 10.0}
VARIANTS = [
    ("reference", {}),
    ("penalty 3", {"contact.penalty": 3.0}),
    ("penalty 30", {"contact.penalty": 30.0}),
    ("gap tolerance 1e-3", {"contact.gap_tolerance": 1e-3}),
    ("gap tolerance 1e-5", {"contact.gap_tolerance": 1e-5}),
    ("steps max 0.1", {"solver.max_step": 0.1, "solver.initial_step": 0.05}),
    ("newton rtol 1e-11", {"solver.residual_rtol": 1e-11, "solver.increment_atol": 1e-8}),
]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--ratio", type=float, default=1.0)
    args = ap.parse_args()
    ref = None
    for name, updates in VARIANTS:
        cfg = Config().with_updates({**SMALL, "cell.modulus_ratio": args.ratio, **updates})
        r = simulate(cfg)
        ref = r.lambda_d if ref is None else ref
        print(
            json.dumps(
                {
                    "variant": name,
                    "ratio": args.ratio,
                    "status": r.status,
                    "lambda_d": r.lambda_d,
                    "rel_change": (r.lambda_d - ref) / ref,
                    "height": r.height,
                    "max_penetration": r.max_penetration,
                    "newton_iterations": r.newton_iterations,
                    "wall_time_s": r.wall_time_s,
                }
            ),
            flush=True,
        )


if __name__ == "__main__":
    main()
