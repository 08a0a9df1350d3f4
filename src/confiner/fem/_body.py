"""A solid body: mesh region + kinematics + material, with vectorised element integrals."""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import NDArray

from confiner.fem._compiled import CompiledBody
from confiner.fem._kernels import compiled_body
from confiner.fem._kinematics import Kinematics
from confiner.fem._mixed import MIXED_STABILIZATION, ProjectedVolumetric, projection_matrices
from confiner.fem._psd import project_psd
from confiner.fem._quad9 import gauss_legendre_2d, sample_grid, shape_functions
from confiner.materials import CompilableLaw, Hyperelastic, SplitHyperelastic
from confiner.materials._tensor import det2, det3, inv2

Array = NDArray[np.float64]

#: Environment switch: project whole element matrices (see ``element_stiffness``).
ELEMENT_PSD_SWITCH = "CONFINER_ELEMENT_PSD"


class SolidBody:
    """Hyperelastic body discretised by quad9 elements.

    Parameters
    ----------
    points : ndarray, shape (n_points, 2)
        Reference coordinates of all nodes of the problem (global numbering).
    cells : ndarray, shape (n_cells, 9)
        Quad9 connectivity of this body in global node numbers, counter-clockwise.
    material : Hyperelastic
        Material law.
    kinematics : Kinematics
        Axisymmetric or plane strain.
    quadrature_order : int
        Gauss points per direction (3 integrates the quad9 mass matrix exactly).
    name : str
        Label used in messages.
    formulation : {"displacement", "mixed"}
        ``"displacement"``: the whole energy at every Gauss point (fully
        integrated quad9). ``"mixed"``: the material's volumetric part U(J) on
        the element-wise linear projection of J (Q9/P1-disc, no volumetric
        locking as nu -> 1/2; see :mod:`confiner.fem._mixed`). Needs a material
        with ``split_volumetric()``.
    mixed_stabilization : float
        Mixed formulation only: the bulk stiffness kept at every Gauss point, as a
        multiple of the shear modulus (default
        :data:`~confiner.fem._mixed.MIXED_STABILIZATION`, the lambda of nu = 0.49;
        0: the pure Q9/P1 element).
    """

    def __init__(
        self,
        points: Array,
        cells: NDArray[np.int64],
        material: Hyperelastic,
        kinematics: Kinematics,
        quadrature_order: int = 3,
        name: str = "body",
        formulation: str = "displacement",
        mixed_stabilization: float = MIXED_STABILIZATION,
    ) -> None:
        if formulation not in ("displacement", "mixed"):
            raise ValueError(f"formulation must be 'displacement' or 'mixed', got {formulation!r}")
        if mixed_stabilization < 0.0:
            raise ValueError(f"mixed_stabilization must be >= 0, got {mixed_stabilization}")
        self.name = name
        self.formulation = formulation
        self.mixed_stabilization = float(mixed_stabilization)
        self.cells = np.asarray(cells, dtype=np.int64)
        self.kinematics = kinematics
        self.reference = np.asarray(points, dtype=float)[self.cells]  # (E, 9, 2)
        qp, qw = gauss_legendre_2d(quadrature_order)
        N, dN = shape_functions(qp)
        jac = np.einsum("eaI,qaj->eqIj", self.reference, dN)
        inv_jac, det = inv2(jac)
        if np.any(det <= 0.0):
            bad = int(np.argmin(det.min(axis=1)))
            raise ValueError(
                f"{name}: element {bad} has a non-positive reference Jacobian; "
                "the mesh is tangled or not counter-clockwise"
            )
        dNdX = np.einsum("qaj,eqjI->eqaI", dN, inv_jac)
        radius = np.einsum("qa,ea->eq", N, self.reference[:, :, 0])
        self.dV = det * qw[None, :] * kinematics.volume_factor(radius)
        self.B = kinematics.operator(N, dNdX, radius)  # (E, Q, C, 18)
        self._B_flat = self.B.reshape(len(self.cells), -1, self.B.shape[-1])
        self._Bt_flat = np.ascontiguousarray(np.swapaxes(self._B_flat, 1, 2))
        self.dofs = (2 * self.cells[:, :, None] + np.arange(2)).reshape(len(self.cells), -1)
        comps = kinematics.components
        self._ci = comps[:, 0]
        self._cj = comps[:, 1]
        self._delta = (self._ci == self._cj).astype(float)
        samples = sample_grid(5)
        _, self._dN_samples = shape_functions(samples)
        self._N_samples, _ = shape_functions(samples)
        R_s = self.reference[:, :, 0] @ self._N_samples.T
        self._on_axis_samples = np.abs(R_s) < 1e-12
        self._R_samples = np.where(self._on_axis_samples, 1.0, R_s)
        ref_jac = np.einsum("eaI,qaj->eqIj", self.reference, self._dN_samples)
        self._ref_det_samples = det2(ref_jac)
        # On the axis the hoop stretch r/R is 0/0; its limit is dr/dR = F_rR, taken from
        # the sample's in-plane gradient with dxi_j/dR, the first column of the inverse
        # reference Jacobian.
        ref_jac_safe = np.where(np.abs(self._ref_det_samples)[..., None, None] > 0, ref_jac,
                                np.eye(2))  # fmt: skip
        self._dxi_dR_samples = np.ascontiguousarray(np.linalg.inv(ref_jac_safe)[..., :, 0])
        self._qp = qp
        self._dNdX = dNdX
        # N_a / R at the Gauss points (the hoop row of B; unused in plane strain).
        self._hoop = np.ascontiguousarray(self.B[:, :, -1, 0::2]) if len(comps) == 5 else None
        # The last (u, F): energy, forces and tangent are evaluated at the same u.
        self._F_cache: tuple[Array, Array] | None = None
        self.material = material  # sets the per-Gauss-point law and the volumetric part

    @property
    def material(self) -> Hyperelastic:
        """The material law (assigning a new one re-derives the mixed split)."""
        return self._material

    @material.setter
    def material(self, material: Hyperelastic) -> None:
        self._material = material
        self._law: Hyperelastic = material  # the part evaluated at every Gauss point
        self._volumetric: ProjectedVolumetric | None = None
        if self.formulation == "mixed":
            if not isinstance(material, SplitHyperelastic):
                raise TypeError(
                    f"{self.name}: formulation 'mixed' needs a material with split_volumetric()"
                )
            self._law, volumetric = material.split_volumetric(self.mixed_stabilization)
            qp = self._qp
            P = projection_matrices(qp, self.dV)
            comps = self.kinematics.components
            self._volumetric = ProjectedVolumetric(volumetric, self.B, comps, P, self.dV)
            from confiner.fem._quad9 import NODE_XI

            def linear(xi: Array) -> Array:
                return np.column_stack([np.ones(len(xi)), xi[:, 0], xi[:, 1]])

            # A linear field's node values from its Gauss-point values (exact for P1).
            self._linear_qp_to_nodes = linear(NODE_XI) @ np.linalg.pinv(linear(qp))
        self._compiled = self._compile(self._law)

    def _compile(self, law: Hyperelastic) -> CompiledBody | None:
        """Compiled kernels for the Gauss-point law, where it names some through its
        ``compiled_law()`` hook (:class:`~confiner.materials.CompilableLaw`)."""
        spec = law.compiled_law() if isinstance(law, CompilableLaw) else None
        if spec is None:
            return None
        samples = (
            self.reference,
            np.ascontiguousarray(self._dN_samples),
            np.ascontiguousarray(self._N_samples),
            self._ref_det_samples,
            self._R_samples,
            self._on_axis_samples,
            self._dxi_dR_samples,
        )
        axisymmetric = self._hoop is not None
        hoop = self._hoop if self._hoop is not None else np.zeros(self._dNdX.shape[:3])
        return compiled_body(spec, self.dofs, self._dNdX, hoop, self.dV, axisymmetric, samples)

    @property
    def compiled(self) -> bool:
        """Whether energy, forces, tangents and the J check run in compiled kernels."""
        return self._compiled is not None

    @property
    def n_cells(self) -> int:
        """Number of elements."""
        return len(self.cells)

    def deformation_gradient(self, u: Array) -> Array:
        """Deformation gradient at the quadrature points, shape (E, Q, 3, 3), read-only.

        Parameters
        ----------
        u : ndarray, shape (n_points * 2,)
            Global displacement vector (node-major).
        """
        cached = self._F_cache
        if cached is not None and np.array_equal(cached[0], u):
            return cached[1]
        n_elem, n_qp, n_comp, _ = self.B.shape
        ue = u[self.dofs]
        Fc = np.matmul(self._B_flat, ue[:, :, None]).reshape(n_elem, n_qp, n_comp) + self._delta
        F = np.zeros((n_elem, n_qp, 3, 3))
        F[:, :, 2, 2] = 1.0
        F[:, :, self._ci, self._cj] = Fc
        F.flags.writeable = False  # shared through the cache
        self._F_cache = (u.copy(), F)
        return F

    def energy(self, u: Array) -> float:
        """Total strain energy of the body."""
        if self._compiled is not None:
            total = self._compiled.energy(u)
            if self._volumetric is not None and np.isfinite(total):
                total += self._volumetric.energy(self.deformation_gradient(u))
            return total
        F = self.deformation_gradient(u)
        total = float(np.sum(self._law.energy(F) * self.dV))
        if self._volumetric is not None:
            total += self._volumetric.energy(F)
        return total

    def element_forces(self, u: Array) -> Array:
        """Element internal-force vectors, shape (E, 18)."""
        if self._compiled is not None:
            forces = self._compiled.element_forces(u)
            if self._volumetric is not None:
                forces += self._volumetric.element_forces(self.deformation_gradient(u))
            return forces
        F = self.deformation_gradient(u)
        P = self._law.stress(F)[:, :, self._ci, self._cj] * self.dV[:, :, None]
        forces = np.matmul(self._Bt_flat, P.reshape(len(P), -1, 1))[:, :, 0]
        if self._volumetric is not None:
            forces += self._volumetric.element_forces(F)
        return forces

    def element_stiffness(self, u: Array, convex: bool = False) -> Array:
        """Element tangent matrices, shape (E, 18, 18).

        Parameters
        ----------
        u : ndarray, shape (n_points * 2,)
            Global displacement vector.
        convex : bool
            Return a positive semi-definite tangent instead (for projected
            Newton): in the displacement formulation, the material tangent
            d2 psi / dF dF projected onto the PSD cone at every Gauss point
            (nearest PSD matrix, negative eigenvalues set to zero), so that
            K_e = sum_q w_q B_q^T A_q+ B_q is PSD. In the mixed formulation the
            element matrix itself is projected (its volumetric part couples the
            Gauss points), as it is everywhere with ``CONFINER_ELEMENT_PSD=1`` (the
            benchmark's baseline: confiner <= 0.2 projected every element matrix,
            one 18x18 eigen-decomposition per indefinite element).
        """
        if convex and (self._volumetric is not None or os.environ.get(ELEMENT_PSD_SWITCH) == "1"):
            return project_psd(self.element_stiffness(u))
        if self._compiled is not None:
            K = self._compiled.element_stiffness(u, convex=convex)
            if self._volumetric is not None:
                K += self._volumetric.element_stiffness(self.deformation_gradient(u))
            return K
        F = self.deformation_gradient(u)
        ci, cj = self._ci, self._cj
        if hasattr(self._law, "tangent_components"):
            Ac = self._law.tangent_components(F, ci, cj)
        else:
            A = self._law.tangent(F)
            Ac = A[:, :, ci[:, None], cj[:, None], ci[None, :], cj[None, :]]
        if convex:
            w, V = np.linalg.eigh(0.5 * (Ac + np.swapaxes(Ac, -1, -2)))
            Ac = (V * np.maximum(w, 0.0)[..., None, :]) @ np.swapaxes(V, -1, -2)
        Ac = Ac * self.dV[:, :, None, None]
        # K_e = sum_q B_q^T A_q B_q: (A B) per Gauss point, then one product over
        # (q, component) with the stored B^T (no transposed copy of a big array).
        n_elem = len(self.cells)
        AB = np.matmul(Ac, self.B).reshape(n_elem, -1, self.B.shape[-1])  # (E, Q*C, 18)
        K = np.matmul(self._Bt_flat, AB)
        if self._volumetric is not None:
            K += self._volumetric.element_stiffness(F)
        return K

    def jacobian_at_samples(self, u: Array) -> Array:
        """Volume ratio J at a 5x5 grid of points per element (nodes included).

        Returns
        -------
        ndarray, shape (E, 25)
            det(dx/dxi)/det(dX/dxi) times the out-of-plane stretch (axisymmetric:
            r/R, on the axis its limit dr/dR). A valid mesh has every value positive.
        """
        current = self.reference + u[self.dofs].reshape(self.reference.shape)
        jac = np.tensordot(current, self._dN_samples, axes=([1], [1]))  # (E, I, q, j)
        det = jac[:, 0, :, 0] * jac[:, 1, :, 1] - jac[:, 0, :, 1] * jac[:, 1, :, 0]
        ratio = det / self._ref_det_samples
        if self.kinematics.name == "axisymmetric":
            r_s = current[:, :, 0] @ self._N_samples.T
            dr_dR = np.einsum("eqj,eqj->eq", jac[:, 0], self._dxi_dR_samples)
            ratio = ratio * np.where(self._on_axis_samples, dr_dR, r_s / self._R_samples)
        return ratio

    def jacobian_at_gauss_points(self, u: Array) -> Array:
        """Volume ratio J = det F at the quadrature points, shape (E, Q).

        The 5x5 sample grid of :meth:`jacobian_at_samples` does not contain the
        Gauss points, where the energy is integrated; a state can be positive on
        every sample and still have J <= 0 at one of them.
        """
        return det3(self.deformation_gradient(u))

    def min_jacobian(self, u: Array) -> float:
        """Smallest volume ratio over the sample grid (nodes included) and the Gauss points."""
        if self._compiled is not None:
            return self._compiled.min_jacobian(u)
        return float(min(self.jacobian_at_samples(u).min(), self.jacobian_at_gauss_points(u).min()))

    def volume(self, u: Array) -> float:
        """Current volume (integral of J over the reference volume, Gauss rule)."""
        F = self.deformation_gradient(u)
        return float(np.sum(det3(F) * self.dV))

    def reference_volume(self) -> float:
        """Reference volume."""
        return float(np.sum(self.dV))

    def cauchy_stress_at_nodes(self, u: Array, n_points: int) -> Array:
        """Nodal Cauchy stress (3x3), averaged over the elements sharing a node."""
        from confiner.fem._quad9 import NODE_XI

        N, dN = shape_functions(NODE_XI)
        jac = np.einsum("eaI,qaj->eqIj", self.reference, dN)
        dNdX = np.einsum("qaj,eqjI->eqaI", dN, inv2(jac)[0])
        radius = np.einsum("qa,ea->eq", N, self.reference[:, :, 0])
        on_axis = radius < 1e-12
        B = self.kinematics.operator(N, dNdX, np.where(on_axis, 1.0, radius))
        ue = u[self.dofs]
        Fc = np.einsum("eqcd,ed->eqc", B, ue) + self._delta
        F = np.broadcast_to(np.eye(3), (*Fc.shape[:2], 3, 3)).copy()
        F[:, :, self._ci, self._cj] = Fc
        if len(self._ci) == 5:
            # On the axis u_r/r -> du_r/dr (L'Hospital).
            F[:, :, 2, 2] = np.where(on_axis, F[:, :, 0, 0], F[:, :, 2, 2])
        law = self._law
        sigma = law.cauchy_stress(F) if hasattr(law, "cauchy_stress") else None
        if sigma is None:
            P = law.stress(F)
            sigma = np.einsum("...iJ,...kJ->...ik", P, F) / det3(F)[..., None, None]
        if self._volumetric is not None:
            # Volumetric Cauchy stress U'(J_bar) I, J_bar evaluated at the nodes from its
            # element-wise linear field.
            Jbar_q = self._volumetric.projected(self.deformation_gradient(u))
            Jbar_nodes = Jbar_q @ self._linear_qp_to_nodes.T
            _, dU, _ = self._volumetric.volumetric.values(Jbar_nodes)
            sigma = sigma + dU[..., None, None] * np.eye(3)
        out = np.zeros((n_points, 3, 3))
        count = np.zeros(n_points)
        np.add.at(out, self.cells.ravel(), sigma.reshape(-1, 3, 3))
        np.add.at(count, self.cells.ravel(), 1.0)
        used = count > 0
        out[used] /= count[used, None, None]
        return out
