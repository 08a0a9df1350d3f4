"""lambda_d(t) of a cortex-shell cell with a fluid interior, ramp and hold at three speeds.

The chart of docs/cortex.md (issue 16): the default cortex (thickness 0.013 D0, E_cortex
= 10 E_gel), a Newtonian interior of viscosity 0.04 E_gel t_s (200 Pa s on a 5 kPa gel
with t_s = 1 s), cortical tension 0.01 E_gel D0; the piston travels 0.5 D0 at 0.05, 0.5
and 5 D0 per t_s and holds to t = 20 t_s. Writes docs/img/cortex_speeds.png and prints
the table of docs/cortex.md. Run: ``python studies/cortex_speeds.py`` (~3 min on 2 cores).
"""

from __future__ import annotations

import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from confiner import Config, simulate

BASE = {
    "cell.model": "cortex_shell",
    "cell.interior": "fluid",
    "cell.cortex_tension": 0.01,
    "solver.max_time_step": 0.5,
}
SPEEDS = (0.05, 0.5, 5.0)
END = 20.0


def main() -> None:
    fig, ax = plt.subplots(figsize=(6, 4))
    print(
        "| speed (D0 / t_s) | ramp time (t_s) | lambda_d at the end of the ramp "
        "| at t = 20 t_s | steps | wall (s) | status |"
    )
    print("|---|---|---|---|---|---|---|")
    for speed in SPEEDS:
        ramp = 0.5 / speed
        config = Config().with_updates({**BASE, "load.speed": speed, "load.hold": END - ramp})
        start = time.perf_counter()
        result = simulate(config)
        wall = time.perf_counter() - start
        t = [row["time"] for row in result.history]
        lam = [row["lambda_d"] for row in result.history]
        at_ramp = min(result.history, key=lambda row: abs(row["time"] - ramp))["lambda_d"]
        ax.plot(t, lam, marker=".", label=f"{speed:g} D0/t_s")
        print(
            f"| {speed:g} | {ramp:g} | {at_ramp:.5f} | {lam[-1]:.5f} | {len(t)} "
            f"| {wall:.1f} | {result.status} |"
        )
    ax.set_xlabel("time / t_s")
    ax.set_ylabel("lambda_d = D / D0")
    ax.set_title("cortex shell, fluid interior: ramp to 0.5 D0 and hold")
    ax.legend(title="piston speed")
    ax.grid(alpha=0.3)
    out = Path(__file__).resolve().parents[1] / "docs" / "img" / "cortex_speeds.png"
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
