"""A folder of before/after pairs: ``<name>_before.<ext>`` next to ``<name>_after.<ext>``."""

from __future__ import annotations

import os
import re
from pathlib import Path

from confiner.measure._errors import ImageError

_ROLE = re.compile(r"^(?P<name>.+?)[_-](?P<role>before|after)\.(?P<ext>[A-Za-z0-9.]+)$", re.I)


def find_pairs(folder: str | os.PathLike[str]) -> list[tuple[str, Path, Path]]:
    """The before/after pairs in a folder, sorted by name.

    Files are paired by name: ``cellsA_before.tif`` with ``cellsA_after.tif``
    (``-before``/``-after`` too, any case, any image suffix).

    Returns
    -------
    list of (name, before, after)

    Raises
    ------
    ImageError
        No pair found, or a file whose partner is missing (named in the message).
    """
    root = Path(folder)
    if not root.is_dir():
        raise ImageError(f"{root}: not a folder")
    found: dict[str, dict[str, Path]] = {}
    for path in sorted(root.iterdir()):
        m = _ROLE.match(path.name)
        if m and path.is_file():
            found.setdefault(m["name"], {})[m["role"].lower()] = path
    if not found:
        raise ImageError(
            f"{root}: no <name>_before.<ext> / <name>_after.<ext> image pairs in this folder"
        )
    alone = [
        f"{next(iter(roles.values())).name} (no {'after' if 'before' in roles else 'before'})"
        for roles in found.values()
        if len(roles) != 2
    ]
    if alone:
        raise ImageError(f"{root}: unpaired file(s): {', '.join(alone)}; add or remove them")
    return [(name, roles["before"], roles["after"]) for name, roles in sorted(found.items())]
