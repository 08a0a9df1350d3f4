"""Frictionless contact: master curves, weighted-gap (mortar) pairs and the rigid glass."""

from confiner.contact._curve import CurveGap, MasterCurve, master_curve, point_curve_gap
from confiner.contact._mortar import MortarContact, MortarSurface, mortar_surface
from confiner.contact._pairs import ContactContribution, ContactSet, PlaneContact
from confiner.contact._surface import SurfacePoints, surface_nodes

__all__ = [
    "ContactContribution",
    "ContactSet",
    "CurveGap",
    "MasterCurve",
    "MortarContact",
    "MortarSurface",
    "PlaneContact",
    "SurfacePoints",
    "master_curve",
    "mortar_surface",
    "point_curve_gap",
    "surface_nodes",
]
