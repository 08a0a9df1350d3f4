"""The volume a 3D body encloses, from an integral over its quad9 boundary faces.

The 3D form of :mod:`confiner.fem._enclosed_volume` (seed eq. 33). By the divergence
theorem applied to the field x_c e_c (one coordinate c, divergence 1),

    V = closed-integral_S x_c n_c dS = sum over faces of
        integral x_c (x_,xi x x_,eta)_c dxi deta,

with each face's nodes ordered so that x_,xi x x_,eta points out of the body. The
integrand vanishes

- on a plane x_c = 0 (for c = z: the glass base, where the cell's z displacement is
  prescribed), and
- on a plane whose normal is perpendicular to e_c and stays so (for c = z: the
  symmetry planes x = 0 and y = 0, whose normal displacement is prescribed, and a
  vertical mid-plane towards a neighbour),

so V needs only the rest of the boundary (the cell's free surface; the gel's bottom,
top and outer sides), provided those planes stay as they are: in the confiner model
they do. The derivatives with respect to the omitted faces' nodes are then
derivatives with respect to prescribed DOFs, or zero, so the gradient and Hessian
over the free DOFs are exact too. With the whole closed boundary
(:func:`closed_boundary_faces`) no condition is needed.

On a quad9 face x(xi, eta) is biquadratic, its tangents of degree (1, 2) and (2, 1),
so the integrand x_c (x_,xi x x_,eta)_c has degree at most 5 in each direction: the
3 x 3 Gauss rule (exact to degree 5 per direction) integrates it, its gradient and
its Hessian exactly. V then equals the bodies' Gauss-point volume (exact for hex27
elements) to round-off (``tests/unit/test_enclosed_volume_3d.py``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from confiner.fem._face_loop import FaceLoop

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Gauss points per face direction: exact for the degree-5 integrand (see above).
FACE_QUADRATURE_ORDER = 3


def closed_boundary_faces(faces: IntArray) -> IntArray:
    """The faces of a hex27 mesh's element faces (outward quad9 node lists, shape
    (E * 6, 9)) met by exactly one element: the whole boundary, outward."""
    faces = np.asarray(faces, dtype=np.int64).reshape(-1, 9)
    key = np.sort(faces, axis=1)
    _, inverse, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return faces[counts[inverse.ravel()] == 1]


class EnclosedVolume3D(FaceLoop):
    """Volume enclosed by a set of outward quad9 faces, with exact derivatives.

    Parameters
    ----------
    points : ndarray, shape (n_points, 3)
        Reference nodal coordinates of the whole problem (D0).
    faces : ndarray of int, shape (m, 9)
        Quad9 faces, nodes ordered so that x_,xi x x_,eta points out of the body; the
        boundary they leave out must lie on the planes of the module notes.
    component : int
        The coordinate c of the divergence theorem's field x_c e_c (2: z).

    Examples
    --------
    The unit cube's six faces:

    >>> import numpy as np
    >>> from confiner.mesh._hex_block import hex_block_cells
    >>> from confiner.fem._hex27 import FACE_NODES
    >>> s = np.linspace(0.0, 1.0, 3)
    >>> grid = np.stack(np.meshgrid(s, s, s, indexing="ij"), axis=-1)
    >>> cells = hex_block_cells(np.arange(27).reshape(3, 3, 3))
    >>> faces = closed_boundary_faces(cells[:, FACE_NODES].reshape(-1, 9))
    >>> round(EnclosedVolume3D(grid.reshape(-1, 3), faces).volume(np.zeros(81)), 12)
    1.0
    """

    def __init__(self, points: Array, faces: IntArray, component: int = 2) -> None:
        if component not in (0, 1, 2):
            raise ValueError(f"component must be 0, 1 or 2, got {component!r}")
        super().__init__(points, faces, order=FACE_QUADRATURE_ORDER)
        self.component = component
        # (c, i, j) cyclic: (x_,xi x x_,eta)_c = i_,xi j_,eta - j_,xi i_,eta
        self._i, self._j = (component + 1) % 3, (component + 2) % 3

    def _face_values(self, u: Array) -> tuple[Array, Array, Array, Array, Array, Array]:
        """At the Gauss points, each (m, Q): x_c, and the tangents' i, j components
        (i_,xi, i_,eta, j_,xi, j_,eta), and the normal's c component."""
        x = self.positions(u)  # (m, 9, 3)
        c, i, j = self.component, self._i, self._j
        xc = x[:, :, c] @ self._N.T
        ixi, ieta = x[:, :, i] @ self._Nxi.T, x[:, :, i] @ self._Neta.T
        jxi, jeta = x[:, :, j] @ self._Nxi.T, x[:, :, j] @ self._Neta.T
        return xc, ixi, ieta, jxi, jeta, ixi * jeta - jxi * ieta

    def volume(self, u: Array) -> float:
        """Enclosed volume (D0^3) at global displacement ``u`` (shape (3 n_points,))."""
        xc, *_, nc = self._face_values(u)
        return float(np.sum(xc * nc * self._w))

    def face_gradients(self, u: Array) -> Array:
        """dV/dx of every face's 27 DOFs, shape (m, 27) (sum them over :attr:`dofs`)."""
        xc, ixi, ieta, jxi, jeta, nc = self._face_values(u)
        w = self._w
        out = np.empty((len(self.faces), 9, 3))
        out[:, :, self.component] = (nc * w) @ self._N
        # d nc / d i_a = Nxi_a j_,eta - j_,xi Neta_a; d nc / d j_a = i_,xi Neta_a - Nxi_a i_,eta
        out[:, :, self._i] = (xc * jeta * w) @ self._Nxi - (xc * jxi * w) @ self._Neta
        out[:, :, self._j] = (xc * ixi * w) @ self._Neta - (xc * ieta * w) @ self._Nxi
        return out.reshape(-1, 27)

    def gradient(self, u: Array) -> Array:
        """dV/du, the global vector of length 3 n_points (zero off the faces' DOFs)."""
        return self.assemble(self.face_gradients(u))

    def face_hessians(self, u: Array) -> Array:
        """d2V/dx2 of every face, local blocks of shape (m, 27, 27) over :attr:`dofs`.

        V is linear in x_c and bilinear in (x_i, x_j) on each face:
        d2V/dc_a di_b = sum_q w N_a (Nxi_b j_,eta - j_,xi Neta_b),
        d2V/dc_a dj_b = sum_q w N_a (i_,xi Neta_b - Nxi_b i_,eta),
        d2V/di_a dj_b = sum_q w x_c (Nxi_a Neta_b - Neta_a Nxi_b), the rest zero.
        V is a sum over faces, so these blocks are the whole Hessian.
        """
        xc, ixi, ieta, jxi, jeta, _ = self._face_values(u)
        N, Nxi, Neta, w = self._N, self._Nxi, self._Neta, self._w
        c, i, j = self.component, self._i, self._j
        H = np.zeros((len(self.faces), 9, 3, 9, 3))
        ci = np.einsum("eq,qa,qb->eab", jeta * w, N, Nxi) - np.einsum(
            "eq,qa,qb->eab", jxi * w, N, Neta
        )
        cj = np.einsum("eq,qa,qb->eab", ixi * w, N, Neta) - np.einsum(
            "eq,qa,qb->eab", ieta * w, N, Nxi
        )
        ij = np.einsum("eq,qa,qb->eab", xc * w, Nxi, Neta) - np.einsum(
            "eq,qa,qb->eab", xc * w, Neta, Nxi
        )
        H[:, :, c, :, i] = ci
        H[:, :, i, :, c] = np.swapaxes(ci, 1, 2)
        H[:, :, c, :, j] = cj
        H[:, :, j, :, c] = np.swapaxes(cj, 1, 2)
        H[:, :, i, :, j] = ij
        H[:, :, j, :, i] = np.swapaxes(ij, 1, 2)
        return H.reshape(-1, 27, 27)

    #: The name :class:`~confiner.fem._enclosed_volume.VolumeTerm` calls the local
    #: Hessian blocks by (the 2D volume's blocks are per edge).
    edge_hessians = face_hessians
