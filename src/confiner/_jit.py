"""Optional compiled kernels (numba): availability switch and the common decorator.

numba is an optional dependency (the ``fast`` extra). Without it, or with
``CONFINER_NO_NUMBA=1`` (the benchmark's baseline), every kernel's numpy
counterpart runs instead; the unit tests check both against each other.
"""

from __future__ import annotations

import os
import threading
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

    ``cache=True`` keeps the machine code between processes: the first solve on a
    machine compiles every kernel (about 17 s on 2 cores, measured on the default
    model with an empty cache), later ones load it.
    """
    if numba is None:
        return function
    return cast(Function, numba.njit(cache=True, nogil=True, error_model="numpy")(function))


def jit_parallel(function: Function) -> Function:
    """Compile ``function`` with numba's parallel loops (``prange``), cached on disk.

    Call it under :data:`parallel_lock`: numba's fallback threading layer
    (``workqueue``, when neither OpenMP nor TBB is found) aborts the process when
    two Python threads (a threaded Dask sweep) enter parallel kernels at once.
    """
    if numba is None:
        return function
    return cast(
        Function,
        numba.njit(cache=True, nogil=True, parallel=True, error_model="numpy")(function),
    )


#: Held around every call of a parallel kernel (see :func:`jit_parallel`).
parallel_lock = threading.Lock()

prange: Any = range if numba is None else numba.prange


_forked_child = False


def _note_fork() -> None:
    global _forked_child
    _forked_child = True


# GNU OpenMP (numba's ``omp`` layer on Linux) is not fork-safe: a child forked after
# the parent ran a parallel kernel must not start one (numba would end the child).
if hasattr(os, "register_at_fork"):  # POSIX only
    os.register_at_fork(after_in_child=_note_fork)


def kernel_threads() -> int:
    """Threads for the parallel element loops.

    ``CONFINER_KERNEL_THREADS`` if set (1: serial kernels, the benchmark's
    baseline and what worker processes of a sweep use), else numba's count;
    always 1 in a forked child process (a process-pool worker).
    """
    if _forked_child:
        return 1
    value = os.environ.get("CONFINER_KERNEL_THREADS")
    if value:
        return max(1, int(value))
    return int(numba.get_num_threads()) if numba is not None else 1
