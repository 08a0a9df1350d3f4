"""Finite-element core: elements, regions, DOF maps, kinematics, solid bodies, assembly."""

from confiner.fem._assembly import ReducedAssembler
from confiner.fem._body import SolidBody
from confiner.fem._cavity_pressure import CavityPressure
from confiner.fem._dofs import DofMap
from confiner.fem._element import ELEMENTS, HEX27, QUAD9, Element, Hex27, Quad9
from confiner.fem._kinematics import (
    KINEMATICS,
    Axisymmetric,
    Kinematics,
    PlaneStrain,
    ThreeD,
    kinematics_from_name,
)
from confiner.fem._region import Region
from confiner.fem._surface_tension import SurfaceTension

__all__ = [
    "ELEMENTS",
    "HEX27",
    "KINEMATICS",
    "QUAD9",
    "Axisymmetric",
    "CavityPressure",
    "DofMap",
    "Element",
    "Hex27",
    "Kinematics",
    "PlaneStrain",
    "Quad9",
    "ReducedAssembler",
    "Region",
    "SolidBody",
    "SurfaceTension",
    "ThreeD",
    "kinematics_from_name",
]
