"""Frictionless contact: master curves, weighted-gap (mortar) pairs and the rigid glass."""

from confiner.contact._curve import (
    CurveGap,
    SmoothMasterCurve,
    point_curve_gap,
    smooth_master_curve,
)
from confiner.contact._mortar import MortarContact, MortarSurface, mortar_surface
from confiner.contact._pairs import ContactSet, PlaneContact
from confiner.contact._plane3d import PlaneContact3D, face_points
from confiner.contact._plane_edges import (
    SampledPlaneContact,
    SampledSurface,
    bernstein_samples,
    edge_samples,
)
from confiner.contact._plane_faces import face_bernstein_samples
from confiner.contact._surface import SurfacePoints, surface_nodes
from confiner.contact._terms import ContactContribution

__all__ = [
    "ContactContribution",
    "ContactSet",
    "CurveGap",
    "MortarContact",
    "MortarSurface",
    "PlaneContact",
    "PlaneContact3D",
    "SampledPlaneContact",
    "SampledSurface",
    "SmoothMasterCurve",
    "SurfacePoints",
    "bernstein_samples",
    "edge_samples",
    "face_bernstein_samples",
    "face_points",
    "mortar_surface",
    "point_curve_gap",
    "smooth_master_curve",
    "surface_nodes",
]
