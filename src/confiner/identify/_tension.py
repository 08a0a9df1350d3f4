"""Identification of the cortical tension from one final diameter (a master curve over T).

A cortex-shell cell's master curve over ``cell.cortex_tension`` gives lambda_d
against the dimensionless tension T* = T / (E_gel D0), every modulus fixed. Its
inverse turns a measured lambda_d = Df/D0 into T*, and the units come back at the
edge:

    T [N/m] = T* E_gel [Pa] D0 [m],   i.e.   T [mN/m] = T* E_gel [kPa] D0 [µm]

Uncertainty
-----------
T depends on D0 twice: through lambda_d and through the scale D0 itself. With
s = d ln T* / d lambda_d (the curve's slope) the delta method gives

    sigma_lnT^2 = (sigma_d / D0)^2 ((1 - s lambda_d)^2 + s^2) + sigma_e_gel_rel^2

and the interval is log-normal, ``T exp(+-z sigma_lnT)``; ``method="monte_carlo"``
samples D0, Df and E_gel and takes percentiles of T.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from confiner._errors import UsageError
from confiner.curves import CurveInterpolant, MasterCurve
from confiner.identify._lookup_common import (
    Inversion,
    _broadcast,
    _invalid_reasons,
    check_options,
    lambda_ratio,
    method_metadata,
    within_reach,
)

TENSION_PARAMETER = "cell.cortex_tension"
"""The configuration key of a master curve over the cortical tension."""

TENSION_OUTPUT = (
    "lambda_d",
    "cortex_tension",
    "cortex_tension_mn_per_m",
    "cortex_tension_low_mn_per_m",
    "cortex_tension_high_mn_per_m",
    "status",
    "note",
)
"""The output columns of a tension identification, in file order."""

TENSION_UNITS = {
    "lambda_d": "Df/D0",
    "cortex_tension": "T / (E_gel D0), dimensionless",
    "cortex_tension_mn_per_m": "mN/m (= T/(E_gel D0) x E_gel [kPa] x D0 [µm])",
    "cortex_tension_low_mn_per_m": "mN/m",
    "cortex_tension_high_mn_per_m": "mN/m",
}
"""Units of the tension columns (the results' provenance names them)."""


def is_tension_curve(curve: Any) -> bool:
    """Whether ``curve`` (a master curve or its interpolant) runs over the tension."""
    inner = curve.curve if isinstance(curve, CurveInterpolant) else curve
    return getattr(inner, "parameter", None) == TENSION_PARAMETER


@dataclass
class TensionIdentification:
    """Identified cortical tensions, one entry per cell (arrays of equal length).

    Attributes
    ----------
    lambda_d : numpy.ndarray
        Measured Df/D0.
    cortex_tension : numpy.ndarray
        T / (E_gel D0), dimensionless (NaN unless computed).
    cortex_tension_mn_per_m : numpy.ndarray
        T in mN/m: ``cortex_tension * e_gel_kpa * d0_um``.
    cortex_tension_low_mn_per_m, cortex_tension_high_mn_per_m : numpy.ndarray
        Its interval (mN/m) at the confidence level.
    status, note : numpy.ndarray of str
        As for the modulus (``ok``, ``implausible``, ``extrapolated``,
        ``out_of_range``, ``invalid_input: <reason>``) and why.
    metadata : dict
        Table identifier, method, confidence.
    """

    lambda_d: np.ndarray
    cortex_tension: np.ndarray
    cortex_tension_mn_per_m: np.ndarray
    cortex_tension_low_mn_per_m: np.ndarray
    cortex_tension_high_mn_per_m: np.ndarray
    status: np.ndarray
    note: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.lambda_d)

    def columns(self) -> dict[str, np.ndarray]:
        """The output columns (:data:`TENSION_OUTPUT`), in file order."""
        return {name: getattr(self, name) for name in TENSION_OUTPUT}


def identify_tension(
    d0_um: Any,
    df_um: Any,
    e_gel_kpa: Any,
    *,
    curve: MasterCurve | CurveInterpolant,
    sigma_d_um: Any = 0.0,
    sigma_e_gel_rel: Any = 0.0,
    confidence: float = 0.95,
    method: str = "delta",
    n_samples: int = 2000,
    seed: int | None = 0,
    extrapolate: bool = False,
) -> TensionIdentification:
    """Identify cortical tensions from measured diameters on a master curve over T.

    Parameters
    ----------
    d0_um, df_um : array_like
        Initial and confined diameters (µm).
    e_gel_kpa : array_like
        Gel Young's modulus (kPa).
    curve : MasterCurve or CurveInterpolant
        A curve over ``cell.cortex_tension`` (``confiner curve build --parameter
        cortex_tension``, or the shipped one: ``default_curve(parameter=...)``).
    sigma_d_um : array_like
        Standard uncertainty of each diameter (µm).
    sigma_e_gel_rel : array_like
        Relative standard uncertainty of the gel modulus.
    confidence : float
        Level of the interval (default 0.95).
    method : {"delta", "monte_carlo"}
        Linearised propagation (see the module notes), or sampling.
    n_samples : int
        Monte Carlo samples per cell.
    seed : int or None
        Monte Carlo random seed.
    extrapolate : bool
        Extrapolate up to one decade beyond the curve (status ``extrapolated``).

    Returns
    -------
    TensionIdentification

    Raises
    ------
    UsageError
        If ``curve`` is not a curve over the cortical tension, or an option is bad.
    """
    if not is_tension_curve(curve):
        table = curve.curve if isinstance(curve, CurveInterpolant) else curve
        raise UsageError(
            f"master curve {table.table_id!r} runs over {table.parameter}, not the cortical "
            "tension; build one with `confiner curve build --parameter cortex_tension`"
        )
    check_options(method, confidence, n_samples)
    interp = curve if isinstance(curve, CurveInterpolant) else CurveInterpolant(curve)
    d0, df, egel, sd, se = _broadcast(d0_um, df_um, e_gel_kpa, sigma_d_um, sigma_e_gel_rel)
    inputs = d0, df, egel, sd, se
    n = len(d0)
    reasons = _invalid_reasons(*inputs)
    bad = reasons != ""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        lam = lambda_ratio(d0, df, bad)
        x, inside = interp.log10_ratio(lam, extrapolate=extrapolate, warn=False)
        ok = ~bad & within_reach(x, inside, interp.log_ratio_range, extrapolate)
        t_star = np.where(ok, 10.0**x, np.nan)
        t_mn = t_star * egel * d0  # mN/m: T* x E_gel [kPa] x D0 [µm]
        s = np.log(10.0) * interp.slope(lam)  # d ln T* / d lambda_d

        def sigma_ln() -> np.ndarray:
            rel = sd / d0
            return np.sqrt(rel**2 * ((1.0 - s * lam) ** 2 + s**2) + se**2)

        def sample(
            idx: np.ndarray, d0_s: np.ndarray, df_s: np.ndarray, egel_s: np.ndarray
        ) -> tuple[np.ndarray, np.ndarray]:
            x_s, inside_s = interp.log10_ratio(df_s / d0_s, extrapolate=extrapolate, warn=False)
            return 10.0**x_s * egel_s * d0_s, inside_s  # T (mN/m) of each sample

        found = Inversion(inputs, reasons, lam=lam, ok=ok, inside=inside, slope_ln=s)
        bounds = found.interval(method, t_mn, sigma_ln, sample, confidence, n_samples, seed)

    lo_x, hi_x = interp.log_ratio_range
    lam_lo, lam_hi = interp.lambda_range

    def out_notes(out: np.ndarray) -> np.ndarray:
        text = np.full(n, "", dtype=object)
        text[out & (lam < lam_lo)] = (
            f"lambda_d below {lam_lo:.5g}: more tension than T/(E_gel D0) = {10**hi_x:g}, the "
            "curve's end, or the cell shrank"
        )
        text[out & (lam > lam_hi)] = (
            f"lambda_d above {lam_hi:.5g}: less tension than T/(E_gel D0) = {10**lo_x:g}, the "
            "curve's end (the cell widened more than the curve's cell does at that tension)"
        )
        return text

    def extrapolated_note(i: int) -> str:
        return f"extrapolated beyond the curve (lambda_d {lam_lo:.5g}..{lam_hi:.5g})"

    marks = found.statuses(bounds, out_notes, extrapolated_note, table="curve")
    marks.warn(f"master curve {interp.curve.table_id!r}")
    return TensionIdentification(
        lambda_d=lam,
        cortex_tension=t_star,
        cortex_tension_mn_per_m=t_mn,
        cortex_tension_low_mn_per_m=bounds[0],
        cortex_tension_high_mn_per_m=bounds[1],
        status=marks.status,
        note=marks.note,
        metadata={
            "table_id": interp.curve.table_id,
            "parameter": TENSION_PARAMETER,
            **method_metadata(method, confidence, n_samples, extrapolate),
        },
    )
