"""Package namespaces whose names are imported on first use (PEP 562).

``confiner``, ``confiner.curves`` and ``confiner.identify`` map each public name to
the private module that defines it, so that ``confiner --help`` or a single look-up
does not import the FE model, pandas or scipy.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any


def lazy_getattr(package: str, names: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` that imports ``names[name]`` on first access and caches it.

    Examples
    --------
    >>> getattr_ = lazy_getattr("confiner", {"identify_cells": "confiner.identify._lookup"})
    >>> getattr_("identify_cells").__name__
    'identify_cells'
    """

    def module_getattr(name: str) -> Any:
        if name in names:
            value = getattr(importlib.import_module(names[name]), name)
            setattr(sys.modules[package], name, value)
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    return module_getattr
