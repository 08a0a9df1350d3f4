"""What the look-up paths share (the master curve over E_cell/E_gel, the one over the
cortical tension, the master surface): the statuses, the result type, input checks,
the Monte Carlo sampler, the status and note assembly and the notes on wide intervals.

Each path brings only its own inverse: a sampled (D0, Df, E_gel) becomes the quantity
it identifies (``E_cell = E_gel x ratio``, ``T = T* E_gel D0``, or the surface's
look-up at the sample's own second coordinate), and a cell out of range gets its own
words."""

from __future__ import annotations

import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from statistics import NormalDist
from typing import Any

import numpy as np

from confiner import _progress
from confiner._errors import ExtrapolationWarning, ImplausibleInputWarning, UsageError
from confiner.identify._plausible import implausible_reasons

STATUS_OK = "ok"


STATUS_OUT_OF_RANGE = "out_of_range"


STATUS_INVALID = "invalid_input"


STATUS_IMPLAUSIBLE = "implausible"


STATUS_EXTRAPOLATED = "extrapolated"


STATUSES = (STATUS_OK, STATUS_IMPLAUSIBLE, STATUS_EXTRAPOLATED, STATUS_OUT_OF_RANGE, STATUS_INVALID)
"""Every status a cell can get; only ``ok`` is a number to use without a second look."""

WIDE_INTERVAL_FACTOR = 10.0
"""Intervals with high/low above this are flagged in the note, with their cause."""

MAX_EXTRAPOLATION_DECADES = 1.0
"""``extrapolate=True`` goes at most this far beyond the table in log10 of the parameter."""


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
        (d0, "d0_um", False),
        (df, "df_um", False),
        (egel, "e_gel_kpa", False),
        (sd, "sigma_d_um", True),
        (se, "sigma_e_gel_rel", True),
    )
    for values, name, allow_zero in checks:
        add_reasons(reasons, values, name, allow_zero=allow_zero)
    return reasons


def add_reasons(reasons: np.ndarray, values: np.ndarray, name: str, *, allow_zero: bool) -> None:
    """Add the input ``name``'s reasons to ``reasons`` (in place, joined with '; '):
    missing or not a number, or not > 0 (``allow_zero``: negative)."""
    missing = ~np.isfinite(values)
    with np.errstate(invalid="ignore"):
        wrong = ~missing & ((values < 0) if allow_zero else (values <= 0))
    rule = ">= 0" if allow_zero else "> 0"
    for mask, text in (
        (missing, f"{name} missing or not a number"),
        (wrong, f"{name} must be {rule}"),
    ):
        if mask.any():
            sep = np.where(reasons[mask] == "", "", "; ")
            reasons[mask] = reasons[mask] + sep + text


def lambda_ratio(d0: np.ndarray, df: np.ndarray, bad: np.ndarray) -> np.ndarray:
    """lambda_d = Df/D0, NaN on the ``bad`` rows (and where D0 is not positive)."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        return np.where(bad, np.nan, df / np.where(d0 > 0, d0, np.nan))


def within_reach(
    x: np.ndarray, inside: np.ndarray, log_ratio_range: tuple[float, float], extrapolate: bool
) -> np.ndarray:
    """Rows with an answer: inside the table, or (``extrapolate``) at most
    :data:`MAX_EXTRAPOLATION_DECADES` beyond it in log10 of the parameter."""
    lo_x, hi_x = log_ratio_range
    with np.errstate(invalid="ignore"):
        near = (x >= lo_x - MAX_EXTRAPOLATION_DECADES) & (x <= hi_x + MAX_EXTRAPOLATION_DECADES)
    return inside | (extrapolate & near)


def lognormal_interval(
    value: np.ndarray, sigma_ln: np.ndarray, confidence: float
) -> tuple[np.ndarray, np.ndarray]:
    """The delta method's interval ``value exp(+-z sigma_ln)`` at ``confidence``."""
    z = NormalDist().inv_cdf(0.5 + 0.5 * confidence)
    return value * np.exp(-z * sigma_ln), value * np.exp(z * sigma_ln)


Inputs = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""The broadcast inputs ``(d0, df, egel, sd, se)``: diameters (µm), gel modulus (kPa),
the diameter uncertainty (µm) and the gel's relative one."""


Sample = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
"""A look-up's per-sample inverse: ``(idx, d0_s, df_s, egel_s) -> (value_s, inside_s)``.

``idx`` are the cells (rows of the inputs) of this chunk; ``d0_s``, ``df_s`` (µm) and
``egel_s`` (kPa) their samples, shape ``(len(idx), n_samples)``. It returns the
identified quantity per sample in the output's unit (NaN where it has none) and
whether each sample lay inside the table."""


def monte_carlo(
    sample: Sample,
    d0: np.ndarray,
    df: np.ndarray,
    egel: np.ndarray,
    sd: np.ndarray,
    se: np.ndarray,
    ok: np.ndarray,
    confidence: float,
    n_samples: int,
    seed: int | None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Percentile interval of the quantity ``sample`` identifies, from sampled inputs.

    Both diameters get independent normal errors ``sd`` (µm), the gel modulus a
    log-normal one (positive, relative spread ``se``); the cells ``ok`` are sampled
    in chunks of at most 2e6 samples (a progress bar when there is more than one).

    Returns
    -------
    low, high : numpy.ndarray
        The interval at ``confidence`` (NaN for cells not sampled or with no finite sample).
    outside : numpy.ndarray
        The fraction of each cell's samples outside the table.
    """
    rng = np.random.default_rng(seed)
    n = len(d0)
    low, high, outside = np.full(n, np.nan), np.full(n, np.nan), np.zeros(n)
    q = 100.0 * np.array([0.5 - 0.5 * confidence, 0.5 + 0.5 * confidence])
    rows = np.flatnonzero(ok)
    chunk = max(1, 2_000_000 // max(n_samples, 1))
    show = len(rows) > chunk  # a bar only when there is more than one chunk of work
    with _progress.bar(len(rows) if show else 0, desc="Monte Carlo", unit="cell") as bar:
        for start in range(0, len(rows), chunk):
            idx = rows[start : start + chunk]
            shape = (len(idx), n_samples)
            d0_s = d0[idx, None] + sd[idx, None] * rng.standard_normal(shape)
            df_s = df[idx, None] + sd[idx, None] * rng.standard_normal(shape)
            egel_s = egel[idx, None] * np.exp(se[idx, None] * rng.standard_normal(shape))
            value_s, inside = sample(idx, d0_s, df_s, egel_s)
            outside[idx] = 1.0 - inside.mean(axis=1)
            has = np.isfinite(value_s).any(axis=1)
            if has.any():
                pct = np.nanpercentile(value_s[has], q, axis=1)
                low[idx[has]], high[idx[has]] = pct[0], pct[1]
            if show:
                bar.update(len(idx))
    return low, high, outside


@dataclass(frozen=True)
class Statuses:
    """Per-cell statuses and notes of a look-up, and the masks its warnings need.

    Attributes
    ----------
    status, note : numpy.ndarray of str
        As :class:`Identification`'s.
    extrapolated : numpy.ndarray of bool
        Cells computed beyond the table.
    suspect : numpy.ndarray of bool
        Cells computed from implausible inputs.
    implausible : numpy.ndarray of str
        Why each cell's inputs are implausible (empty: plausible).
    """

    status: np.ndarray
    note: np.ndarray
    extrapolated: np.ndarray
    suspect: np.ndarray
    implausible: np.ndarray

    def warn(self, beyond: str) -> None:
        """An ExtrapolationWarning for the extrapolated cells (``beyond``: the table, in
        words) and one ImplausibleInputWarning quoting the first suspect cell's reason,
        both attributed to the caller of the identification function calling this."""
        if self.extrapolated.any():
            warnings.warn(
                f"{int(self.extrapolated.sum())} cell(s) extrapolated beyond {beyond}; their "
                "status is 'extrapolated'",
                ExtrapolationWarning,
                stacklevel=3,
            )
        if self.suspect.any():
            warnings.warn(
                f"{int(self.suspect.sum())} cell(s) with implausible inputs (status "
                f"'implausible'): {self.implausible[np.flatnonzero(self.suspect)[0]]}",
                ImplausibleInputWarning,
                stacklevel=3,
            )


@dataclass(frozen=True)
class Inversion:
    """One look-up's cells and what the table's inverse found at them.

    Attributes
    ----------
    inputs : tuple of numpy.ndarray
        ``(d0, df, egel, sd, se)``, broadcast (:data:`Inputs`).
    reasons : numpy.ndarray of str
        Why each row is invalid (empty: valid).
    lam : numpy.ndarray
        lambda_d = Df/D0 (NaN on invalid rows).
    ok : numpy.ndarray of bool
        Cells with an answer (:func:`within_reach`, and the path's own conditions).
    inside : numpy.ndarray of bool
        Cells inside the table.
    slope_ln : numpy.ndarray
        d ln(parameter) / d lambda_d at each cell, for the notes on wide intervals.
    """

    inputs: Inputs
    reasons: np.ndarray
    lam: np.ndarray
    ok: np.ndarray
    inside: np.ndarray
    slope_ln: np.ndarray

    def interval(
        self,
        method: str,
        value: np.ndarray,
        sigma_ln: Callable[[], np.ndarray],
        sample: Sample,
        confidence: float,
        n_samples: int,
        seed: int | None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The interval of the identified ``value`` at ``confidence``, by either method.

        Parameters
        ----------
        method : {"delta", "monte_carlo"}
            ``delta``: the log-normal interval of the linearised ``sigma_ln()``
            (:func:`lognormal_interval`); ``monte_carlo``: :func:`monte_carlo` with
            the path's per-sample inverse ``sample``.
        value : numpy.ndarray
            The identified quantity, in the output's unit.
        sigma_ln : callable
            The delta method's standard uncertainty of ``ln value`` (called only for it).
        sample : callable
            See :data:`Sample`.
        confidence : float
            Level of the interval.
        n_samples : int
            Monte Carlo samples per cell.
        seed : int or None
            Monte Carlo random seed.

        Returns
        -------
        low, high : numpy.ndarray
            The interval (NaN unless :attr:`ok`).
        outside : numpy.ndarray
            The fraction of each cell's samples outside the table (zeros for ``delta``).
        """
        ok = self.ok
        if method == "delta":
            low, high = lognormal_interval(value, sigma_ln(), confidence)
            outside = np.zeros(len(value))
        else:
            low, high, outside = monte_carlo(sample, *self.inputs, ok, confidence, n_samples, seed)
        return np.where(ok, low, np.nan), np.where(ok, high, np.nan), outside

    def statuses(
        self,
        bounds: tuple[np.ndarray, np.ndarray, np.ndarray],
        out_notes: Callable[[np.ndarray], np.ndarray],
        extrapolated_note: Callable[[int], str],
        table: str = "table",
    ) -> Statuses:
        """Statuses and notes of the cells, in the order every path writes them.

        Parameters
        ----------
        bounds : tuple of numpy.ndarray
            ``(low, high, outside)`` from :meth:`interval`.
        out_notes : callable
            ``out_notes(out)`` with the mask of out-of-range cells: an array of the
            length of :attr:`lam` whose entries at ``out`` say why each is out of range.
        extrapolated_note : callable
            ``extrapolated_note(i)``: the note of extrapolated cell ``i``.
        table : str
            What the samples lie outside of, in the notes (``table`` or ``curve``).

        Returns
        -------
        Statuses
        """
        d0, df, egel, sd, se = self.inputs
        low, high, mc_outside = bounds
        ok, lam, reasons = self.ok, self.lam, self.reasons
        n = len(d0)
        bad = reasons != ""
        status = np.full(n, STATUS_OK, dtype=object)
        note = np.full(n, "", dtype=object)
        extrapolated = ok & ~self.inside
        implausible = implausible_reasons(d0, df, egel, sd, se)
        suspect = ok & (implausible != "")
        note[suspect] = implausible[suspect]
        status[extrapolated] = STATUS_EXTRAPOLATED
        status[suspect] = STATUS_IMPLAUSIBLE
        out = ~bad & ~ok
        status[out] = STATUS_OUT_OF_RANGE
        note[out] = out_notes(out)[out]
        status[bad] = np.char.add("invalid_input: ", reasons[bad].astype(str)).astype(object)
        for i in np.flatnonzero(out & (implausible != "")):
            _append(note, i, implausible[i])
        for i in np.flatnonzero(extrapolated):
            _append(note, i, extrapolated_note(int(i)))
        with np.errstate(divide="ignore", invalid="ignore"):
            wide = ok & (high / low > WIDE_INTERVAL_FACTOR)
            amplification = np.abs(self.slope_ln) * np.sqrt(1.0 + lam**2)
        for i in np.flatnonzero(wide):
            _append(
                note,
                i,
                _wide_note(high[i] / low[i], sd[i] / d0[i], amplification[i], se[i], lam[i]),
            )
        for i in np.flatnonzero(ok & (mc_outside > 0)):
            _append(note, i, f"{mc_outside[i]:.0%} of samples outside the {table}")
        return Statuses(status, note, extrapolated, suspect, implausible)


def method_metadata(
    method: str, confidence: float, n_samples: int, extrapolate: bool
) -> dict[str, Any]:
    """The options every look-up records in its metadata, in file order."""
    return {
        "method": method,
        "confidence": confidence,
        "n_samples": n_samples if method == "monte_carlo" else 0,
        "extrapolate": extrapolate,
    }
