"""Output-file rules shared by ``compare`` and ``report``.

An input is never written, even with ``--force``; an existing output is
replaced only with ``--force``; the file type must be one the command writes.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence
from pathlib import Path


def output_problem(
    out: str | os.PathLike[str],
    inputs: Sequence[str | os.PathLike[str]],
    *,
    force: bool,
    suffixes: Sequence[str],
) -> str | None:
    """Why ``out`` cannot be written (one line), or None when it can."""
    path = Path(out)
    if path.suffix.lower() not in suffixes:
        return (
            f"{path}: expected a {' or '.join(suffixes)} file name, got {path.suffix or 'none'!r}"
        )
    if path.is_dir():
        return f"{path}: is a folder; give a file name"
    for item in inputs:
        if path.exists() and Path(item).exists() and path.resolve() == Path(item).resolve():
            return (
                f"{path}: is an input of this command; it is never overwritten, choose another name"
            )
    if path.exists() and not force:
        return f"{path}: exists; pass --force to replace it"
    parent = path.parent if str(path.parent) else Path(".")
    if parent.exists() and not os.access(parent, os.W_OK):
        return f"{path}: the folder {parent} is not writable"
    return None


def confidence_level(text: str) -> float:
    """argparse type: a confidence level in (0, 1)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1), got {text!r}") from None
    if not 0.0 < value < 1.0:
        hint = f" (for {value:g} % write {value / 100:g})" if 1.0 < value < 100.0 else ""
        raise argparse.ArgumentTypeError(f"must be in (0, 1), e.g. 0.95; got {text!r}{hint}")
    return value
