"""Global terms in the problem: the volume penalties a configuration asks for, and
their share of the gradient and tangent (see :class:`~confiner.model.Problem`)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from confiner.config import Config
from confiner.fem import ReducedAssembler
from confiner.fem._enclosed_volume import EnclosedVolume
from confiner.fem._global_term import GlobalTerm
from confiner.fem._kinematics import Kinematics
from confiner.fem._volume_penalty import VolumePenalty
from confiner.mesh import ConfinerMesh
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
) -> LowRankTangent:
    """The reduced tangent with the terms: their local blocks assembled with the
    element matrices and contact ``blocks``, their low-rank factors (reduced to the
    unknowns by ``reduce``) kept apart."""
    hessians = [t.hessian(u, convex=convex) for t in terms]
    sparse = assembler.matrix(matrices, blocks=[*blocks, *((h.dofs, h.blocks) for h in hessians)])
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


def _ordered_edges(ordered: IntArray) -> IntArray:
    """3-node edges of an ordered boundary node list (corner, middle, corner, ...)."""
    start = 2 * np.arange((len(ordered) - 1) // 2)
    return np.column_stack([ordered[start], ordered[start + 1], ordered[start + 2]])
