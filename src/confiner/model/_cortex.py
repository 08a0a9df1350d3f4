"""The cortex-shell cell (``cell.model = "cortex_shell"``): its mesh parts, bodies,
global terms and interior pressure.

The cell is two bonded regions of one mesh (:func:`confiner.mesh.with_cortex`; in 3D
:func:`~confiner.mesh._cortex_3d.with_cortex_3d`):
``cortex``, a layer of ``cell.cortex_thickness`` on the free surface with the
modulus ``cell.cortex_modulus_ratio``, and ``interior``, a solid of
``cell.interior_modulus_ratio`` (default: the cell's ratio) or an incompressible
Newtonian liquid (:class:`confiner.materials.NewtonianFluid`). The cortical tension
``cell.cortex_tension`` is the surface energy T A(u) of the cell's free surface
(:class:`confiner.fem.SurfaceTension`; in 3D
:class:`~confiner.fem._surface_tension_3d.SurfaceTension3D`); the interior's volume
is held by the seed's volume penalty (eq. 32-33) on its closed boundary when it is
fluid or under tension. docs/cortex.md.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from functools import partial

import numpy as np
from numpy.typing import NDArray

from confiner.config import Config
from confiner.fem import Region, SolidBody
from confiner.fem._element import QUAD9, Element
from confiner.fem._enclosed_volume import EnclosedVolume, closed_boundary_edges
from confiner.fem._enclosed_volume_3d import EnclosedVolume3D, closed_boundary_faces
from confiner.fem._global_term import GlobalTerm
from confiner.fem._hex27 import FACE_NODES
from confiner.fem._kinematics import Kinematics
from confiner.fem._surface_tension import SurfaceTension
from confiner.fem._surface_tension_3d import SurfaceTension3D
from confiner.fem._volume_penalty import VolumePenalty
from confiner.materials import Hyperelastic, NewtonianFluid, law_from_settings
from confiner.materials._fluid import FLUID_BULK_FACTOR
from confiner.mesh import CellMesh, ConfinerMesh, ConfinerMesh3D, with_cortex

Array = NDArray[np.float64]
CellParts = Callable[[CellMesh], tuple[CellMesh, Mapping[str, NDArray[np.bool_]]]]

#: The interior's volume penalty p (of (p/2) K V0 (V/V0 - 1)^2, K = 10 max(1, the
#: cell's stiffest modulus)): the volume error is p_int / (p K) <= 1e-4 p_int / E_gel.
FLUID_VOLUME_PENALTY = 1e3


def is_cortex_shell(config: Config) -> bool:
    """Whether ``config`` asks for the cortex-shell cell."""
    return config.cell.model == "cortex_shell"


def cortex_parts(config: Config) -> CellParts | None:
    """The mesh builder's ``cell_parts`` for the cortex-shell cell, or None."""
    if not is_cortex_shell(config):
        return None
    return partial(with_cortex, thickness=config.cell.cortex_thickness)


def interior_modulus(config: Config) -> float:
    """E_interior / E_gel of a solid interior: ``cell.interior_modulus_ratio``, or the cell's."""
    ratio = config.cell.interior_modulus_ratio
    return config.modulus_ratio if ratio is None else ratio


def cell_summary(config: Config) -> str:
    """The cell's moduli in words, for a summary line or a chart title.

    Examples
    --------
    >>> from confiner.config import Config
    >>> cell_summary(Config())
    'E_cell/E_gel = 1'
    >>> fluid = {"cell.model": "cortex_shell", "cell.interior": "fluid"}
    >>> cell_summary(Config().with_updates(fluid))
    'cortex E/E_gel = 10 (0.013 D0, T = 0), fluid interior eta = 0.04 E_gel t_s'
    """
    if not is_cortex_shell(config):
        return f"E_cell/E_gel = {config.modulus_ratio:g}"
    cell = config.cell
    cortex = (
        f"cortex E/E_gel = {cell.cortex_modulus_ratio:g} ({cell.cortex_thickness:g} D0, "
        f"T = {cell.cortex_tension:g})"
    )
    if cell.interior == "fluid":
        return f"{cortex}, fluid interior eta = {cell.interior_viscosity:g} E_gel t_s"
    return f"{cortex}, interior E/E_gel = {interior_modulus(config):g}"


def cell_stiffness(config: Config) -> float:
    """The cell's stiffest modulus / E_gel (the contact penalty's scale)."""
    if not is_cortex_shell(config):
        return config.modulus_ratio
    if config.cell.interior == "fluid":
        return config.cell.cortex_modulus_ratio
    return max(config.cell.cortex_modulus_ratio, interior_modulus(config))


def cortex_bodies(
    config: Config,
    mesh: ConfinerMesh | ConfinerMesh3D,
    kinematics: Kinematics,
    element: Element = QUAD9,
) -> dict[str, SolidBody]:
    """The ``cortex`` and ``interior`` bodies of a cortex-shell cell (of ``element``s)."""
    cell = config.cell
    cortex = law_from_settings(cell.cortex_modulus_ratio, cell)
    interior: Hyperelastic
    if cell.interior == "fluid":
        interior = NewtonianFluid.for_cell(cell.interior_viscosity, cell.cortex_modulus_ratio)
        formulation = "displacement"  # a history-dependent law has no mixed form
    else:
        interior = law_from_settings(interior_modulus(config), cell)
        formulation = cell.formulation
    return {
        "cortex": SolidBody(
            Region(mesh.points, mesh.regions["cortex"], element, name="cortex"),
            kinematics,
            cortex,
            name="cortex",
            formulation=cell.formulation,
        ),
        "interior": SolidBody(
            Region(mesh.points, mesh.regions["interior"], element, name="interior"),
            kinematics,
            interior,
            name="interior",
            formulation=formulation,
        ),
    }


def cortex_terms(
    config: Config, mesh: ConfinerMesh | ConfinerMesh3D, kinematics: Kinematics
) -> list[GlobalTerm]:
    """The cortical tension on the free surface, and a fluid interior's volume penalty."""
    if not is_cortex_shell(config):
        return []
    terms: list[GlobalTerm] = []
    tension = config.cell.cortex_tension
    if tension > 0.0 and isinstance(mesh, ConfinerMesh3D):
        surface = mesh.faces["cell_surface"]
        terms.append(SurfaceTension3D(mesh.points, surface, tension, name="cortex tension"))
    elif tension > 0.0 and isinstance(mesh, ConfinerMesh):
        edges = mesh.cell_surface_edges
        terms.append(SurfaceTension(mesh.points, edges, kinematics, tension, name="cortex tension"))
    if config.cell.interior == "fluid" or config.cell.cortex_tension > 0.0:
        terms.append(interior_volume_penalty(config, mesh, kinematics))
    return terms


def interior_volume_penalty(
    config: Config, mesh: ConfinerMesh | ConfinerMesh3D, kinematics: Kinematics
) -> VolumePenalty:
    """The interior's volume held by eq. 32-33 on its closed boundary.

    A fluid interior always; a solid one under a cortical tension (the cell keeps
    its volume, osmotically, while the tension pressurises it: a soft compressible
    interior would otherwise be crushed by the Laplace pressure 4T/D0). The
    penalty's modulus is K = 10 max(1, the cell's stiffest modulus), with p = 1e3.
    In 3D the boundary is the interior's every boundary face
    (:func:`~confiner.fem._enclosed_volume_3d.closed_boundary_faces`).
    """
    volume: EnclosedVolume | EnclosedVolume3D
    if kinematics.dim == 3:
        cells = mesh.regions["interior"]
        faces = closed_boundary_faces(cells[:, FACE_NODES].reshape(-1, 9))
        volume = EnclosedVolume3D(mesh.points, faces)
    else:
        edges = closed_boundary_edges(mesh.regions["interior"])
        volume = EnclosedVolume(mesh.points, edges, kinematics)
    bulk = FLUID_BULK_FACTOR * max(1.0, cell_stiffness(config))
    return VolumePenalty(volume, FLUID_VOLUME_PENALTY, bulk, name="interior")


def interior_pressure(
    bodies: Mapping[str, SolidBody], terms: Sequence[GlobalTerm], points: Array, u: Array
) -> float:
    """The interior's pressure / E_gel at ``u``; NaN for a cell without an ``interior``.

    A solid interior: the mean of -tr(sigma)/3 over its current volume v, from the
    virial identity integral_v tr(sigma) dv = integral_V P : F dV = sum_a x_a . f_a
    (f_a the interior body's nodal internal forces at the current positions x_a;
    exact for the discrete stress of any formulation), plus the pressure of an
    interior volume penalty, -p K (V/V0 - 1).

    A fluid interior: the volume penalty's pressure (the multiplier of the volume
    constraint) plus the mean pressure of its elastic part (the Gauss-point bulk
    term K ln J, which takes ~K / (p K_hold) = 1e-3 of it). The incremental
    potential's viscous stress is left out: its trace, of order
    (eta/dt) |dev E_rel|^2, is a time-discretisation error, not a pressure.
    """
    body = bodies.get("interior")
    if body is None:
        return float("nan")
    if isinstance(body.material, NewtonianFluid):
        F = body.deformation_gradient(u)
        P = body.material.stress(F)  # the fluid at rest: its elastic part
        trace = np.einsum("...iJ,...iJ->...", P, F)  # tr(P F^T) = J tr(sigma)
        pressure = -float(np.sum(trace * body.dV)) / (3.0 * body.volume(u))
    else:
        x = (points + u.reshape(points.shape))[body.cells]  # (E, 9, 2)
        virial = float(np.sum(body.element_forces(u) * x.reshape(len(x), -1)))
        pressure = -virial / (3.0 * body.volume(u))
    for term in terms:
        if isinstance(term, VolumePenalty) and term.name == "interior":
            pressure -= term.stiffness * (term.volume_ratio(u) - 1.0)
    return pressure
