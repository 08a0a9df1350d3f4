"""The result of one forward simulation: immutable, light, and self-contained."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from confiner.config import Config

if TYPE_CHECKING:
    from confiner.solver import StepRecord

STATUS_CONVERGED = "converged"
STATUS_FAILED = "failed"
STATUS_INVALID = "invalid"

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class ResultMesh:
    """The geometry a result is drawn and written on (no solver objects).

    Attributes
    ----------
    points : ndarray, shape (n, 2) or (n, 3)
        Reference node coordinates / D0.
    regions : mapping of str to ndarray
        Quad9 (hexahedron27 in 3D) connectivity of each named region.
    cell_regions : tuple of str
        The regions that make the cell.
    cell_surface : ndarray of int
        The cell's free surface nodes, in order.
    kinematics : str
        ``"axisymmetric"``, ``"plane_strain"`` or ``"3d"``.
    element : str
        The element type of every region (VTK name).
    """

    points: Array
    regions: Mapping[str, IntArray]
    cell_regions: tuple[str, ...]
    cell_surface: IntArray
    kinematics: str
    element: str = "quad9"

    @property
    def n_points(self) -> int:
        """Number of nodes."""
        return len(self.points)

    def positions(self, u: Array) -> Array:
        """Current node positions for a displacement vector ``u``."""
        return self.points + np.asarray(u).reshape(self.points.shape)


@dataclass(frozen=True)
class Result:
    """Outcome of :func:`confiner.simulate`; dimensionless (D0, E_gel).

    Immutable: derive a changed copy with :meth:`replace`.

    Attributes
    ----------
    status : str
        ``"converged"`` (a valid equilibrium), ``"failed"`` (no equilibrium was
        reached) or ``"invalid"`` (an equilibrium that fails a validity check).
    reason : str
        Why, in words.
    lambda_d : float
        Largest lateral cell diameter / D0 (what the microscope measures).
    height : float
        Cell height / D0: the highest point of the sampled cell surface above the
        glass (z = 0), as a microscope measures it.
    lowest_point : float
        z of the lowest sampled point of the cell surface / D0 (0 on the glass;
        below -1e-3 the result is invalid).
    contact_radius : float
        Radius of the gel-cell contact zone / D0.
    piston_force : float
        Force on the piston / (E_gel D0^2); axisymmetric: total, plane strain:
        per unit depth and for the half model x >= 0.
    piston_pressure : float
        Piston force over the piston area, / E_gel.
    displacement : float
        Piston travel / D0 (the load in displacement mode, the answer in pressure mode).
    volume_ratio : float
        Cell volume / initial volume.
    energy : float
        Potential energy for comparing equilibrium branches: the strain energy
        (pressure mode: minus the piston work), / (E_gel D0^3).
    min_jacobian : float
        Smallest volume ratio J at any node, sample point (5x5 per element) or
        Gauss point (> 0 when valid).
    max_penetration : float
        Largest penetration of any contact pair / D0.
    interior_pressure : float
        Mean pressure of a cortex-shell cell's interior / E_gel (NaN for a cell of
        one region; ``confiner.model._cortex.interior_pressure``).
    footprint : mapping
        3D models: the outline seen from above against the initial footprint
        (``lambda_x``, ``lambda_y``, ``area_ratio``, ``lambda_area``;
        :func:`confiner.model._measure3d.footprint_3d`); empty for the 2D models.
    penetrations : mapping
        Every penetration check's depth by site / D0 (``max_penetration`` is the
        largest), and the measures reported but not checked, marked "(not checked)"
        (:class:`~confiner.results._validity.Penetration`).
    self_intersections : int
        Crossings of the deformed cell surface with itself (0 when valid: the
        model has no cell self-contact, so a folded surface is reported invalid).
    newton_iterations : int
        Newton iterations (one tangent assembly and factorisation each).
    chord_steps : int
        Further steps that reused an earlier factorisation (the contact
        re-solves at the final load; one back-substitution each).
    convexified_steps : int
        Newton iterations whose tangent was indefinite and whose step came from
        its convexified (projected) form (included in ``newton_iterations``).
    mesh : ResultMesh or None
        The reference geometry (for plots and VTU files).
    steps : tuple of StepRecord
        Every converged load step, with its time and displacement vector.
    """

    config: Config
    status: str
    reason: str
    lambda_d: float = float("nan")
    height: float = float("nan")
    lowest_point: float = float("nan")
    contact_radius: float = float("nan")
    piston_force: float = float("nan")
    piston_pressure: float = float("nan")
    displacement: float = float("nan")
    volume_ratio: float = float("nan")
    energy: float = float("nan")
    min_jacobian: float = float("nan")
    max_penetration: float = float("nan")
    self_intersections: int = 0
    interior_pressure: float = float("nan")
    footprint: Mapping[str, float] = field(default_factory=dict)
    penetrations: Mapping[str, float] = field(default_factory=dict)
    newton_iterations: int = 0
    chord_steps: int = 0
    convexified_steps: int = 0
    load_steps: int = 0
    augmentations: int = 0
    wall_time_s: float = 0.0
    n_nodes: int = 0
    n_elements: int = 0
    n_dofs: int = 0
    timings: Mapping[str, float] = field(default_factory=dict)
    history: tuple[Mapping[str, float], ...] = ()
    mesh: ResultMesh | None = field(default=None, repr=False)
    steps: tuple[StepRecord, ...] = field(default=(), repr=False)

    @property
    def converged(self) -> bool:
        """True when the result is a valid equilibrium."""
        return self.status == STATUS_CONVERGED

    @property
    def final_displacement(self) -> Array | None:
        """The displacement vector of the final state (None without steps)."""
        return self.steps[-1].u if self.steps else None

    def replace(self, **changes: Any) -> Result:
        """A copy with ``changes`` applied."""
        return replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        """Plain-data summary (JSON-ready): scalars, history and the configuration."""
        keys = [
            "status", "reason", "lambda_d", "height", "lowest_point", "contact_radius",
            "piston_force", "piston_pressure", "displacement", "volume_ratio", "energy",
            "min_jacobian", "max_penetration", "self_intersections", "newton_iterations",
            "chord_steps", "convexified_steps", "load_steps", "augmentations", "wall_time_s",
            "n_nodes", "n_elements", "n_dofs",
        ]  # fmt: skip
        out: dict[str, Any] = {k: getattr(self, k) for k in keys}
        if self.interior_pressure == self.interior_pressure:  # a cortex-shell cell's
            out["interior_pressure"] = self.interior_pressure
        if self.footprint:
            out["footprint"] = dict(self.footprint)
        if self.penetrations:
            out["penetrations"] = dict(self.penetrations)
        out["converged"] = self.converged
        out["modulus_ratio"] = self.config.modulus_ratio
        out["timings"] = dict(self.timings)
        out["history"] = [dict(h) for h in self.history]
        out["config"] = self.config.to_dict()
        out["config_hash"] = self.config.digest()
        return out
