"""Quad9 boundary faces set up for an integral over them (a volume, an area), in 3D.

The 3D counterpart of :mod:`confiner.fem._edge_loop`: the enclosed volume
(:class:`~confiner.fem._enclosed_volume_3d.EnclosedVolume3D`) and the surface tension
(:class:`~confiner.fem._surface_tension_3d.SurfaceTension3D`) both integrate over a
set of quad9 faces of the 3D mesh: each face's nine nodes, its 27 global DOFs, and the
quad9 basis at a tensor Gauss-Legendre rule. :class:`FaceLoop` holds that set-up;
each integral brings its rule's order and its integrand.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._quad9 import gauss_legendre_2d, shape_functions

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


class FaceLoop:
    """A set of quad9 faces with a Gauss rule and the quad9 basis at its points.

    Parameters
    ----------
    points : ndarray, shape (n_points, 3)
        Reference nodal coordinates of the whole problem (D0).
    faces : ndarray of int, shape (m, 9)
        Quad9 faces (node lists in quad9 order).
    order : int
        Gauss-Legendre points per face direction.

    Attributes
    ----------
    dofs : ndarray of int, shape (m, 27)
        Global DOFs of every face: node-major, (x, y, z) per node.

    Examples
    --------
    >>> import numpy as np
    >>> loop = FaceLoop(np.zeros((9, 3)), np.arange(9)[None], order=3)
    >>> loop.dofs.shape, loop.n_dofs, float(loop.assemble(np.ones((1, 27))).sum())
    ((1, 27), 27, 27.0)
    """

    def __init__(self, points: Array, faces: IntArray, *, order: int) -> None:
        self.points = np.asarray(points, dtype=float)
        self.faces = np.asarray(faces, dtype=np.int64).reshape(-1, 9)
        xi, self._w = gauss_legendre_2d(order)
        N, dN = shape_functions(xi)
        self._N, self._Nxi, self._Neta = N, dN[:, :, 0], dN[:, :, 1]  # each (Q, 9)
        self.dofs = (3 * self.faces[:, :, None] + np.arange(3)).reshape(-1, 27)

    @property
    def n_dofs(self) -> int:
        """Length of the global displacement vector (3 n_points)."""
        return 3 * len(self.points)

    def positions(self, u: Array) -> Array:
        """Current nodal positions of every face at global displacement ``u``, (m, 9, 3)."""
        return (self.points + np.asarray(u).reshape(-1, 3))[self.faces]

    def assemble(self, face_values: Array) -> Array:
        """Sum per-face values over :attr:`dofs`, (m, 27), into a global vector (3 n_points)."""
        out: Array = np.bincount(
            self.dofs.ravel(), weights=face_values.ravel(), minlength=self.n_dofs
        ).astype(float)
        return out
