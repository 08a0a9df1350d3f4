"""Material laws (hyperelastic, dimensionless)."""

from confiner.materials._base import Hyperelastic, SplitHyperelastic, Volumetric
from confiner.materials._neo_hooke import LogVolumetric, NeoHooke, lame_parameters

__all__ = [
    "Hyperelastic",
    "LogVolumetric",
    "NeoHooke",
    "SplitHyperelastic",
    "Volumetric",
    "lame_parameters",
]
