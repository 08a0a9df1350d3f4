"""The server's temporary folder: one sub-folder per job, named by a random id.

Uploads, results and reports live in ``<tmp>/confiner-web-*/<job id>/``; a client
names a job by its id (32 hexadecimal digits) and a file by a fixed kind, never by
a path. The oldest jobs are removed beyond :data:`MAX_JOBS`, and the whole folder
when the server stops.
"""

from __future__ import annotations

import re
import secrets
import shutil
import tempfile
import threading
from collections import OrderedDict
from pathlib import Path
from typing import Any

MAX_JOBS = 20
"""Jobs kept (their files and results) before the oldest is removed."""

_JOB_ID = re.compile(r"[0-9a-f]{32}")


def safe_name(name: str | None, default: str) -> str:
    """A file name of the client reduced to ``[A-Za-z0-9._-]`` (no folder, no dot first).

    Examples
    --------
    >>> safe_name("../../etc/passwd", "m.csv")
    'passwd'
    >>> safe_name("My cells (day 2).csv", "m.csv")
    'My_cells__day_2_.csv'
    >>> safe_name("..", "m.csv")
    'm.csv'
    """
    base = re.split(r"[\\/]", name or "")[-1]
    cleaned = re.sub(r"[^A-Za-z0-9._-]", "_", base).lstrip(".")[:120]
    return cleaned or default


class Workspace:
    """Temporary job folders of one server.

    Parameters
    ----------
    max_jobs : int
        Jobs kept before the oldest is removed.
    """

    def __init__(self, max_jobs: int = MAX_JOBS) -> None:
        self._tmp = tempfile.TemporaryDirectory(prefix="confiner-web-")
        self.root = Path(self._tmp.name)
        self.max_jobs = max_jobs
        self._jobs: OrderedDict[str, Any] = OrderedDict()
        self._lock = threading.Lock()

    def new_folder(self) -> tuple[str, Path]:
        """A fresh job id and its (empty) folder."""
        job_id = secrets.token_hex(16)
        folder = self.root / job_id
        folder.mkdir()
        return job_id, folder

    def add(self, job_id: str, job: Any) -> None:
        """Keep ``job`` under ``job_id``; remove the oldest jobs beyond the limit."""
        with self._lock:
            self._jobs[job_id] = job
            while len(self._jobs) > self.max_jobs:
                old, _ = self._jobs.popitem(last=False)
                self.discard(old)

    def get(self, job_id: str) -> Any | None:
        """The job of this id, or None (also for anything that is not an id)."""
        if not _JOB_ID.fullmatch(job_id):
            return None
        with self._lock:
            return self._jobs.get(job_id)

    def discard(self, job_id: str) -> None:
        """Remove a job's folder (the job itself is forgotten by :meth:`add`)."""
        if _JOB_ID.fullmatch(job_id):
            shutil.rmtree(self.root / job_id, ignore_errors=True)

    def close(self) -> None:
        """Remove every job and the folder."""
        with self._lock:
            self._jobs.clear()
        self._tmp.cleanup()
