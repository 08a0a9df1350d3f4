"""Configuration schema, validation and TOML input."""

from confiner.config._io import load_config, parse_assignments, parse_value
from confiner.config._schema import (
    MATERIALS,
    CellConfig,
    Config,
    ContactConfig,
    GelConfig,
    GeometryConfig,
    LoadConfig,
    MeshConfig,
    ModelConfig,
    SolverConfig,
)

__all__ = [
    "MATERIALS",
    "CellConfig",
    "Config",
    "ContactConfig",
    "GelConfig",
    "GeometryConfig",
    "LoadConfig",
    "MeshConfig",
    "ModelConfig",
    "SolverConfig",
    "load_config",
    "parse_assignments",
    "parse_value",
]
