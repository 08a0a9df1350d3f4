"""Global terms in the problem: the volume penalties a configuration asks for, and
their share of the gradient and tangent (see :class:`~confiner.model.Problem`)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from confiner.config import Config
from confiner.fem import ReducedAssembler
from confiner.fem._enclosed_volume import EnclosedVolume
from confiner.fem._enclosed_volume_3d import EnclosedVolume3D
from confiner.fem._global_term import GlobalTerm
from confiner.fem._kinematics import Kinematics
from confiner.fem._volume_penalty import VolumePenalty
from confiner.mesh import ConfinerMesh, ConfinerMesh3D
from confiner.mesh._hex_block import boundary_faces
from confiner.solver._low_rank import LowRankTangent

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]


def add_term_gradients(total: Array, terms: Sequence[GlobalTerm], u: Array) -> Array:
    """``total`` (a global gradient) plus every term's gradient at ``u``."""
    for term in terms:
        total = total + term.gradient(u)
    return total


def term_tangent(
    assembler: ReducedAssembler,
    reduce: Callable[[Array], Array],
    matrices: Sequence[Array],
    blocks: Sequence[tuple[IntArray, Array]],
    terms: Sequence[GlobalTerm],
    u: Array,
    convex: bool,
    reduce_matrix: Callable[[sp.csr_matrix], sp.csr_matrix] | None = None,
) -> LowRankTangent:
    """The reduced tangent with the terms: their local blocks assembled with the
    element matrices and contact ``blocks``, their low-rank factors (reduced to the
    unknowns by ``reduce``) kept apart; ``reduce_matrix`` maps the assembled matrix
    onto the unknowns where DOFs follow others (P^T K P: the 3D gel's hanging nodes)."""
    hessians = [t.hessian(u, convex=convex) for t in terms]
    sparse = assembler.matrix(matrices, blocks=[*blocks, *((h.dofs, h.blocks) for h in hessians)])
    if reduce_matrix is not None:
        sparse = reduce_matrix(sparse)
    factors = np.concatenate([reduce(h.factors) for h in hessians], axis=1)
    weights = np.concatenate([h.weights for h in hessians])
    return LowRankTangent(sparse, factors, weights)


def volume_penalty_terms(
    config: Config, mesh: ConfinerMesh, kinematics: Kinematics
) -> list[VolumePenalty]:
    """The volume penalties the configuration asks for (``cell.volume_penalty``,
    ``gel.volume_penalty`` > 0), in units where E_gel = 1.

    The cell's volume is enclosed by its free surface (the axis has r = 0, the
    glass base stays horizontal: :mod:`confiner.fem._enclosed_volume`); the gel's
    by its bottom and outer side (the axis, and the top, which the piston moves
    down as a whole and keeps horizontal, add nothing).
    """
    terms = []
    if config.cell.volume_penalty > 0.0:
        volume = EnclosedVolume(mesh.points, mesh.cell_surface_edges, kinematics)
        terms.append(
            VolumePenalty(volume, config.cell.volume_penalty, config.modulus_ratio, "cell")
        )
    if config.gel.volume_penalty > 0.0:
        edges = np.concatenate([mesh.gel_bottom_edges, _ordered_edges(mesh.gel_outer)])
        volume = EnclosedVolume(mesh.points, edges, kinematics)
        terms.append(VolumePenalty(volume, config.gel.volume_penalty, 1.0, "gel"))
    return terms


def volume_penalty_terms_3d(config: Config, mesh: ConfinerMesh3D) -> list[VolumePenalty]:
    """The 3D model's volume penalties (``cell.volume_penalty``, ``gel.volume_penalty``
    > 0), in units where E_gel = 1, on the volume of the quarter, half or whole model.

    Both volumes are the divergence theorem's z-field integral over quad9 faces
    (:mod:`confiner.fem._enclosed_volume_3d`): the cell's over its free surface (the
    glass base, where z = 0 and u_z is prescribed, and the symmetry planes, whose
    normals stay horizontal, add nothing); the gel's over its bottom, its top (moved
    by the piston as a whole, with prescribed displacements: it adds to V, not to
    the derivatives) and its outer sides.
    """
    terms = []
    if config.cell.volume_penalty > 0.0:
        volume = EnclosedVolume3D(mesh.points, mesh.faces["cell_surface"])
        terms.append(
            VolumePenalty(volume, config.cell.volume_penalty, config.modulus_ratio, "cell")
        )
    if config.gel.volume_penalty > 0.0:
        outer = np.zeros(len(mesh.points), dtype=bool)
        outer[mesh.boundaries["gel_outer"]] = True
        faces = np.concatenate(
            [
                mesh.faces["gel_bottom"],
                mesh.faces["gel_top"],
                boundary_faces(mesh.regions["gel"], outer),
            ]
        )
        terms.append(
            VolumePenalty(
                EnclosedVolume3D(mesh.points, faces), config.gel.volume_penalty, 1.0, "gel"
            )
        )
    return terms


def _ordered_edges(ordered: IntArray) -> IntArray:
    """3-node edges of an ordered boundary node list (corner, middle, corner, ...)."""
    start = 2 * np.arange((len(ordered) - 1) // 2)
    return np.column_stack([ordered[start], ordered[start + 1], ordered[start + 2]])
