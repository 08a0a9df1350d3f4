"""What both look-up paths share (master curve and master surface): the statuses,
the result type, input checks and the notes on wide intervals."""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from confiner._errors import ImplausibleInputWarning, UsageError

STATUS_OK = "ok"


STATUS_OUT_OF_RANGE = "out_of_range"


STATUS_INVALID = "invalid_input"


STATUS_IMPLAUSIBLE = "implausible"


STATUS_EXTRAPOLATED = "extrapolated"


STATUSES = (STATUS_OK, STATUS_IMPLAUSIBLE, STATUS_EXTRAPOLATED, STATUS_OUT_OF_RANGE, STATUS_INVALID)


WIDE_INTERVAL_FACTOR = 10.0


MAX_EXTRAPOLATION_DECADES = 1.0


@dataclass
class Identification:
    """Identified cell moduli, one entry per cell (arrays of equal length).

    Attributes
    ----------
    lambda_d : numpy.ndarray
        Measured Df/D0.
    modulus_ratio : numpy.ndarray
        Identified E_cell/E_gel (NaN unless status is ``ok``).
    e_cell_pa, e_cell_low_pa, e_cell_high_pa : numpy.ndarray
        Cell modulus and its interval (Pa) at ``confidence``.
    status : numpy.ndarray of str
        ``ok``; ``implausible`` (computed, but an input lies outside what a lab
        measures: a unit typed wrong?); ``extrapolated`` (computed beyond the
        table, on request); ``out_of_range``; or ``invalid_input: <reason>``.
    note : numpy.ndarray of str
        Details: why out of range, ``wide_interval`` flags, extrapolation.
    metadata : dict
        Table identifier, method, confidence.
    """

    lambda_d: np.ndarray
    modulus_ratio: np.ndarray
    e_cell_pa: np.ndarray
    e_cell_low_pa: np.ndarray
    e_cell_high_pa: np.ndarray
    status: np.ndarray
    note: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.lambda_d)

    def columns(self) -> dict[str, np.ndarray]:
        """The output columns, in file order."""
        return {
            "lambda_d": self.lambda_d,
            "e_cell_pa": self.e_cell_pa,
            "e_cell_low_pa": self.e_cell_low_pa,
            "e_cell_high_pa": self.e_cell_high_pa,
            "status": self.status,
            "note": self.note,
        }


def _broadcast(*values: Any) -> list[np.ndarray]:
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in values))
    return [np.atleast_1d(a).astype(float, copy=True).ravel() for a in arrays]


def check_options(method: str, confidence: float, n_samples: int) -> None:
    """Refuse an unknown method, a confidence outside (0, 1) or too few samples."""
    if method not in ("delta", "monte_carlo"):
        raise UsageError(f"method must be 'delta' or 'monte_carlo', got {method!r}")
    if not 0.0 < confidence < 1.0:
        hint = f" (for {confidence:g} % give {confidence / 100:g})" if 1 < confidence < 100 else ""
        raise UsageError(f"confidence must be a fraction in (0, 1), got {confidence!r}{hint}")
    if method == "monte_carlo" and not (
        isinstance(n_samples, int | np.integer) and n_samples >= 10
    ):
        raise UsageError(f"n_samples must be an integer >= 10, got {n_samples!r}")


def _append(note: np.ndarray, i: int | np.integer, text: str) -> None:
    note[i] = f"{note[i]}; {text}" if note[i] else text


def _wide_note(factor: float, sd_rel: float, amplification: float, se: float, lam: float) -> str:
    """Why an interval is wide: name the dominant uncertainty and the curve's slope."""
    parts = []
    d_term, e_term = sd_rel * amplification, se
    if sd_rel > 0 and d_term >= e_term:
        parts.append(
            f"the diameter uncertainty (sigma_d/D0 = {sd_rel:.1%}) is amplified "
            f"{amplification:.0f}x by the curve's slope here"
        )
        if lam < 1.05:
            parts.append("the curve is flat at lambda_d near 1: little widening, little resolution")
    elif se > 0:
        parts.append(f"the gel-modulus uncertainty (sigma_e_gel_rel = {se:.0%}) dominates")
    return f"wide_interval (high/low = {factor:.3g}): " + ", and ".join(parts)


def _invalid_reasons(
    d0: np.ndarray, df: np.ndarray, egel: np.ndarray, sd: np.ndarray, se: np.ndarray
) -> np.ndarray:
    """Per-row reasons (empty string: valid), joined with '; '."""
    reasons = np.full(len(d0), "", dtype=object)
    checks = (
        (d0, "d0_um", "> 0", lambda v: v > 0),
        (df, "df_um", "> 0", lambda v: v > 0),
        (egel, "e_gel_kpa", "> 0", lambda v: v > 0),
        (sd, "sigma_d_um", ">= 0", lambda v: v >= 0),
        (se, "sigma_e_gel_rel", ">= 0", lambda v: v >= 0),
    )
    for values, name, rule, test in checks:
        missing = ~np.isfinite(values)
        with np.errstate(invalid="ignore"):
            wrong = ~missing & ~test(values)
        for mask, text in (
            (missing, f"{name} missing or not a number"),
            (wrong, f"{name} must be {rule}"),
        ):
            if mask.any():
                sep = np.where(reasons[mask] == "", "", "; ")
                reasons[mask] = reasons[mask] + sep + text
    return reasons


def warn_implausible(suspect: np.ndarray, implausible: np.ndarray) -> None:
    """One ImplausibleInputWarning for the rows ``suspect``, quoting the first one's reason
    (attributed to the caller of the identification function)."""
    if suspect.any():
        warnings.warn(
            f"{int(suspect.sum())} cell(s) with implausible inputs (status 'implausible'): "
            f"{implausible[np.flatnonzero(suspect)[0]]}",
            ImplausibleInputWarning,
            stacklevel=3,
        )
