"""Optional compiled kernels (numba): availability switch and the common decorator.

numba is an optional dependency (the ``fast`` extra). Without it, or with
``CONFINER_NO_NUMBA=1`` (the benchmark's baseline), every kernel's numpy
counterpart runs instead; the unit tests check both against each other.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any, TypeVar, cast

numba: Any
try:  # pragma: no cover - exercised by whichever environment runs the tests
    import numba
except ImportError:  # pragma: no cover
    numba = None

Function = TypeVar("Function", bound=Callable[..., Any])


def compiled_kernels_available() -> bool:
    """Whether the compiled kernels can be used (numba importable, not switched off)."""
    return numba is not None and os.environ.get("CONFINER_NO_NUMBA") != "1"


def jit(function: Function) -> Function:
    """Compile ``function`` with numba (serial, cached on disk); unchanged without numba.

    Serial kernels: numba's default threading layer aborts when two Python
    threads (a threaded Dask sweep) enter parallel kernels at once; the sweeps
    parallelise over processes instead. ``cache=True`` keeps the machine code
    between processes (about 3 s of compilation on first use).
    """
    if numba is None:
        return function
    return cast(Function, numba.njit(cache=True, nogil=True, error_model="numpy")(function))
