"""Finite-element core: quad9 element, kinematics, solid bodies and sparse assembly."""

from confiner.fem._assembly import ReducedAssembler
from confiner.fem._body import SolidBody
from confiner.fem._kinematics import Axisymmetric, Kinematics, PlaneStrain, kinematics_from_name

__all__ = [
    "Axisymmetric",
    "Kinematics",
    "PlaneStrain",
    "ReducedAssembler",
    "SolidBody",
    "kinematics_from_name",
]
