r"""The culture as a unit cell: the gel's outer side, its radius and the area per cell.

A culture of cells on a square array of centre distance s (``geometry.cell_spacing``,
in D0) shares the piston force: each cell carries P s^2. The square (or hexagonal)
cell of the array is replaced by the axisymmetric cylinder of the same area,
radius s / sqrt(pi), whose outer side is a symmetry (roller) boundary, u_r = 0 and
u_z free. The square's side s lies between the inscribed (s / 2) and the
circumscribed (s / sqrt(2)) radius; the equal-area cylinder keeps the force per cell
exact and the gel's far-field strain exact. A hexagonal array of the same density
(cells per area 1 / s^2) has the same area per cell, so the same unit cell. In plane
strain the culture is a row of parallel cylinders at centre distance s, and the half
model's half-width is s / 2, exactly.

Without a spacing the outer side is ``geometry.lateral``: ``free`` (the gel disc of
the seed thesis, traction-free) or ``roller`` at ``geometry.gel_radius``: with a
large radius, the laterally infinite gel around an isolated cell.
"""

from __future__ import annotations

import math

from confiner._errors import ConfigError
from confiner.config import Config

#: Micrometres in a millimetre.
_UM_PER_MM = 1000.0


def outer_radius(config: Config) -> float:
    """Radius (plane strain: half-width) of the modelled gel / D0.

    Parameters
    ----------
    config : Config

    Returns
    -------
    float
        ``spacing / sqrt(pi)`` (axisymmetric) or ``spacing / 2`` (plane strain) for
        a unit cell, otherwise ``geometry.gel_radius``.

    Examples
    --------
    >>> from confiner import Config
    >>> round(outer_radius(Config().with_updates({"geometry.cell_spacing": 2.0})), 4)
    1.1284
    """
    spacing = config.geometry.cell_spacing
    if spacing is None:
        return float(config.geometry.gel_radius)
    if config.model.kinematics == "axisymmetric":
        return float(spacing) / math.sqrt(math.pi)
    return 0.5 * float(spacing)


def lateral_boundary(config: Config) -> str:
    """``"roller"`` or ``"free"``: the gel's outer side (a unit cell is always a roller)."""
    if config.geometry.cell_spacing is not None:
        return "roller"
    return config.geometry.lateral


def area_per_cell(config: Config) -> float:
    """Piston area that one modelled cell carries / D0^2.

    pi R^2 with R the outer radius (axisymmetric; spacing^2 for a unit cell), or R
    per unit depth (plane strain half model; spacing / 2 for a unit cell).
    """
    radius = outer_radius(config)
    if config.model.kinematics == "3d":  # the whole gel box, side 2 R
        return 4.0 * radius**2
    return math.pi * radius**2 if config.model.kinematics == "axisymmetric" else radius


def spacing_from_density(cells_per_mm2: float, d0_um: float) -> float:
    """Cell spacing / D0 of a culture of given density on a square array.

    Parameters
    ----------
    cells_per_mm2 : float
        Cells per mm^2 of the dish (> 0).
    d0_um : float
        Initial cell diameter in µm (> 0).

    Returns
    -------
    float
        s / D0 with s = 1 mm / sqrt(density): the area per cell is s^2.

    Examples
    --------
    >>> round(spacing_from_density(1000.0, 15.0), 4)  # 1000 cells/mm^2, 15 µm cells
    2.1082
    """
    for name, value in (("cells_per_mm2", cells_per_mm2), ("d0_um", d0_um)):
        if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
            raise ConfigError(f"{name} = {value!r} must be a positive number")
    spacing = _UM_PER_MM / math.sqrt(cells_per_mm2) / d0_um
    if spacing <= 1.0:
        densest = (_UM_PER_MM / d0_um) ** 2
        raise ConfigError(
            f"cells_per_mm2 = {cells_per_mm2:g} with d0_um = {d0_um:g} puts the cells "
            f"{spacing:.3g} D0 apart, closer than one diameter; at most {densest:.4g} cells "
            "per mm^2 fit side by side (check the units: cells per mm^2, D0 in µm)"
        )
    return spacing


def beyond_the_side(config: Config, lambda_d: float) -> str | None:
    """Why a result is invalid because the cell crosses the unit cell's side, or None.

    The side of a unit cell is a symmetry plane: a cell wider than it would overlap
    its neighbours (the model has no cell-cell contact).
    """
    if config.geometry.cell_spacing is None or not lambda_d / 2.0 > outer_radius(config):
        return None
    return (
        f"the cell (lambda_d = {lambda_d:.4g}) is wider than its unit cell "
        f"({2.0 * outer_radius(config):.4g} D0 across): it would overlap its neighbours"
    )


def confined_modulus(nu: float) -> float:
    """Confined (P-wave) modulus M / E = (1 - nu) / ((1 + nu)(1 - 2 nu)).

    The far field of a laterally constrained gel in compression: strain P / M.

    Examples
    --------
    >>> round(confined_modulus(0.49), 2)
    17.11
    """
    return (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu))
