"""lambda_d against the gel's size (issue 20, item 4): is the seed's 39 x 50 D0 gel
"big enough to reproduce the effects of an infinite gel"?

Both load modes: the shipped curves' fixed travel (0.5 D0, free-sided gel) and the
pressure-driven model of the shipped surface (P/E_gel = 0.05, the gel's side a roller:
laterally infinite). Gel height 39, 100, 300 D0 at radius 50; radius 100, 300 at height
39. Two cells, E_cell/E_gel = 1 and 0.3. Prints the table of docs/gel_size.md; run
``python studies/gel_size.py`` (~10 min on 2 cores).
"""

from __future__ import annotations

import time

from confiner import Config, simulate

GEOMETRIES = [(39.0, 50.0), (100.0, 50.0), (300.0, 50.0), (39.0, 100.0), (39.0, 300.0)]
MODES = {
    "travel 0.5 D0, free side": {"load.mode": "displacement"},
    "P/E_gel 0.05, roller side": {
        "load.mode": "pressure",
        "load.pressure_ratio": 0.05,
        "geometry.lateral": "roller",
    },
}
RATIOS = (1.0, 0.3)


def main() -> None:
    print(
        "| load | E_cell/E_gel | gel height / D0 | gel radius / D0 | lambda_d "
        "| change from 39 x 50 | status | nodes | wall (s) |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for mode, updates in MODES.items():
        for ratio in RATIOS:
            reference = None
            for height, radius in GEOMETRIES:
                config = Config().with_updates(
                    {
                        **updates,
                        "cell.modulus_ratio": ratio,
                        "geometry.gel_height": height,
                        "geometry.gel_radius": radius,
                    }
                )
                start = time.perf_counter()
                result = simulate(config)
                wall = time.perf_counter() - start
                if reference is None:
                    reference = result.lambda_d
                change = (result.lambda_d - reference) / (reference - 1.0)
                print(
                    f"| {mode} | {ratio:g} | {height:g} | {radius:g} | {result.lambda_d:.6f} "
                    f"| {change:+.2%} of the widening | {result.status} | {result.n_nodes} "
                    f"| {wall:.1f} |",
                    flush=True,
                )


if __name__ == "__main__":
    main()
