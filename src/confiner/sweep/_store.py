"""The sweep store: a JSON-lines file that loses nothing and never corrupts.

One line per finished point. Why this is safe, in the order things can go wrong:

* **Atomic records.** A record is one ``os.write`` of one complete line on a file
  opened with ``O_APPEND``, under an exclusive ``flock``, then ``fsync``-ed. The
  kernel places every ``O_APPEND`` write at the end of the file at the moment of the
  write, and the lock keeps two writers (two sweeps on one store, even two processes
  on an NFS client that emulates ``flock`` with POSIX locks) from interleaving, even
  if a write were ever split. Only the process that runs the sweep writes: workers
  (local processes or Dask workers on other machines) send their results back to it.
* **Detected damage.** Every record carries ``sha``: the first 16 hex digits of the
  SHA-256 of the record's canonical JSON (sorted keys) without it. A line cut by a
  crash (no newline, no closing brace) does not parse; a line changed afterwards
  does not match its checksum. Either is reported and its point computed again;
  nothing is ever truncated or rewritten. A record written after a cut line starts
  on a new line (the writer checks the last byte under the lock).
* **Old checkpoints.** Lines without ``sha`` are the checkpoints of confiner <= 0.3
  (``data/curves/*.jsonl``, ``docs/data/verification/runs.jsonl``): they are read as
  written (:attr:`StoreScan.legacy` counts them); every new line has a checksum.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

try:  # POSIX; on other systems O_APPEND alone orders the writes
    import fcntl
except ImportError:  # pragma: no cover
    fcntl = None  # type: ignore[assignment]

#: Name of the checksum field of a record.
CHECKSUM = "sha"


def checksum(record: dict[str, Any]) -> str:
    """Checksum of a record: SHA-256 (16 hex) of its canonical JSON, ``sha`` left out.

    Examples
    --------
    >>> checksum({"b": 1, "a": [1.5, None]}) == checksum({"a": [1.5, None], "b": 1})
    True
    """
    body = {k: v for k, v in record.items() if k != CHECKSUM}
    text = json.dumps(body, sort_keys=True, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def encode(record: dict[str, Any]) -> bytes:
    """One store line (with its checksum and the newline) for ``record``."""
    body = {k: v for k, v in record.items() if k != CHECKSUM}
    return (json.dumps({**body, CHECKSUM: checksum(body)}, allow_nan=True) + "\n").encode()


@dataclass
class StoreScan:
    """What reading a store found.

    Attributes
    ----------
    rows : list of dict
        Every intact record (without its checksum), in file order (a point computed
        twice appears twice).
    corrupt : list of int
        Line numbers (1-based) of cut or altered lines; their points are not done.
    legacy : int
        Lines without a checksum (checkpoints of confiner <= 0.3), read as written.
    """

    rows: list[dict[str, Any]] = field(default_factory=list)
    corrupt: list[int] = field(default_factory=list)
    legacy: int = 0


class Store:
    """A sweep store: the JSON-lines file at ``path`` (created on the first record).

    Parameters
    ----------
    path : path-like
        The store file, e.g. ``sweep.jsonl``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> store = Store(pathlib.Path(tempfile.mkdtemp()) / "s.jsonl")
    >>> store.append({"key": "abc", "status": "converged", "lambda_d": 1.25})
    >>> [row["lambda_d"] for row in store.scan().rows]
    [1.25]
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)

    def __repr__(self) -> str:
        return f"Store({str(self.path)!r})"

    def append(self, record: dict[str, Any]) -> None:
        """Write one record at once: a single locked ``O_APPEND`` write, then ``fsync``."""
        data = encode(record)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            if fcntl is not None:
                fcntl.flock(fd, fcntl.LOCK_EX)
            size = os.fstat(fd).st_size
            if size and os.pread(fd, 1, size - 1) != b"\n":
                data = b"\n" + data  # the last line was cut: this record starts afresh
            view = memoryview(data)
            while view:  # a regular file takes it whole; the loop only guards the rule
                view = view[os.write(fd, view) :]
            os.fsync(fd)
        finally:
            os.close(fd)  # closing releases the lock

    def scan(self) -> StoreScan:
        """Read every line; sort them into intact records, damaged lines and old lines."""
        found = StoreScan()
        if not self.path.exists():
            return found
        with self.path.open("rb") as fh:
            lines = fh.read().split(b"\n")
        for number, raw in enumerate(lines, start=1):
            if not raw.strip():
                continue
            try:
                row = json.loads(raw)
            except (json.JSONDecodeError, UnicodeDecodeError):
                found.corrupt.append(number)
                continue
            if not isinstance(row, dict):
                found.corrupt.append(number)
            elif CHECKSUM not in row:
                found.legacy += 1
                found.rows.append(row)
            elif row.pop(CHECKSUM) == checksum(row):
                found.rows.append(row)
            else:
                found.corrupt.append(number)
        return found

    def rows(self) -> list[dict[str, Any]]:
        """The intact records, in file order."""
        return self.scan().rows
