"""Structured meshes of the cell and the gel: quad9 (2D) and hexahedron27 (3D)."""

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
from confiner.mesh._confiner_mesh3d import (
    GEL_LAYOUTS_3D,
    MESH_PRESETS_3D,
    MIN_CAP_HEIGHT_3D,
    SYMMETRIES,
    TENSOR_PRESETS_3D,
    ConfinerMesh3D,
    MeshSpec3D,
    build_confiner_mesh_3d,
)
from confiner.mesh._cortex import MIN_CORTEX_LAYERS, surface_circle, with_cortex

__all__ = [
    "BOUNDARIES",
    "CELL_RADIUS",
    "CELL_SHAPES",
    "GEL_LAYOUTS_3D",
    "MESH_PRESETS",
    "MESH_PRESETS_3D",
    "MIN_CAP_HEIGHT_3D",
    "MIN_CORTEX_LAYERS",
    "SYMMETRIES",
    "TENSOR_PRESETS_3D",
    "Block",
    "CellMesh",
    "CellShapeBuilder",
    "ConfinerMesh",
    "ConfinerMesh3D",
    "MeshSpec",
    "MeshSpec3D",
    "block_cells",
    "build_confiner_mesh",
    "build_confiner_mesh_3d",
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
