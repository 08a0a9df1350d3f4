"""Start-up time of the command line (run with ``make bench``).

Wall time of whole processes, best of N: ``confiner --help`` and a single-cell
look-up (``confiner identify --d0-um 15 --df-um 18 --e-gel-kpa 5``), against the
bare interpreter (``python -c pass``) and ``import numpy`` measured in the same run.
With ``--baseline-src PATH`` (the ``src`` folder of another checkout, e.g. a
``git worktree`` of an older commit), the same commands run on that code too, for a
same-run A/B. Results go to stdout and ``benchmarks/results/startup.json``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

from _results import save

COMMANDS = {
    "python -c pass": ["-c", "pass"],
    "import numpy": ["-c", "import numpy"],
    "confiner --help": ["-m", "confiner", "--help"],
    "identify one cell": [
        "-m",
        "confiner",
        "identify",
        "--d0-um",
        "15",
        "--df-um",
        "18",
        "--e-gel-kpa",
        "5",
    ],
}


def _best_wall(args: list[str], src: Path | None, repeat: int) -> float:
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = str(src)
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        subprocess.run([sys.executable, *args], env=env, check=True, capture_output=True)
        best = min(best, time.perf_counter() - t)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--baseline-src", type=Path, help="src folder of the baseline checkout")
    args = parser.parse_args()
    here = Path(__file__).resolve().parents[1] / "src"
    rows: dict[str, dict[str, float]] = {}
    for name, cmd in COMMANDS.items():
        rows[name] = {"wall_s": _best_wall(cmd, here, args.repeat)}
        if args.baseline_src and name.startswith(("confiner", "identify")):
            rows[name]["baseline_wall_s"] = _best_wall(cmd, args.baseline_src, args.repeat)
    interpreter = rows["python -c pass"]["wall_s"]
    print(f"{'command':<20} {'wall (s)':>9} {'- python':>9} {'baseline':>9} {'ratio':>6}")
    for name, row in rows.items():
        base = row.get("baseline_wall_s")
        ratio = f"{base / row['wall_s']:.2f}x" if base else ""
        print(
            f"{name:<20} {row['wall_s']:9.3f} {row['wall_s'] - interpreter:9.3f} "
            f"{base if base else float('nan'):9.3f} {ratio:>6}"
        )
    path = save("startup.json", {"repeat": args.repeat, "rows": rows})
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
