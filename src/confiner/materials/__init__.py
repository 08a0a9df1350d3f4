"""Material laws (hyperelastic, dimensionless)."""

from confiner.materials._abaqus_neo_hooke import IsochoricNeoHooke
from confiner.materials._base import Hyperelastic, SplitHyperelastic, Volumetric
from confiner.materials._neo_hooke import LogVolumetric, NeoHooke, lame_parameters

__all__ = [
    "Hyperelastic",
    "IsochoricNeoHooke",
    "LogVolumetric",
    "NeoHooke",
    "SplitHyperelastic",
    "Volumetric",
    "lame_parameters",
]
