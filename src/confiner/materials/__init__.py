"""Material laws (hyperelastic, dimensionless)."""

from confiner.materials._abaqus_neo_hooke import IsochoricNeoHooke
from confiner.materials._base import (
    CompilableLaw,
    CompiledLaw,
    Hyperelastic,
    SplitHyperelastic,
    StatefulLaw,
    Volumetric,
)
from confiner.materials._fluid import NewtonianFluid
from confiner.materials._mooney_rivlin import MooneyRivlin, mooney_rivlin_lambda
from confiner.materials._neo_hooke import LogVolumetric, NeoHooke, lame_parameters
from confiner.materials._ogden import Ogden, ogden_moduli
from confiner.materials._registry import LAWS, MaterialSettings, law_from_settings, register_law
from confiner.materials._viscoelastic import Viscoelastic, ViscoelasticStep

__all__ = [
    "LAWS",
    "CompilableLaw",
    "CompiledLaw",
    "Hyperelastic",
    "IsochoricNeoHooke",
    "LogVolumetric",
    "MaterialSettings",
    "MooneyRivlin",
    "NeoHooke",
    "NewtonianFluid",
    "Ogden",
    "SplitHyperelastic",
    "StatefulLaw",
    "Viscoelastic",
    "ViscoelasticStep",
    "Volumetric",
    "lame_parameters",
    "law_from_settings",
    "mooney_rivlin_lambda",
    "ogden_moduli",
    "register_law",
]
