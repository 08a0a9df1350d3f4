"""Keep numpy's BLAS threads from competing with PARDISO's OpenMP threads.

numpy's OpenBLAS pool and MKL's OpenMP pool (used by PARDISO) both size
themselves to all cores. The batched small matrix products of the element
integrals gain nothing from OpenBLAS threads, while those threads and MKL's
spinning OpenMP threads slow each other down: on 2 cores the default solve
took 15.8 s with both pools at 2 threads and 9.8 s with OpenBLAS at 1
(``benchmarks/run.py``). :func:`blas_single_threaded` limits OpenBLAS (not MKL)
to one thread for the duration of a solve, using threadpoolctl when it is
installed (the ``fast`` extra, with pypardiso); otherwise it does nothing.
``solve(model, restrict_blas_threads=False)`` leaves the threads alone (the
benchmark's baseline).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator


@contextlib.contextmanager
def blas_single_threaded(active: bool = True) -> Iterator[None]:
    """Limit OpenBLAS to one thread inside the block (no-op without threadpoolctl,
    or when not ``active``)."""
    if not active:
        yield
        return
    try:
        from threadpoolctl import ThreadpoolController
    except ImportError:
        yield
        return
    controller = ThreadpoolController().select(internal_api="openblas")
    if not controller.lib_controllers:
        yield
        return
    with controller.limit(limits=1):
        yield
