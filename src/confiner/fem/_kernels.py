"""The compiled kernel families by name: what a law's ``compiled_law()`` hook selects."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from confiner.fem._compiled import CompiledBody, CompiledNeoHooke, compiled_kernels_available
from confiner.fem._compiled_laws import mooney_rivlin_body, ogden_body
from confiner.materials import CompiledLaw

Array = NDArray[np.float64]


#: Compiled kernel families by the name a law's ``compiled_law()`` gives (see
#: :class:`confiner.materials.CompilableLaw`). Each takes ``(dofs, dNdX, hoop, dV,
#: axisymmetric, *parameters, samples=...)``.
KERNEL_FAMILIES: dict[str, Callable[..., CompiledBody]] = {
    "neo_hooke": CompiledNeoHooke,
    "mooney_rivlin": mooney_rivlin_body,
    "ogden": ogden_body,
}


def compiled_body(
    law: CompiledLaw,
    dofs: NDArray[np.int64],
    dNdX: Array,
    hoop: Array,
    dV: Array,
    axisymmetric: bool,
    samples: tuple[Array, Array, Array, Array, Array, NDArray[np.bool_], Array],
) -> CompiledBody | None:
    """The compiled kernels of one body for ``law``, or None (no numba, or no family of
    that name: the body then uses the law's numpy routines)."""
    family = KERNEL_FAMILIES.get(law.kernel)
    if family is None or not compiled_kernels_available():
        return None
    return family(dofs, dNdX, hoop, dV, axisymmetric, *law.parameters, samples=samples)
