"""Structured quad9 meshes of the cell and the gel."""

from confiner.mesh._block import Block, block_cells, merge_blocks, transfinite_block
from confiner.mesh._cap import (  # registers "spherical_cap"
    cap_radius,
    cap_volume,
    cell_shape_for,
    contact_angle,
    spherical_cap,
)
from confiner.mesh._confiner_mesh import (
    BOUNDARIES,
    CELL_RADIUS,
    CELL_SHAPES,
    MESH_PRESETS,
    CellMesh,
    CellShapeBuilder,
    ConfinerMesh,
    MeshSpec,
    build_confiner_mesh,
    register_cell_shape,
)
from confiner.mesh._cortex import MIN_CORTEX_LAYERS, surface_circle, with_cortex

__all__ = [
    "BOUNDARIES",
    "CELL_RADIUS",
    "CELL_SHAPES",
    "MESH_PRESETS",
    "MIN_CORTEX_LAYERS",
    "Block",
    "CellMesh",
    "CellShapeBuilder",
    "ConfinerMesh",
    "MeshSpec",
    "block_cells",
    "build_confiner_mesh",
    "cap_radius",
    "cap_volume",
    "cell_shape_for",
    "contact_angle",
    "merge_blocks",
    "register_cell_shape",
    "spherical_cap",
    "surface_circle",
    "transfinite_block",
    "with_cortex",
]
