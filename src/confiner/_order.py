"""Natural order of labels: numbers inside them by value ("gel 5" before "gel 15").

One order for every table, chart and comparison, so that a group appears in the
same place everywhere.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

_NUMBER = re.compile(r"(\d+(?:\.\d+)?)")


def natural_key(text: object) -> tuple[tuple[int, float, str], ...]:
    """Sort key ordering embedded numbers by value: ``"gel 5" < "gel 15"``.

    Examples
    --------
    >>> sorted(["15", "5", "1"], key=natural_key)
    ['1', '5', '15']
    >>> sorted(["dish 10", "dish 9", "control"], key=natural_key)
    ['control', 'dish 9', 'dish 10']
    """
    parts = _NUMBER.split(str(text).strip().lower())
    key: list[tuple[int, float, str]] = []
    for i, part in enumerate(parts):
        if i % 2:
            key.append((0, float(part), ""))
        elif part:
            key.append((1, 0.0, part))
    return tuple(key)


def natural_order(values: Iterable[object]) -> list[str]:
    """Distinct values as text, in natural order (see :func:`natural_key`)."""
    return sorted({str(v) for v in values}, key=natural_key)
