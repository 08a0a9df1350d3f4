"""The interface every hyperelastic material implements."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@runtime_checkable
class Hyperelastic(Protocol):
    """A hyperelastic material law, evaluated on batches of 3x3 deformation gradients.

    All inputs ``F`` have shape ``(..., 3, 3)``. Implementations are stateless and
    dimensionless (stresses in units of the gel modulus inside confiner).
    """

    def energy(self, F: Array) -> Array:
        """Strain-energy density Psi(F), shape ``(...)``; zero at F = I."""
        ...

    def stress(self, F: Array) -> Array:
        """First Piola-Kirchhoff stress P = dPsi/dF, shape ``(..., 3, 3)``."""
        ...

    def tangent(self, F: Array) -> Array:
        """Material tangent A_iJkL = dP_iJ/dF_kL, shape ``(..., 3, 3, 3, 3)``."""
        ...

    def scaled(self, factor: float) -> Hyperelastic:
        """The same law with every modulus multiplied by ``factor``."""
        ...


@runtime_checkable
class Volumetric(Protocol):
    """A volumetric energy U(J) per reference volume, for mixed formulations."""

    def values(self, J: Array) -> tuple[Array, Array, Array]:
        """U(J), U'(J) and U''(J); U = +inf where J <= 0."""
        ...


@runtime_checkable
class SplitHyperelastic(Hyperelastic, Protocol):
    """A law written as W(F) = W_rest(F) + U(J), so U can be mixed-interpolated."""

    def split_volumetric(self, keep_pointwise: float = 0.0) -> tuple[Hyperelastic, Volumetric]:
        """The law without (most of) its volumetric part, and that part.

        ``keep_pointwise`` is the bulk stiffness, as a multiple of the shear modulus,
        left in the first law (evaluated at every Gauss point); 0 moves it all.
        """
        ...


@dataclass(frozen=True)
class CompiledLaw:
    """What compiled element kernels need to evaluate a law: the kernel family and its
    parameters (see :meth:`CompilableLaw.compiled_law` and :mod:`confiner.fem._compiled`).

    Parameters
    ----------
    kernel : str
        Name of the compiled kernel family (``"neo_hooke"``).
    parameters : tuple of float
        The law's parameters in the order that family takes them (neo-Hooke: mu,
        lambda).
    """

    kernel: str
    parameters: tuple[float, ...]


@runtime_checkable
class CompilableLaw(Protocol):
    """The compiled-kernel hook: a law that compiled element kernels can evaluate.

    A body runs its element loops compiled when its law's ``compiled_law()`` names a
    kernel family that :mod:`confiner.fem._compiled` has (and numba is available);
    otherwise, and for any law without the method, it uses the law's numpy
    ``energy``/``stress``/``tangent``. A subclass that changes the energy must
    override the method (return None, or its own kernel family).
    """

    def compiled_law(self) -> CompiledLaw | None:
        """The kernel family and parameters of this law, or None (numpy path)."""
        ...


@runtime_checkable
class StatefulLaw(Protocol):
    """A law whose stress depends on its history through internal variables.

    The body keeps one state array per Gauss point (leading shape ``(E, Q)``) and
    drives the law through an incremental variational update: within a load step
    of duration ``dt`` the law is the hyperelastic *incremental potential*
    ``incremental(state_n, dt)``, a function of F alone (the state committed at the
    start of the step frozen), so that Newton keeps a symmetric tangent; once the
    step is accepted, ``updated_state(F, state_n, dt)`` gives the state at its end.
    The stepping saves and restores the committed state with the step (cut-backs)
    through :meth:`confiner.model.Problem.snapshot`.
    """

    def initial_state(self, shape: tuple[int, ...]) -> Array:
        """The state of the undeformed, relaxed material at points of ``shape``."""
        ...

    def incremental(self, state: Array, dt: float) -> Hyperelastic:
        """The step's incremental potential, given the committed ``state`` and the
        step duration ``dt`` (> 0)."""
        ...

    def updated_state(self, F: Array, state: Array, dt: float) -> Array:
        """The state at the end of a step of duration ``dt`` that ended at ``F``."""
        ...
