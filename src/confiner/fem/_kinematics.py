"""Kinematics of a body: axisymmetric or plane strain (2D), or three-dimensional.

The kinematics is a *type*, not a flag: it says which components of the 3x3
deformation gradient are active, how nodal displacements map onto them and how
a 2D area element becomes a volume element (in 3D: all nine, dV itself).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True)
class PlaneStrain:
    """Plane strain in the (x, y) plane; F_33 = 1, volumes per unit depth."""

    name: str = "plane_strain"
    #: Displacement components per node.
    dim: int = 2
    #: Whether the last active component is the hoop stretch u_r / r.
    hoop: bool = False
    #: Axis labels of the reference coordinates.
    axis_labels: tuple[str, ...] = ("x", "y")
    components: NDArray[np.int64] = field(
        default_factory=lambda: np.array([[0, 0], [0, 1], [1, 0], [1, 1]])
    )

    def volume_factor(self, radius: Array) -> Array:
        """Factor turning dA into dV (unit depth)."""
        return np.ones_like(radius)

    def operator(self, N: Array, dNdX: Array, radius: Array) -> Array:
        """Map from element nodal displacements to active F components.

        Parameters
        ----------
        N : ndarray, shape (Q, 9)
        dNdX : ndarray, shape (E, Q, 9, 2)
        radius : ndarray, shape (E, Q)

        Returns
        -------
        ndarray, shape (E, Q, C, 18)
        """
        return _in_plane_operator(dNdX, self.components)


@dataclass(frozen=True)
class Axisymmetric:
    """Axisymmetric kinematics; coordinate 0 is the radius r, coordinate 1 the axis z.

    The hoop stretch is F_thth = 1 + u_r / r and dV = 2 pi r dA.
    """

    name: str = "axisymmetric"
    #: Displacement components per node.
    dim: int = 2
    #: Whether the last active component is the hoop stretch u_r / r.
    hoop: bool = True
    #: Axis labels of the reference coordinates.
    axis_labels: tuple[str, ...] = ("r", "z")
    components: NDArray[np.int64] = field(
        default_factory=lambda: np.array([[0, 0], [0, 1], [1, 0], [1, 1], [2, 2]])
    )

    def volume_factor(self, radius: Array) -> Array:
        """Factor 2 pi r turning dA into dV."""
        return 2.0 * np.pi * radius

    def operator(self, N: Array, dNdX: Array, radius: Array) -> Array:
        """Map from element nodal displacements to active F components (see PlaneStrain)."""
        B = _in_plane_operator(dNdX, self.components)
        n_nodes = N.shape[1]
        hoop = N[None, :, :] / radius[:, :, None]  # (E, Q, 9)
        B[:, :, 4, 0 : 2 * n_nodes : 2] = hoop
        return B


def _in_plane_operator(dNdX: Array, components: NDArray[np.int64]) -> Array:
    n_elem, n_qp, n_nodes, _ = dNdX.shape
    B = np.zeros((n_elem, n_qp, len(components), 2 * n_nodes))
    for c, (i, J) in enumerate(components):
        if i < 2 and J < 2:
            B[:, :, c, i : 2 * n_nodes : 2] = dNdX[:, :, :, J]
    return B


@dataclass(frozen=True)
class ThreeD:
    """Three-dimensional kinematics: every component of F active, no hoop term.

    The components are (i, J) in row-major order (F_iJ at position 3 i + J). A
    body with this kinematics evaluates F, forces and tangents from the
    shape-function gradients directly (:mod:`confiner.fem._solid3d`); the dense
    :meth:`operator` is the same map written out, for checks.
    """

    name: str = "3d"
    #: Displacement components per node.
    dim: int = 3
    #: Whether the last active component is a hoop stretch (never in 3D).
    hoop: bool = False
    #: Axis labels of the reference coordinates.
    axis_labels: tuple[str, ...] = ("x", "y", "z")
    components: NDArray[np.int64] = field(
        default_factory=lambda: np.array([(i, j) for i in range(3) for j in range(3)])
    )

    def volume_factor(self, radius: Array) -> Array:
        """Factor turning the reference dV into dV: one."""
        return np.ones_like(radius)

    def operator(self, N: Array, dNdX: Array, radius: Array) -> Array:
        """Dense map from element nodal displacements to the nine F components.

        Parameters
        ----------
        N : ndarray, shape (Q, n)
        dNdX : ndarray, shape (E, Q, n, 3)
        radius : ndarray, shape (E, Q)
            Unused (no hoop term).

        Returns
        -------
        ndarray, shape (E, Q, 9, 3 n)
        """
        n_elem, n_qp, n_nodes, _ = dNdX.shape
        B = np.zeros((n_elem, n_qp, 9, 3 * n_nodes))
        for i in range(3):
            for J in range(3):
                B[:, :, 3 * i + J, i : 3 * n_nodes : 3] = dNdX[:, :, :, J]
        return B


Kinematics = PlaneStrain | Axisymmetric | ThreeD


#: Kinematics types by configuration name.
KINEMATICS: dict[str, type[PlaneStrain] | type[Axisymmetric] | type[ThreeD]] = {
    "axisymmetric": Axisymmetric,
    "plane_strain": PlaneStrain,
    "3d": ThreeD,
}


def kinematics_from_name(name: str) -> Kinematics:
    """Return the kinematics object for ``'axisymmetric'``, ``'plane_strain'`` or ``'3d'``."""
    try:
        return KINEMATICS[name]()
    except KeyError:
        raise ValueError(
            f"unknown kinematics {name!r}; expected one of {', '.join(map(repr, KINEMATICS))}"
        ) from None
