"""The 3D confiner mesh that a configuration describes (no 3D solve yet: contact next)."""

from __future__ import annotations

from confiner._errors import ConfigError
from confiner.config import Config
from confiner.mesh import (
    MESH_PRESETS_3D,
    MIN_CAP_HEIGHT_3D,
    TENSOR_PRESETS_3D,
    ConfinerMesh3D,
    build_confiner_mesh_3d,
)
from confiner.mesh._cortex_3d import CortexThicknessError


def config_mesh_3d(config: Config) -> ConfinerMesh3D:
    """The 3D mesh of ``config``: ``mesh.preset`` and ``mesh.refinement`` (3D
    resolutions of the same names), ``mesh.gel_layout`` (``"transition"``: nested
    levels with hanging nodes; ``"tensor"``: the graded tensor grid and its presets,
    :data:`~confiner.mesh.TENSOR_PRESETS_3D`), ``geometry.symmetry``, ``geometry.gel_height``
    and ``geometry.gel_radius`` (the gel box's half-width), all in D0.

    Raises
    ------
    ConfigError
        For a setting the 3D mesh does not build (a cap too flat for it, the seed
        preset, a cortex thicker than the cell's room), naming it and what to use.

    Examples
    --------
    >>> from confiner import Config
    >>> mesh = config_mesh_3d(Config().with_updates({"mesh.preset": "coarse"}))
    >>> mesh.symmetry, mesh.points.shape[1]
    ('quarter', 3)
    """
    geometry = config.geometry
    if geometry.cell_height < MIN_CAP_HEIGHT_3D:
        raise ConfigError(
            f"geometry.cell_height = {geometry.cell_height!r}: the 3D mesh is made for caps "
            f"of h0 / D0 >= {MIN_CAP_HEIGHT_3D:g} (its elements near the axis degrade below "
            "it); use an axisymmetric model for a flatter cell"
        )
    cortex = config.cell.model == "cortex_shell"
    if config.mesh.preset not in MESH_PRESETS_3D:
        raise ConfigError(
            f"mesh.preset = {config.mesh.preset!r} has no 3D resolution; use one of "
            f"{', '.join(map(repr, MESH_PRESETS_3D))} (and mesh.refinement)"
        )
    presets = TENSOR_PRESETS_3D if config.mesh.gel_layout == "tensor" else MESH_PRESETS_3D
    spec = presets[config.mesh.preset]
    if config.mesh.refinement != 1.0:
        spec = spec.refined(config.mesh.refinement)
    try:
        return build_confiner_mesh_3d(
            spec,
            symmetry=geometry.symmetry,
            gel_height=geometry.gel_height,
            gel_half_width=(
                geometry.gel_radius
                if geometry.cell_spacing is None
                else 0.5 * geometry.cell_spacing
            ),
            cell_aspect=geometry.cell_aspect,
            neighbour_distance=geometry.neighbour_distance,
            cell_height=geometry.cell_height,
            cortex_thickness=config.cell.cortex_thickness if cortex else None,
            cell_shape=geometry.cell_shape,
        )
    except CortexThicknessError as error:
        raise ConfigError(
            f"cell.cortex_thickness = {config.cell.cortex_thickness!r}: {error} "
            "(a thinner cortex, or a rounder cell: geometry.cell_aspect)"
        ) from None
