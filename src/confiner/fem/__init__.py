"""Finite-element core: elements, regions, DOF maps, kinematics, solid bodies, assembly."""

from confiner.fem._assembly import ReducedAssembler
from confiner.fem._body import SolidBody
from confiner.fem._cavity_pressure import CavityPressure
from confiner.fem._dofs import DofMap
from confiner.fem._element import ELEMENTS, QUAD9, Element, Quad9
from confiner.fem._kinematics import (
    KINEMATICS,
    Axisymmetric,
    Kinematics,
    PlaneStrain,
    kinematics_from_name,
)
from confiner.fem._region import Region
from confiner.fem._surface_tension import SurfaceTension

__all__ = [
    "ELEMENTS",
    "KINEMATICS",
    "QUAD9",
    "Axisymmetric",
    "CavityPressure",
    "DofMap",
    "Element",
    "Kinematics",
    "PlaneStrain",
    "Quad9",
    "ReducedAssembler",
    "Region",
    "SolidBody",
    "SurfaceTension",
    "kinematics_from_name",
]
