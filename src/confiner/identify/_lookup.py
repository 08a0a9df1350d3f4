"""Identification on the look-up path: measured diameters -> E_cell, vectorised.

Units at the edge: diameters in µm, gel modulus in kPa, cell modulus in Pa.
Inside, only the dimensionless lambda_d = Df/D0 and E_cell/E_gel are used (the
model is scale-invariant: lengths in D0, stresses in E_gel).

Uncertainty
-----------
Both diameters carry an independent standard uncertainty ``sigma_d_um``; the
gel modulus a relative one ``sigma_e_gel_rel``. The delta method propagates
them through the local slope of the master curve in log space,

    sigma_lambda^2 = (sigma_d / D0)^2 (1 + lambda_d^2)
    sigma_lnE^2    = (ln 10 * dlog10(ratio)/dlambda_d)^2 sigma_lambda^2 + sigma_e_gel_rel^2

and the interval is log-normal, ``E exp(+-z sigma_lnE)`` (always positive,
asymmetric in Pa). ``method="monte_carlo"`` samples the inputs instead and
takes percentiles of the identified moduli (no linearisation).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

import numpy as np

from confiner._errors import UsageError
from confiner.curves import CurveInterpolant, MasterCurve, default_curve
from confiner.identify._lookup_common import (
    MAX_EXTRAPOLATION_DECADES,
    Identification,
    Inversion,
    _broadcast,
    _invalid_reasons,
    check_options,
    lambda_ratio,
    method_metadata,
    within_reach,
)

if TYPE_CHECKING:
    from confiner.curves import MasterSurface, SurfaceInterpolant


def _as_interpolant(curve: MasterCurve | CurveInterpolant | None) -> CurveInterpolant:
    if isinstance(curve, CurveInterpolant):
        return curve
    return CurveInterpolant(curve if curve is not None else default_curve())


def identify_cells(
    d0_um: Any,
    df_um: Any,
    e_gel_kpa: Any,
    *,
    sigma_d_um: Any = 0.0,
    sigma_e_gel_rel: Any = 0.0,
    curve: MasterCurve | CurveInterpolant | MasterSurface | SurfaceInterpolant | None = None,
    confidence: float = 0.95,
    method: str = "delta",
    n_samples: int = 2000,
    seed: int | None = 0,
    extrapolate: bool = False,
    pressure_kpa: Any = None,
    h0_um: Any = None,
    sigma_h0_um: Any = 0.0,
) -> Identification:
    """Identify cell moduli from measured diameters by master-curve look-up.

    Parameters
    ----------
    d0_um, df_um : array_like
        Initial and confined diameters (µm), any matching shapes.
    e_gel_kpa : array_like
        Gel Young's modulus (kPa).
    sigma_d_um : array_like
        Standard uncertainty of each diameter measurement (µm).
    sigma_e_gel_rel : array_like
        Relative standard uncertainty of the gel modulus (e.g. 0.1 for 10 %).
    curve : MasterCurve, CurveInterpolant, MasterSurface or SurfaceInterpolant, optional
        Default: the shipped curve of the default configuration. A master surface
        over P/E_gel uses ``pressure_kpa`` (see
        :func:`confiner.identify.identify_on_surface`).
    confidence : float
        Level of the interval (default 0.95).
    method : {"delta", "monte_carlo"}
        Linearised propagation through the local curve slope, or sampling.
    n_samples : int
        Monte Carlo samples per cell.
    seed : int or None
        Monte Carlo random seed (reproducible by default).
    extrapolate : bool
        Extrapolate beyond the table, at most :data:`MAX_EXTRAPOLATION_DECADES`,
        instead of returning NaN; such cells get status ``extrapolated`` and an
        :class:`~confiner.ExtrapolationWarning` is issued.
    pressure_kpa : array_like, optional
        Pressure applied on the piston (kPa): the second input of a master surface
        over P/E_gel (P/E_gel = pressure_kpa / e_gel_kpa); a master curve ignores it.
    h0_um : array_like, optional
        Initial cell height (µm): the second input of a master surface over h0/D0
        (h0/D0 = h0_um / d0_um); a master curve ignores it.
    sigma_h0_um : array_like
        Standard uncertainty of ``h0_um`` (µm) for a surface over h0/D0.

    Returns
    -------
    Identification
        Invalid rows and out-of-range cells are reported in ``status``; the
        others are still computed.

    Examples
    --------
    >>> ident = identify_cells([15.0], [18.0], [5.0])
    >>> ident.status[0], round(float(ident.lambda_d[0]), 3)
    ('ok', 1.2)
    """
    if _is_surface(curve):
        return _on_surface(
            d0_um,
            df_um,
            e_gel_kpa,
            {"pressure_kpa": (pressure_kpa, 0.0), "h0_um": (h0_um, sigma_h0_um)},
            curve,
            sigma_d_um=sigma_d_um,
            sigma_e_gel_rel=sigma_e_gel_rel,
            confidence=confidence,
            method=method,
            n_samples=n_samples,
            seed=seed,
            extrapolate=extrapolate,
        )
    check_options(method, confidence, n_samples)
    interp = _as_interpolant(cast("MasterCurve | CurveInterpolant | None", curve))
    if interp.curve.parameter != "cell.modulus_ratio":
        raise UsageError(
            f"master curve {interp.curve.table_id!r} runs over {interp.curve.parameter}, not "
            "E_cell/E_gel: identify with confiner.identify.identify_tension (`confiner "
            "identify --parameter cortex_tension`)"
        )
    d0, df, egel, sd, se = _broadcast(d0_um, df_um, e_gel_kpa, sigma_d_um, sigma_e_gel_rel)
    inputs = d0, df, egel, sd, se
    n = len(d0)
    reasons = _invalid_reasons(*inputs)
    bad = reasons != ""
    # Invalid rows are masked below; their arithmetic may warn harmlessly.
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        lam = lambda_ratio(d0, df, bad)
        x, inside = interp.log10_ratio(lam, extrapolate=extrapolate, warn=False)
        ok = ~bad & within_reach(x, inside, interp.log_ratio_range, extrapolate)
        ratio = np.where(ok, 10.0**x, np.nan)
        e_gel_pa = 1e3 * egel
        e_cell = ratio * e_gel_pa
        slope = np.log(10.0) * interp.slope(lam)  # d ln E_cell / d lambda_d

        def sigma_ln() -> np.ndarray:
            sigma_lam = sd / d0 * np.sqrt(1.0 + lam**2)
            return np.sqrt((slope * sigma_lam) ** 2 + se**2)

        def sample(
            idx: np.ndarray, d0_s: np.ndarray, df_s: np.ndarray, egel_s: np.ndarray
        ) -> tuple[np.ndarray, np.ndarray]:
            x_s, inside_s = interp.log10_ratio(df_s / d0_s, extrapolate=extrapolate, warn=False)
            return 10.0**x_s * 1e3 * egel_s, inside_s

        found = Inversion(inputs, reasons, lam=lam, ok=ok, inside=inside, slope_ln=slope)
        bounds = found.interval(method, e_cell, sigma_ln, sample, confidence, n_samples, seed)

    lam_lo, lam_hi = interp.lambda_range

    def out_notes(out: np.ndarray) -> np.ndarray:
        text = np.full(n, "", dtype=object)
        text[out & (lam < lam_lo)] = (
            f"lambda_d below {lam_lo:.5g}: stiffer than E_cell/E_gel = "
            f"{10 ** interp.log_ratio_range[1]:g}, or shrank"
        )
        text[out & (lam > lam_hi)] = f"lambda_d above {lam_hi:.5g}: softer than E_cell/E_gel = " + (
            f"{10 ** interp.log_ratio_range[0]:g}"
        )
        if extrapolate:
            text[out] = np.char.add(
                text[out].astype(str),
                f"; more than {MAX_EXTRAPOLATION_DECADES:g} decade beyond the table: "
                "not extrapolated",
            ).astype(object)
        return text

    def extrapolated_note(i: int) -> str:
        return f"extrapolated beyond the table (lambda_d {lam_lo:.5g}..{lam_hi:.5g})"

    marks = found.statuses(bounds, out_notes, extrapolated_note)
    marks.warn(f"master curve {interp.curve.table_id!r} (lambda_d {lam_lo:.5g}..{lam_hi:.5g})")
    return Identification(
        lambda_d=lam,
        modulus_ratio=ratio,
        e_cell_pa=e_cell,
        e_cell_low_pa=bounds[0],
        e_cell_high_pa=bounds[1],
        status=marks.status,
        note=marks.note,
        metadata={
            "table_id": interp.curve.table_id,
            **method_metadata(method, confidence, n_samples, extrapolate),
        },
    )


def _is_surface(curve: Any) -> bool:
    """Whether ``curve`` is a master surface or its interpolant (without importing them)."""
    return type(curve).__name__ in ("MasterSurface", "SurfaceInterpolant")


_WHAT = {"pressure_kpa": "the pressure applied, kPa", "h0_um": "the initial cell height, µm"}


def _on_surface(
    d0_um: Any,
    df_um: Any,
    e_gel_kpa: Any,
    second: dict[str, Any],
    surface: Any,
    **options: Any,
) -> Identification:
    """:func:`identify_cells` on a master surface: ``second`` holds the second inputs
    and their uncertainties by column name (``pressure_kpa``, ``h0_um``); the surface's
    axis picks one."""
    from confiner.identify._surface_lookup import axis_input, identify_on_surface

    spec = axis_input(surface)
    values, sigma = second.get(spec.column, (None, 0.0))
    if values is None:
        raise UsageError(
            f"master surface {surface.table_id!r} is over {spec.symbol}: give "
            f"{spec.column} ({_WHAT.get(spec.column, spec.column)}), or use a master curve"
        )
    return identify_on_surface(
        d0_um, df_um, e_gel_kpa, values, surface=surface, sigma_axis=sigma, **options
    )
