"""A solid body: a region + kinematics + material, with vectorised element integrals."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from confiner.fem._compiled import CompiledBody
from confiner.fem._dofs import DofMap
from confiner.fem._kernels import compiled_body
from confiner.fem._kinematics import Kinematics
from confiner.fem._mixed import (
    MIXED_STABILIZATION,
    ProjectedVolumetric,
    ProjectedVolumetric3D,
    projection_matrices,
)
from confiner.fem._psd import project_psd
from confiner.fem._region import Region
from confiner.fem._solid3d import Gradient3D, nodal_gradients, volume_ratio_at
from confiner.materials import CompilableLaw, Hyperelastic, SplitHyperelastic, StatefulLaw
from confiner.materials._tensor import det3, inv2

Array = NDArray[np.float64]

#: How a convexified tangent is made (see ``SolidBody.element_stiffness``).
TANGENT_PROJECTIONS = ("pointwise", "element")


class SolidBody:
    """Hyperelastic (or history-dependent) body on a region of quad9 or hex27 elements.

    Parameters
    ----------
    region : Region
        Cells, element type and quadrature, with the reference geometry.
    kinematics : Kinematics
        Axisymmetric or plane strain on quad9, or :class:`~confiner.fem.ThreeD` on
        hex27 (numpy routines on dN/dX, :mod:`confiner.fem._solid3d`; displacement
        formulation only).
    material : Hyperelastic
        Material law; a :class:`~confiner.materials.StatefulLaw` keeps a state per
        Gauss point, committed between load steps (:meth:`begin_step`).
    name : str, optional
        Label used in messages (default: the region's name).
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
    tangent_projection : {"pointwise", "element"}
        How the convexified tangent of projected Newton is made: the material
        tangent projected at every Gauss point (default), or every element
        matrix projected whole (confiner <= 0.2; one 18x18 eigen-decomposition per
        indefinite element; the mixed formulation always projects elements).
    """

    def __init__(
        self,
        region: Region,
        kinematics: Kinematics,
        material: Hyperelastic,
        *,
        name: str | None = None,
        formulation: str = "displacement",
        mixed_stabilization: float = MIXED_STABILIZATION,
        tangent_projection: str = "pointwise",
    ) -> None:
        if formulation not in ("displacement", "mixed"):
            raise ValueError(f"formulation must be 'displacement' or 'mixed', got {formulation!r}")
        if mixed_stabilization < 0.0:
            raise ValueError(f"mixed_stabilization must be >= 0, got {mixed_stabilization}")
        if tangent_projection not in TANGENT_PROJECTIONS:
            raise ValueError(
                f"tangent_projection must be one of {TANGENT_PROJECTIONS}, "
                f"got {tangent_projection!r}"
            )
        if region.dim != kinematics.dim:
            raise ValueError(
                f"{region.name}: a {region.dim}D region cannot take {kinematics.name} kinematics"
            )
        self.region = region
        self.name = region.name if name is None else name
        self.formulation = formulation
        self.mixed_stabilization = float(mixed_stabilization)
        self.tangent_projection = tangent_projection
        self.cells = region.cells
        self.kinematics = kinematics
        self.reference = region.reference  # (E, n, dim)
        qw, N, dNdX = region.weights, region.N, region.dNdX
        radius = np.einsum("qa,ea->eq", N, self.reference[:, :, 0])
        self.dV = region.det * qw[None, :] * kinematics.volume_factor(radius)
        # 3D: F, forces and tangents from dN/dX (no dense B, see fem/_solid3d.py).
        self._grad3d = Gradient3D(dNdX) if kinematics.dim == 3 else None
        if self._grad3d is None:
            self.B = kinematics.operator(N, dNdX, radius)  # (E, Q, C, n dim)
            self._B_flat = self.B.reshape(len(self.cells), -1, self.B.shape[-1])
            self._Bt_flat = np.ascontiguousarray(np.swapaxes(self._B_flat, 1, 2))
        self.dofs = DofMap(0, kinematics.dim).element_dofs(self.cells)
        comps = kinematics.components
        self._ci = comps[:, 0]
        self._cj = comps[:, 1]
        self._delta = (self._ci == self._cj).astype(float)
        self._N_samples = region.sample_N
        self._dN_samples = region.sample_dN
        R_s = self.reference[:, :, 0] @ self._N_samples.T
        self._on_axis_samples = np.abs(R_s) < 1e-12
        self._R_samples = np.where(self._on_axis_samples, 1.0, R_s)
        self._ref_det_samples = region.sample_det
        # On the axis the hoop stretch r/R is 0/0; its limit is dr/dR = F_rR, taken from
        # the sample's in-plane gradient with dxi_j/dR, the first column of the inverse
        # reference Jacobian.
        self._dxi_dR_samples = np.ascontiguousarray(region.sample_inverse_jacobian[..., :, 0])
        self._qp = region.points
        self._dNdX = dNdX
        # N_a / R at the Gauss points (the hoop row of B; unused in plane strain).
        self._hoop = np.ascontiguousarray(self.B[:, :, -1, 0::2]) if kinematics.hoop else None
        # The last (u, F): energy, forces and tangent are evaluated at the same u.
        self._F_cache: tuple[Array, Array] | None = None
        # History: the committed state per Gauss point and the running step's duration.
        self._state: Array | None = None
        self._dt: float | None = None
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
        if isinstance(material, StatefulLaw):
            if self.formulation == "mixed":
                raise TypeError(
                    f"{self.name}: formulation 'mixed' does not take a history-dependent law"
                )
            self._state = material.initial_state(self.dV.shape)
            self._dt = None
            self._law = self._incremental_law()
            self._compiled = None
            return
        self._state = None
        if self.formulation == "mixed":
            if not isinstance(material, SplitHyperelastic):
                raise TypeError(
                    f"{self.name}: formulation 'mixed' needs a material with split_volumetric()"
                )
            self._law, volumetric = material.split_volumetric(self.mixed_stabilization)
            qp = self._qp
            P = projection_matrices(qp, self.dV)
            if self._grad3d is not None:
                self._volumetric = ProjectedVolumetric3D(volumetric, self._dNdX, P, self.dV)
            else:
                comps = self.kinematics.components
                self._volumetric = ProjectedVolumetric(volumetric, self.B, comps, P, self.dV)
            element = self.region.element
            linear = element.linear_basis  # type: ignore[attr-defined]
            # A linear field's node values from its Gauss-point values (exact for P1).
            nodes_xi = element.node_coordinates
            self._linear_qp_to_nodes = linear(nodes_xi) @ np.linalg.pinv(linear(qp))
        self._compiled = self._compile(self._law)

    # -- history ---------------------------------------------------------------------

    @property
    def stateful(self) -> bool:
        """Whether the material keeps a history (a state per Gauss point)."""
        return self._state is not None

    def _incremental_law(self) -> Hyperelastic:
        law = self._material
        assert isinstance(law, StatefulLaw) and self._state is not None
        # Before the first step there is no duration: the elastic response of the
        # committed state (an infinitely slow step) stands in, never used by a solve.
        return law.incremental(self._state, np.inf if self._dt is None else self._dt)

    def begin_step(self, u_start: Array, dt: float) -> None:
        """Start a load step of duration ``dt`` from the accepted state ``u_start``.

        Commits the state reached by the step that ended at ``u_start`` (if one was
        solved) and freezes it in the incremental potential of the new step. A
        stateless body ignores this.
        """
        if self._state is None:
            return
        law = self._material
        assert isinstance(law, StatefulLaw)
        if self._dt is not None:
            self._state = law.updated_state(
                self.deformation_gradient(u_start), self._state, self._dt
            )
        self._dt = float(dt)
        self._law = self._incremental_law()
        self._F_cache = None

    def save_state(self) -> Any:
        """The body's history (committed state and running step), for :meth:`restore_state`."""
        if self._state is None:
            return None
        return (self._state.copy(), self._dt)

    def restore_state(self, saved: Any) -> None:
        """Go back to a history saved by :meth:`save_state`."""
        if self._state is None or saved is None:
            return
        state, dt = saved
        self._state, self._dt = state.copy(), dt
        self._law = self._incremental_law()

    @property
    def state(self) -> Array | None:
        """The committed state per Gauss point (None for a stateless law), read-only copy."""
        return None if self._state is None else self._state.copy()

    def _compile(self, law: Hyperelastic) -> CompiledBody | None:
        """Compiled kernels for the Gauss-point law, where it names some through its
        ``compiled_law()`` hook (:class:`~confiner.materials.CompilableLaw`)."""
        spec = law.compiled_law() if isinstance(law, CompilableLaw) else None
        if spec is None or self._grad3d is not None:  # the kernels are quad9's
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
        u : ndarray, shape (n_dofs,)
            Global displacement vector (node-major).
        """
        cached = self._F_cache
        if cached is not None and np.array_equal(cached[0], u):
            return cached[1]
        ue = u[self.dofs]
        if self._grad3d is not None:
            F = self._grad3d.deformation_gradient(ue)
        else:
            n_elem, n_qp, n_comp, _ = self.B.shape
            Fc = np.matmul(self._B_flat, ue[:, :, None]).reshape(n_elem, n_qp, n_comp)
            F = np.zeros((n_elem, n_qp, 3, 3))
            F[:, :, 2, 2] = 1.0
            F[:, :, self._ci, self._cj] = Fc + self._delta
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
        if self._grad3d is not None:
            forces = self._grad3d.forces(self._law.stress(F) * self.dV[:, :, None, None])
            if self._volumetric is not None:
                forces += self._volumetric.element_forces(F)
            return forces
        P = self._law.stress(F)[:, :, self._ci, self._cj] * self.dV[:, :, None]
        forces = np.matmul(self._Bt_flat, P.reshape(len(P), -1, 1))[:, :, 0]
        if self._volumetric is not None:
            forces += self._volumetric.element_forces(F)
        return forces

    def element_stiffness(self, u: Array, convex: bool = False) -> Array:
        """Element tangent matrices, shape (E, 18, 18).

        Parameters
        ----------
        u : ndarray, shape (n_dofs,)
            Global displacement vector.
        convex : bool
            Return a positive semi-definite tangent instead (for projected
            Newton): in the displacement formulation, the material tangent
            d2 psi / dF dF projected onto the PSD cone at every Gauss point
            (nearest PSD matrix, negative eigenvalues set to zero), so that
            K_e = sum_q w_q B_q^T A_q+ B_q is PSD. In the mixed formulation the
            element matrix itself is projected (its volumetric part couples the
            Gauss points), as it is everywhere with ``tangent_projection="element"``.
        """
        if convex and (self._volumetric is not None or self.tangent_projection == "element"):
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
            # Only the Gauss points whose tangent is indefinite are decomposed (the
            # LDL^T screen of project_psd): a 3D solve's convexified tangent spent
            # 1.8 s in 49k batched 9 x 9 eigh calls, most of them on PSD tangents.
            Ac = project_psd(Ac.reshape(-1, *Ac.shape[-2:])).reshape(Ac.shape)
        Ac = Ac * self.dV[:, :, None, None]
        if self._grad3d is not None:
            K3 = self._grad3d.stiffness(Ac)
            if self._volumetric is not None:
                K3 += self._volumetric.element_stiffness(F)
            return K3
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
        if self._grad3d is not None:
            return volume_ratio_at(current, self._dN_samples, self._ref_det_samples)
        jac = np.tensordot(current, self._dN_samples, axes=([1], [1]))  # (E, I, q, j)
        det = jac[:, 0, :, 0] * jac[:, 1, :, 1] - jac[:, 0, :, 1] * jac[:, 1, :, 0]
        ratio = det / self._ref_det_samples
        if self.kinematics.hoop:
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
        """Nodal Cauchy stress (3x3), averaged over the elements sharing a node.

        A history-dependent law is evaluated where its state lives, at the Gauss
        points (the step's incremental potential), and each element's mean is given
        to its nodes.
        """
        if self._state is not None:
            F = self.deformation_gradient(u)
            P = self._law.stress(F)
            sigma_q = np.einsum("...iJ,...kJ->...ik", P, F) / det3(F)[..., None, None]
            weights = self.dV / self.dV.sum(axis=1, keepdims=True)
            mean = np.einsum("eq,eqij->eij", weights, sigma_q)
            nodal = np.repeat(mean[:, None], self.cells.shape[1], axis=1)
            return self._average_at_nodes(nodal, n_points)
        if self._grad3d is not None:
            at_nodes = Gradient3D(nodal_gradients(self.region.element, self.reference))
            F = at_nodes.deformation_gradient(u[self.dofs])
            on_axis = np.zeros(F.shape[:2], dtype=bool)
        else:
            F, on_axis = self._nodal_deformation_gradient_2d(u)
        if self.kinematics.hoop:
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
        return self._average_at_nodes(sigma, n_points)

    def _nodal_deformation_gradient_2d(self, u: Array) -> tuple[Array, NDArray[np.bool_]]:
        """F at the element nodes (E, n, 3, 3) and which nodes lie on the axis."""
        N, dN = self.region.element.shape_functions(self.region.element.node_coordinates)
        jac = np.einsum("eaI,qaj->eqIj", self.reference, dN)
        dNdX = np.einsum("qaj,eqjI->eqaI", dN, inv2(jac)[0])
        radius = np.einsum("qa,ea->eq", N, self.reference[:, :, 0])
        on_axis = radius < 1e-12
        B = self.kinematics.operator(N, dNdX, np.where(on_axis, 1.0, radius))
        ue = u[self.dofs]
        Fc = np.einsum("eqcd,ed->eqc", B, ue) + self._delta
        F = np.broadcast_to(np.eye(3), (*Fc.shape[:2], 3, 3)).copy()
        F[:, :, self._ci, self._cj] = Fc
        return F, on_axis

    def _average_at_nodes(self, sigma: Array, n_points: int) -> Array:
        """Average per-element nodal values (E, n, 3, 3) over the elements of each node."""
        out = np.zeros((n_points, 3, 3))
        count = np.zeros(n_points)
        np.add.at(out, self.cells.ravel(), sigma.reshape(-1, 3, 3))
        np.add.at(count, self.cells.ravel(), 1.0)
        used = count > 0
        out[used] /= count[used, None, None]
        return out
