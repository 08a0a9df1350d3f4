"""What the 3D studies record of a solve, and how they append it (one JSON line)."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any


def solve_record(config: Any, **fields: Any) -> dict[str, Any]:
    """Solve ``config`` (timed) and return ``fields`` followed by the result's measures:
    status, widening, footprint (3D), height, contact, piston, volume, a cortex-shell
    cell's interior pressure, validity (the deepest penetration and each check's),
    cost."""
    import math

    from confiner import simulate

    start = time.perf_counter()
    r = simulate(config)
    return {
        **fields,
        "status": r.status,
        "reason": r.reason,
        "lambda_d": r.lambda_d,
        **r.footprint,
        "height": r.height,
        "contact_radius": r.contact_radius,
        "piston_force": r.piston_force,
        "piston_pressure": r.piston_pressure,
        "volume_ratio": r.volume_ratio,
        **({} if math.isnan(r.interior_pressure) else {"interior_pressure": r.interior_pressure}),
        "max_penetration": r.max_penetration,
        **({"penetrations": r.penetrations} if r.penetrations else {}),
        "newton_iterations": r.newton_iterations,
        "n_dofs": r.n_dofs,
        "wall_s": time.perf_counter() - start,
    }


def append_record(record: dict[str, Any], out: str | Path | None) -> None:
    """Print ``record`` as a JSON line and append it to ``out`` (when given)."""
    line = json.dumps(record)
    print(line, flush=True)
    if out is not None:
        with Path(out).open("a") as f:
            f.write(line + "\n")
