"""Cheap point solves for the engine's tests (module level: picklable by reference)."""

from __future__ import annotations

import os
import signal
from pathlib import Path
from typing import Any

#: Folder of marker files (set by a test before the sweep starts its workers).
MARKERS = "CONFINER_TEST_SWEEP_MARKERS"


def fake_solve(config_data: dict[str, Any]) -> dict[str, Any]:
    """lambda_d as a closed form of the swept settings (no FE solve)."""
    ratio = float(config_data["cell"]["modulus_ratio"])
    nu = float(config_data["cell"]["nu"])
    return {"status": "converged", "reason": "converged", "lambda_d": 1.0 + 0.1 / ratio + nu}


def dying_solve(config_data: dict[str, Any]) -> dict[str, Any]:
    """Kill this worker process (SIGKILL, mid-task) the first time ratio 0.1 is solved
    (by any worker: the marker file is created exclusively, so exactly one dies)."""
    ratio = float(config_data["cell"]["modulus_ratio"])
    if ratio == 0.1:
        marker = Path(os.environ[MARKERS]) / f"died-{ratio:g}"
        try:
            fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            return fake_solve(config_data)
        os.close(fd)
        os.kill(os.getpid(), signal.SIGKILL)
    return fake_solve(config_data)


def always_dying_solve(config_data: dict[str, Any]) -> dict[str, Any]:
    """Kill this worker process every time."""
    os.kill(os.getpid(), signal.SIGKILL)
    return fake_solve(config_data)  # pragma: no cover - never reached


def raising_solve(config_data: dict[str, Any]) -> dict[str, Any]:
    """Raise once per ratio (a marker file per ratio), then solve."""
    ratio = float(config_data["cell"]["modulus_ratio"])
    marker = Path(os.environ[MARKERS]) / f"raised-{ratio:g}"
    if not marker.exists():
        marker.write_text("1")
        raise RuntimeError(f"first attempt at {ratio:g}")
    return fake_solve(config_data)


def environment_solve(config_data: dict[str, Any]) -> dict[str, Any]:
    """Report the worker's thread settings."""
    from confiner._jit import kernel_threads
    from confiner.sweep import WORKER_ENV

    row = fake_solve(config_data)
    row["env"] = {name: os.environ.get(name) for name in WORKER_ENV}
    row["kernel_threads"] = kernel_threads()
    return row


def always_raising_solve(config_data: dict[str, Any]) -> dict[str, Any]:
    """Raise every time."""
    raise RuntimeError("no solve here")
