"""The seed's volume penalty (eq. 32), scaled to a dimensionless parameter.

The seed adds (p_seed / 2) (V - V0)^2 to the potential energy, V the body's
current volume (from its boundary, eq. 33: :class:`EnclosedVolume`). Its p_seed
has units of modulus / volume, so the same number means different things on
different bodies and meshes. Here the term is

    Pi = (p / 2) E V0 (V / V0 - 1)^2,

a bulk-like modulus ``p E`` (E the body's Young's modulus) acting on the mean
volumetric strain V / V0 - 1, integrated over the body's volume V0: ``p`` is
dimensionless and scale-free (the same p for a 10 um or a 20 um cell, in any
units), and p_seed = p E / V0. For comparison, the neo-Hooke law's own
small-strain bulk modulus is E / (3 (1 - 2 nu)): 0.83 E at nu = 0.3, 16.7 E at
nu = 0.49. The penalty holds the body's *total* volume, not J = 1 pointwise.

Derivatives (g = dV/du, H_V = d2V/du2):

    dPi/du = p E (V/V0 - 1) g,
    d2Pi/du2 = (p E / V0) g g^T + p E (V/V0 - 1) H_V.

The first part is rank one and positive semi-definite for p >= 0; it couples
every boundary DOF, so it is handed over as a low-rank factor, never assembled.
H_V is a sum of 6x6 blocks, one per boundary edge.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._enclosed_volume import BoundaryVolume, VolumeTerm
from confiner.fem._global_term import TermHessian, psd_blocks

Array = NDArray[np.float64]


class VolumePenalty(VolumeTerm):
    """Pi = (p / 2) E V0 (V / V0 - 1)^2 on the volume a set of boundary edges encloses.

    Parameters
    ----------
    volume : BoundaryVolume
        The body's enclosed volume (:class:`EnclosedVolume`: its edges and kinematics;
        in 3D :class:`~confiner.fem._enclosed_volume_3d.EnclosedVolume3D`: its faces).
    penalty : float
        Dimensionless p >= 0 (0: no term).
    modulus : float
        The body's Young's modulus E (units of E_gel).
    name : str
        Label used in messages.

    Examples
    --------
    >>> import numpy as np
    >>> from confiner.fem import PlaneStrain
    >>> from confiner.fem._enclosed_volume import EnclosedVolume
    >>> pts = np.array([[0, 0], [.5, 0], [1, 0], [1, .5], [1, 1], [.5, 1], [0, 1], [0, .5]])
    >>> edges = np.array([[0, 1, 2], [2, 3, 4], [4, 5, 6], [6, 7, 0]])
    >>> term = VolumePenalty(EnclosedVolume(pts, edges, PlaneStrain()), 10.0, 2.0)
    >>> u = np.zeros(16); u[0::2] = 0.1 * pts[:, 0]  # x stretched by 1.1: V / V0 = 1.1
    >>> round(term.energy(u), 12)  # (10 / 2) * 2 * 1 * 0.1^2
    0.1
    """

    def __init__(
        self, volume: BoundaryVolume, penalty: float, modulus: float, name: str = "body"
    ) -> None:
        if not penalty >= 0.0:
            raise ValueError(f"{name}: the volume penalty must be >= 0, got {penalty!r}")
        if not modulus > 0.0:
            raise ValueError(f"{name}: the modulus must be > 0, got {modulus!r}")
        super().__init__(volume, name)
        self.penalty = float(penalty)
        self.modulus = float(modulus)
        if not self.reference_volume > 0.0:
            raise ValueError(
                f"{name}: the boundary encloses a volume of {self.reference_volume:.3g}; "
                "its edges must run with the body on their left"
            )

    @property
    def stiffness(self) -> float:
        """p E: the penalty's bulk-like modulus (units of E_gel)."""
        return self.penalty * self.modulus

    def volume_ratio(self, u: Array) -> float:
        """V / V0 at global displacement ``u``."""
        return self.volume.volume(u) / self.reference_volume

    def energy(self, u: Array) -> float:
        """Pi (E_gel D0^3; plane strain per unit depth)."""
        strain = self.volume_ratio(u) - 1.0
        return 0.5 * self.stiffness * self.reference_volume * strain * strain

    def gradient(self, u: Array) -> Array:
        """dPi/du = p E (V/V0 - 1) dV/du, global."""
        return self.stiffness * (self.volume_ratio(u) - 1.0) * self.volume.gradient(u)

    def hessian(self, u: Array, convex: bool = False) -> TermHessian:
        """(p E / V0) g g^T as a rank-one factor plus p E (V/V0 - 1) d2V/du2 in edge blocks.

        With ``convex`` the edge blocks are projected onto the PSD cone (negative
        eigenvalues set to zero); the rank-one part is PSD already and kept, so
        the whole is PSD. (Each block is decomposed: in plane strain its diagonal
        is zero, which the LDL^T screen of :func:`~confiner.fem._psd.project_psd`
        takes for semi-definite.)
        """
        blocks = self.stiffness * (self.volume_ratio(u) - 1.0) * self.volume.edge_hessians(u)
        blocks = psd_blocks(blocks) if convex else blocks
        weight = self.stiffness / self.reference_volume
        return TermHessian(self.dofs, blocks, self.volume.gradient(u)[:, None], np.array([weight]))
