"""Material laws (hyperelastic, dimensionless)."""

from confiner.materials._base import Hyperelastic
from confiner.materials._neo_hooke import NeoHooke, lame_parameters

__all__ = ["Hyperelastic", "NeoHooke", "lame_parameters"]
