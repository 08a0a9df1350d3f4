"""Where the benchmarks write their results: ``benchmarks/results/<name>`` with provenance."""

from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path
from typing import Any

from confiner import __version__


def save(name: str, payload: dict[str, Any]) -> Path:
    """Write ``payload`` with a ``meta`` block (version, date, Python, CPUs) as JSON."""
    meta = {
        "version": __version__,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        "python": platform.python_version(),
        "cpus": os.cpu_count(),
    }
    out = Path(__file__).parent / "results"
    out.mkdir(exist_ok=True)
    path = out / name
    path.write_text(json.dumps({"meta": meta, **payload}, indent=1))
    return path
