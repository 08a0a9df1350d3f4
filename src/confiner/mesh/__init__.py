"""Structured quad9 meshes of the cell and the gel."""

from confiner.mesh._block import Block, block_cells, merge_blocks, transfinite_block
from confiner.mesh._confiner_mesh import (
    CELL_RADIUS,
    CELL_SHAPES,
    MESH_PRESETS,
    ConfinerMesh,
    MeshSpec,
    build_confiner_mesh,
)

__all__ = [
    "CELL_RADIUS",
    "CELL_SHAPES",
    "MESH_PRESETS",
    "Block",
    "ConfinerMesh",
    "MeshSpec",
    "block_cells",
    "build_confiner_mesh",
    "merge_blocks",
    "transfinite_block",
]
