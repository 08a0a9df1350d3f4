"""The contract between the solver and the problem it solves.

The Newton solver and the load stepping depend on this protocol only, never on a
concrete model: a problem is an energy of the free DOFs ``q`` at a load, with
its gradient and tangent, validity measures, contact multipliers for the
augmented-Lagrangian loop, and a step state (multipliers, material histories,
time) that the stepping saves, restores on a cut-back and commits.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from confiner.solver._low_rank import LowRankTangent

Array = NDArray[np.float64]


class Energy(Protocol):
    """An energy split into parts; the solver needs the sum."""

    @property
    def total(self) -> float:
        """The total potential energy."""
        ...


class NonlinearProblem(Protocol):
    """What :func:`~confiner.solver.newton_solve`, :func:`~confiner.solver.ramp` and
    :func:`~confiner.solver.ramp_to_force` need of a problem.

    ``u`` is the full DOF vector, ``q`` the free DOFs; ``load`` the piston travel
    that the prescribed DOFs follow (``u = pattern * load + scatter(q)``).
    """

    #: Number of DOFs, free and prescribed.
    n_dofs: int
    #: The free DOFs' global numbers.
    free_dofs: NDArray[np.int64]
    #: Norm below which the last assembled residual is round-off (set by ``gradient``).
    roundoff_floor: float

    @property
    def n_free(self) -> int:
        """Number of unknowns."""
        ...

    @property
    def stateful(self) -> bool:
        """Whether a material keeps a history (loads then follow time, not a search)."""
        ...

    def displacement(self, q: Array, load: float) -> Array:
        """The full DOF vector of free DOFs ``q`` at ``load``."""
        ...

    def energy(self, u: Array) -> Energy:
        """Total potential energy at ``u``."""
        ...

    def gradient(self, u: Array) -> tuple[Array, Array]:
        """Reduced gradient of the energy and the full elastic force vector."""
        ...

    def tangent(
        self, u: Array, geometric: bool = True, convex: bool = False
    ) -> sp.csr_matrix | LowRankTangent:
        """Reduced Hessian (``convex``: a positive semi-definite stand-in); a sparse
        matrix plus a low-rank part where global terms couple many DOFs."""
        ...

    def min_jacobian(self, u: Array) -> float:
        """Smallest volume ratio anywhere (> 0 for an admissible state)."""
        ...

    def piston_force(self, f_int: Array) -> float:
        """The load's reaction from the full elastic force vector."""
        ...

    def max_complementarity(self, u: Array) -> float:
        """Largest contact KKT residual (D0)."""
        ...

    def multipliers(self) -> list[Array]:
        """Copies of the contact multipliers."""
        ...

    def set_multipliers(self, values: Sequence[Array]) -> None:
        """Replace the contact multipliers."""
        ...

    def penalties(self) -> list[Array]:
        """Per-point contact penalties, shaped like the multipliers."""
        ...

    def set_penalties(self, values: Sequence[Array]) -> None:
        """Replace the per-point contact penalties."""
        ...

    def uzawa_multipliers(self, u: Array) -> list[Array]:
        """The Uzawa update of every multiplier at ``u`` (not applied)."""
        ...

    def update_multipliers(self, u: Array) -> float:
        """Apply the Uzawa update; return the largest change."""
        ...

    def snapshot(self) -> Any:
        """The step state: multipliers, material histories and time."""
        ...

    def restore(self, state: Any) -> None:
        """Go back to the state a :meth:`snapshot` returned."""
        ...

    def begin_step(self, u_start: Array, time: float) -> None:
        """Commit the histories reached at ``u_start`` and start a step ending at ``time``."""
        ...
