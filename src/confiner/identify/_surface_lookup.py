"""Identification on a master surface: diameters, gel modulus and a second input -> E_cell.

A surface (:class:`~confiner.curves.MasterSurface`) has a second axis besides
E_cell/E_gel, e.g. P/E_gel for a pressure-driven experiment. Each cell's second
coordinate comes from an input column (:data:`AXIS_INPUTS`): ``pressure_kpa /
e_gel_kpa`` for ``load.pressure_ratio``. Units at the edge as in
:mod:`confiner.identify._lookup`; statuses, notes and intervals are the 1D path's.

Uncertainty
-----------
With ``c`` the second coordinate and ``x = log10(ratio)``, ``ln E_cell = ln E_gel +
ln 10 * x(lambda_d, c)``. The delta method takes both partial derivatives (the
surface's slope in lambda_d and, by central differences, along c) and propagates
``sigma_d_um`` on both diameters and ``sigma_e_gel_rel`` on the gel, which for a
pressure enters twice, directly and through P/E_gel::

    sigma_lnE^2 = (ln10 x_lambda sigma_d / D0)^2 (1 + lambda_d^2)
                  + (1 - ln10 dx/dln c)^2 sigma_e_gel_rel^2        (c = P/E_gel)

``method="monte_carlo"`` samples D0, Df and E_gel and inverts each sample at its own
coordinate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from confiner._errors import UsageError
from confiner.curves._surface_interpolate import SurfaceInterpolant
from confiner.curves._surface_table import MasterSurface
from confiner.identify._lookup_common import (
    MAX_EXTRAPOLATION_DECADES,
    Identification,
    Inversion,
    _broadcast,
    _invalid_reasons,
    add_reasons,
    check_options,
    lambda_ratio,
    method_metadata,
    within_reach,
)


@dataclass(frozen=True)
class AxisInput:
    """The measured input behind a surface's second axis.

    Attributes
    ----------
    axis : str
        The surface's second axis (a configuration key).
    column : str
        The input column (units in its name), e.g. ``pressure_kpa``.
    per : str
        The input it is divided by to give the dimensionless coordinate:
        ``e_gel_kpa`` (P/E_gel) or ``d0_um`` (h0/D0).
    symbol : str
        The coordinate in words, for notes.
    allow_zero : bool
        Whether 0 is a valid input.
    sigma_column : str
        The optional column of its standard uncertainty, in the input's unit.
    beyond : str
        What to do with a value above the surface's range (for the note), or "".
    """

    axis: str
    column: str
    per: str
    symbol: str
    allow_zero: bool
    sigma_column: str = ""
    beyond: str = ""


AXIS_INPUTS: dict[str, AxisInput] = {
    "load.pressure_ratio": AxisInput(
        "load.pressure_ratio",
        "pressure_kpa",
        "e_gel_kpa",
        "P/E_gel",
        allow_zero=False,
        sigma_column="sigma_pressure_kpa",
    ),
    "geometry.cell_height": AxisInput(
        "geometry.cell_height",
        "h0_um",
        "d0_um",
        "h0/D0",
        allow_zero=False,
        sigma_column="sigma_h0_um",
        beyond=(
            "a cell taller than half its diameter is not a cap: analyse it as a hemisphere "
            "(without h0_um) or as a suspended sphere (--set "
            "geometry.cell_shape=suspended_sphere)"
        ),
    ),
}
"""Second axis -> the input column that gives each cell's coordinate on it."""


def axis_input(surface: MasterSurface | SurfaceInterpolant) -> AxisInput:
    """The input a surface's second axis needs (:class:`UsageError` for an unknown axis)."""
    axis = surface.axis
    try:
        return AXIS_INPUTS[axis]
    except KeyError:
        known = ", ".join(f"{a} ({i.column})" for a, i in AXIS_INPUTS.items())
        raise UsageError(
            f"master surface {surface_id(surface)!r}: no measured input is known for its "
            f"second axis {axis!r}; identification supports {known}"
        ) from None


def surface_id(surface: MasterSurface | SurfaceInterpolant) -> str:
    """The table identifier of a surface or its interpolant."""
    return surface.table_id


def as_surface_interpolant(surface: MasterSurface | SurfaceInterpolant) -> SurfaceInterpolant:
    """The interpolant of a surface (a :class:`UsageError` when it cannot be used)."""
    if isinstance(surface, SurfaceInterpolant):
        return surface
    try:
        return SurfaceInterpolant(surface)
    except ValueError as exc:
        raise UsageError(str(exc)) from None


def identify_on_surface(
    d0_um: Any,
    df_um: Any,
    e_gel_kpa: Any,
    axis_values: Any,
    *,
    surface: MasterSurface | SurfaceInterpolant,
    sigma_d_um: Any = 0.0,
    sigma_e_gel_rel: Any = 0.0,
    sigma_axis: Any = 0.0,
    confidence: float = 0.95,
    method: str = "delta",
    n_samples: int = 2000,
    seed: int | None = 0,
    extrapolate: bool = False,
) -> Identification:
    """Identify cell moduli by look-up on a master surface.

    Parameters
    ----------
    d0_um, df_um : array_like
        Initial and confined diameters (µm).
    e_gel_kpa : array_like
        Gel Young's modulus (kPa).
    axis_values : array_like
        The surface's second input (:func:`axis_input`): the pressure (kPa) for a
        P/E_gel surface, the initial height h0 (µm) for an h0/D0 surface.
    surface : MasterSurface or SurfaceInterpolant
        The table.
    sigma_axis : array_like
        Standard uncertainty of ``axis_values``, in their unit (kPa, µm; default 0):
        it enters the interval through the surface's slope along its second axis.
    sigma_d_um, sigma_e_gel_rel, confidence, method, n_samples, seed, extrapolate
        As :func:`confiner.identify.identify_cells`. Extrapolation is along
        E_cell/E_gel only: a second coordinate outside the surface is
        ``out_of_range``.

    Returns
    -------
    Identification
        Per-cell statuses as the 1D path's; ``metadata`` also names the second axis.

    Examples
    --------
    >>> s = MasterSurface.from_grid("load.pressure_ratio", [1.0, 0.1], [0.01, 0.1],
    ...                             [[1.1, 1.2], [1.3, 1.4]], metadata={"table_id": "t"})
    >>> ident = identify_on_surface([15.0], [19.5], [5.0], [0.05], surface=s)
    >>> ident.status[0], round(float(ident.e_cell_pa[0]))
    ('ok', 500)
    """
    check_options(method, confidence, n_samples)
    interp = as_surface_interpolant(surface)
    spec = axis_input(interp)
    d0, df, egel, av, sd, se, sa = _broadcast(
        d0_um, df_um, e_gel_kpa, axis_values, sigma_d_um, sigma_e_gel_rel, sigma_axis
    )
    inputs = d0, df, egel, sd, se
    n = len(d0)
    reasons = _axis_reasons(_invalid_reasons(*inputs), av, spec)
    with np.errstate(invalid="ignore"):
        bad_sigma = ~(sa >= 0)
    sigma_name = spec.sigma_column or f"the uncertainty of {spec.column}"
    for i in np.flatnonzero(bad_sigma & (reasons == "")):
        reasons[i] = f"{sigma_name} negative or not a number"
    bad = reasons != ""
    per = egel if spec.per == "e_gel_kpa" else d0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        lam = lambda_ratio(d0, df, bad)
        coord = np.where(bad, np.nan, av / per)
        inv = interp.invert(lam, coord, extrapolate=extrapolate)
        x, inside, y_in = inv["x"], inv["inside"], inv["y_inside"]
        ok = ~bad & y_in & within_reach(x, inside, interp.log_ratio_range, extrapolate)
        ratio = np.where(ok, 10.0**x, np.nan)
        e_cell = ratio * 1e3 * egel
        slope = math.log(10.0) * inv["slope"]

        def sigma_ln() -> np.ndarray:
            x_c = math.log(10.0) * interp.dlog10_ratio_dln_value(lam, coord)
            a_e, a_d = (-1.0, 0.0) if spec.per == "e_gel_kpa" else (0.0, -1.0)
            d_d0 = slope * (-lam / d0) + x_c * a_d / d0
            d_df = slope / d0
            d_e = 1.0 + x_c * a_e
            d_axis = x_c / av  # d ln E / d(axis input)
            return np.sqrt(
                (d_d0 * sd) ** 2 + (d_df * sd) ** 2 + (d_e * se) ** 2 + (d_axis * sa) ** 2
            )

        axis_rng = np.random.default_rng(None if seed is None else seed + 1)

        def sample(
            idx: np.ndarray, d0_s: np.ndarray, df_s: np.ndarray, egel_s: np.ndarray
        ) -> tuple[np.ndarray, np.ndarray]:
            # Each sample is inverted at its own second coordinate (the second input
            # sampled too where it has an uncertainty).
            per_s = egel_s if spec.per == "e_gel_kpa" else d0_s
            av_s = av[idx, None] + sa[idx, None] * axis_rng.standard_normal(d0_s.shape)
            out = interp.invert(df_s / d0_s, av_s / per_s, extrapolate=extrapolate)
            return 10.0 ** out["x"] * 1e3 * egel_s, out["inside"]

        found = Inversion(inputs, reasons, lam=lam, ok=ok, inside=inside, slope_ln=slope)
        bounds = found.interval(method, e_cell, sigma_ln, sample, confidence, n_samples, seed)

    ax_lo, ax_hi = interp.axis_range
    r_lo, r_hi = 10.0 ** interp.log_ratio_range[0], 10.0 ** interp.log_ratio_range[1]

    def out_notes(out: np.ndarray) -> np.ndarray:
        text = np.full(n, "", dtype=object)
        for i in np.flatnonzero(out):
            if not y_in[i]:
                text[i] = (
                    f"{spec.symbol} = {coord[i]:.4g} ({spec.column} / {spec.per}) outside the "
                    f"surface's {ax_lo:g}..{ax_hi:g}"
                )
                if spec.beyond and coord[i] > ax_hi:
                    text[i] += f": {spec.beyond}"
            elif inv["no_widening"][i]:
                text[i] = (
                    f"no visible widening (lambda_d {lam[i]:.6g}) at {spec.symbol} = "
                    f"{coord[i]:.4g}: such a cell's outline does not widen when it is "
                    f"stiffer than about E_cell/E_gel = {_widening_limit(interp, coord[i]):.3g}, "
                    "so its modulus cannot be read from its diameter (only that lower bound)"
                )
            elif lam[i] < inv["lam_lo"][i]:
                text[i] = (
                    f"lambda_d below {inv['lam_lo'][i]:.5g} at {spec.symbol} = {coord[i]:.4g}: "
                    f"stiffer than E_cell/E_gel = {r_hi:g}, or shrank"
                )
            else:
                text[i] = (
                    f"lambda_d above {inv['lam_hi'][i]:.5g} at {spec.symbol} = {coord[i]:.4g}: "
                    f"softer than E_cell/E_gel = {r_lo:g}"
                )
            if extrapolate and y_in[i] and not inv["no_widening"][i]:
                text[i] += (
                    f"; more than {MAX_EXTRAPOLATION_DECADES:g} decade beyond the table: "
                    "not extrapolated"
                )
        return text

    def extrapolated_note(i: int) -> str:
        return (
            f"extrapolated beyond the table (lambda_d {inv['lam_lo'][i]:.5g}.."
            f"{inv['lam_hi'][i]:.5g} at {spec.symbol} = {coord[i]:.4g})"
        )

    marks = found.statuses(bounds, out_notes, extrapolated_note)
    marks.warn(f"master surface {interp.table_id!r} along E_cell/E_gel")
    return Identification(
        lambda_d=lam,
        modulus_ratio=ratio,
        e_cell_pa=e_cell,
        e_cell_low_pa=bounds[0],
        e_cell_high_pa=bounds[1],
        status=marks.status,
        note=marks.note,
        metadata={
            "table_id": interp.table_id,
            "table_kind": "master surface",
            "second_axis": spec.axis,
            "second_axis_input": f"{spec.column} / {spec.per}",
            **method_metadata(method, confidence, n_samples, extrapolate),
        },
    )


def _widening_limit(interp: SurfaceInterpolant, coord: float) -> float:
    """The stiffest grid ratio whose cell still widens at second-axis value ``coord``
    (the node before the foot; a lower bound on a cell that did not widen)."""
    from confiner.curves._surface_interpolate import foot_nodes

    core = interp.core
    rows = core.rows(np.atleast_1d(core.to_y(coord)))
    _, n_use = foot_nodes(rows)
    return float(10.0 ** core.x[max(int(n_use[0]) - 2, 0)])


def _axis_reasons(reasons: np.ndarray, values: np.ndarray, spec: AxisInput) -> np.ndarray:
    """Add the second input's own reasons (missing, negative or zero) to ``reasons``."""
    add_reasons(reasons, values, spec.column, allow_zero=spec.allow_zero)
    return reasons
