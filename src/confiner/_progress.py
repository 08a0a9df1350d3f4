"""Progress bars with an ETA (tqdm, on stderr), one switch for the whole package.

Long work (batches of many cells, table builds, sweeps) reports through
:func:`progress`. The command line turns bars off with ``--quiet``; they are
also off when stderr is not a terminal, unless ``CONFINER_PROGRESS=1`` (logs of
batch jobs stay free of carriage returns).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Iterable, Iterator
from typing import Any, TypeVar

T = TypeVar("T")

_enabled: bool = True


def set_enabled(enabled: bool) -> None:
    """Turn progress bars on or off (``--quiet`` turns them off)."""
    global _enabled
    _enabled = enabled


def enabled() -> bool:
    """Whether a bar would be drawn now."""
    if not _enabled:
        return False
    if os.environ.get("CONFINER_PROGRESS") == "1":
        return True
    return bool(getattr(sys.stderr, "isatty", lambda: False)())


def progress(
    items: Iterable[T], *, total: int | None = None, desc: str = "", unit: str = "it"
) -> Iterator[T]:
    """Iterate over ``items`` with a progress bar (points done, rate, ETA) when enabled."""
    if not enabled():
        yield from items
        return
    from tqdm import tqdm

    yield from tqdm(items, total=total, desc=desc, unit=unit, file=sys.stderr, leave=False)


def bar(total: int, *, desc: str = "", unit: str = "it") -> Any:
    """A manual bar (``.update(n)``, ``.close()``, usable as a context manager)."""
    from tqdm import tqdm

    return tqdm(
        total=total, desc=desc, unit=unit, file=sys.stderr, leave=False, disable=not enabled()
    )
