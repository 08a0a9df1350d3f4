"""The cost of the material laws: the default solve under each law, same run.

Issue 15 allows the Mooney-Rivlin and Ogden laws at most 1.5x the neo-Hooke time.
Each case runs ``--repeats`` times, interleaved with the others (so machine noise
hits every law alike), after one warm-up solve per case (numba compilation is
cached on disk but loaded per process); the table gives the fastest wall time,
the Newton iterations and the time per iteration, each against neo-Hooke.
Usage: ``python benchmarks/materials.py [--repeats N] [--gel]``.
"""

from __future__ import annotations

import argparse
import time

from confiner import Config, simulate

LAWS = [
    ("neo-Hooke", {}),
    ("Mooney-Rivlin C01 fraction 0.5", {"material": "mooney_rivlin",
                                        "mooney_rivlin_c01_fraction": 0.5}),
    ("Ogden N = 1, alpha = 5", {"material": "ogden", "ogden_alpha": [5.0]}),
    ("Ogden N = 3", {"material": "ogden", "ogden_alpha": [1.3, 5.0, -2.0],
                     "ogden_mu_fractions": [0.4, 0.4, 0.2]}),
]  # fmt: skip


def _config(keys: dict[str, object], gel: bool) -> Config:
    sections = ("cell", "gel") if gel else ("cell",)
    return Config().with_updates({f"{s}.{k}": v for s in sections for k, v in keys.items()})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--gel", action="store_true", help="the law in the gel too")
    args = parser.parse_args()
    configs = [(name, _config(keys, args.gel)) for name, keys in LAWS]
    best: dict[str, float] = {}
    iterations: dict[str, int] = {}
    lambdas: dict[str, float] = {}
    for _name, config in configs:  # warm-up: load (or compile) the kernels
        simulate(config)
    for _ in range(args.repeats):
        for name, config in configs:
            start = time.perf_counter()
            result = simulate(config)
            elapsed = time.perf_counter() - start
            assert result.converged, (name, result.reason)
            best[name] = min(best.get(name, float("inf")), elapsed)
            iterations[name] = result.newton_iterations
            lambdas[name] = result.lambda_d
    base, base_it = best["neo-Hooke"], iterations["neo-Hooke"]
    where = "cell and gel" if args.gel else "cell"
    print(f"default solve, ratio 1, law in the {where}; fastest of {args.repeats}")
    print("| law | lambda_d | wall s | x neo-Hooke | Newton its | s / it | x neo-Hooke |")
    print("|---|---|---|---|---|---|---|")
    for name, _ in configs:
        per_it = best[name] / iterations[name]
        print(f"| {name} | {lambdas[name]:.6f} | {best[name]:.2f} | {best[name] / base:.2f} | "
              f"{iterations[name]} | {per_it:.3f} | {per_it / (base / base_it):.2f} |")  # fmt: skip


if __name__ == "__main__":
    main()
