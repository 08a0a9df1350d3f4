"""A dead pressure p on the wall of a cavity: the energy -p (V(u) - V0).

V is the volume the cavity's boundary encloses (:class:`EnclosedVolume`, seed eq.
33), so the load follows the deformed wall (a follower pressure that is
conservative: its work is p dV). Used to inflate a shell (the cortex's membrane
check, ``tests/verification/test_cortex_shell.py``).

Derivatives: -p dV/du and -p d2V/du2 (edge blocks, no low-rank part).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._enclosed_volume import EnclosedVolume, VolumeTerm
from confiner.fem._global_term import TermHessian, psd_blocks

Array = NDArray[np.float64]


class CavityPressure(VolumeTerm):
    """Pi = -p (V(u) - V0) on the volume of a cavity.

    Parameters
    ----------
    volume : EnclosedVolume
        The cavity's volume (its edges run with the cavity on their left).
    pressure : float
        p / E_gel (> 0 inflates); may be changed between solves (a load ramp).
    name : str
        Label used in messages.

    Examples
    --------
    >>> import numpy as np
    >>> from confiner.fem import PlaneStrain
    >>> pts = np.array([[0, 0], [.5, 0], [1, 0], [1, .5], [1, 1], [.5, 1], [0, 1], [0, .5]])
    >>> edges = np.array([[0, 1, 2], [2, 3, 4], [4, 5, 6], [6, 7, 0]])
    >>> term = CavityPressure(EnclosedVolume(pts, edges, PlaneStrain()), 2.0)
    >>> u = np.zeros(16); u[0::2] = 0.1 * pts[:, 0]  # V: 1 -> 1.1
    >>> round(term.energy(u), 12)
    -0.2
    """

    def __init__(self, volume: EnclosedVolume, pressure: float, name: str = "cavity") -> None:
        super().__init__(volume, name)
        self.pressure = float(pressure)

    def energy(self, u: Array) -> float:
        """-p (V - V0) (E_gel D0^3)."""
        return -self.pressure * (self.volume.volume(u) - self.reference_volume)

    def gradient(self, u: Array) -> Array:
        """-p dV/du, global."""
        return -self.pressure * self.volume.gradient(u)

    def hessian(self, u: Array, convex: bool = False) -> TermHessian:
        """-p d2V/du2 in edge blocks; with ``convex``, projected onto the PSD cone."""
        blocks = -self.pressure * self.volume.edge_hessians(u)
        blocks = psd_blocks(blocks) if convex else blocks
        return TermHessian.of_blocks(self.dofs, blocks, self.volume.n_dofs)
