"""What a confiner lab measures: inputs outside it are flagged, never a plain ``ok``.

A number outside these ranges is almost always a unit typed wrong: a gel modulus
in Pa in the kPa column (5000), a diameter in mm (0.015) or in pixels (150), a
relative uncertainty in percent (10). Such a row is still computed (the number may
be right for an unusual experiment), but its status is ``implausible`` and its note
says which value and what it looks like.
"""

from __future__ import annotations

import numpy as np

PLAUSIBLE_D_UM = (3.0, 80.0)
"""Cell diameters (µm): from small lymphocytes to large spread cells."""

PLAUSIBLE_E_GEL_KPA = (0.1, 200.0)
"""Gel Young's moduli (kPa): soft polyacrylamide to stiff PDMS."""

PLAUSIBLE_SIGMA_D_REL = 0.2
"""Diameter uncertainty at most this fraction of the diameter."""

PLAUSIBLE_SIGMA_E_GEL_REL = 1.0
"""Relative gel-modulus uncertainty at most 100 % (10 means a percentage was typed)."""


def _hint_length(value: float) -> str:
    lo, hi = PLAUSIBLE_D_UM
    if value < lo:
        for unit, factor in (("mm", 1e3), ("m", 1e6)):
            if lo <= value * factor <= hi:
                return f"in {unit}?"
        return "not a cell diameter?"
    return "in pixels? give --pixel-size-um" if value > hi else ""


def implausible_reasons(
    d0_um: np.ndarray,
    df_um: np.ndarray,
    e_gel_kpa: np.ndarray,
    sigma_d_um: np.ndarray,
    sigma_e_gel_rel: np.ndarray,
) -> np.ndarray:
    """Per-row notes on implausible inputs ('' where every input is plausible).

    Only finite, positive values are judged; missing or non-positive ones are
    invalid inputs and are reported as such elsewhere.

    Examples
    --------
    >>> r = implausible_reasons(*(np.array([v]) for v in (15.0, 18.0, 5000.0, 0.3, 0.1)))
    >>> print(r[0])
    e_gel_kpa = 5000 is outside the plausible 0.1-200 kPa (typed in Pa?)
    """
    n = len(d0_um)
    notes: list[list[str]] = [[] for _ in range(n)]
    lo, hi = PLAUSIBLE_D_UM
    for name, values in (("d0_um", d0_um), ("df_um", df_um)):
        for i in np.flatnonzero(
            np.isfinite(values) & (values > 0) & ((values < lo) | (values > hi))
        ):
            hint = _hint_length(float(values[i]))
            notes[i].append(
                f"{name} = {values[i]:.4g} is outside the plausible {lo:g}-{hi:g} µm"
                + (f" ({hint})" if hint else "")
            )
    glo, ghi = PLAUSIBLE_E_GEL_KPA
    for i in np.flatnonzero(np.isfinite(e_gel_kpa) & (e_gel_kpa > 0)):
        v = float(e_gel_kpa[i])
        if v > ghi:
            hint = " (typed in Pa?)" if glo <= v / 1e3 <= ghi else ""
            notes[i].append(
                f"e_gel_kpa = {v:.4g} is outside the plausible {glo:g}-{ghi:g} kPa{hint}"
            )
        elif v < glo:
            hint = " (typed in MPa?)" if glo <= v * 1e3 <= ghi else ""
            notes[i].append(
                f"e_gel_kpa = {v:.4g} is outside the plausible {glo:g}-{ghi:g} kPa{hint}"
            )
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = sigma_d_um / d0_um
    for i in np.flatnonzero(np.isfinite(rel) & (rel > PLAUSIBLE_SIGMA_D_REL)):
        notes[i].append(
            f"sigma_d_um = {sigma_d_um[i]:.4g} is {rel[i]:.0%} of d0_um "
            f"(plausible: <= {PLAUSIBLE_SIGMA_D_REL:.0%})"
        )
    big = np.isfinite(sigma_e_gel_rel) & (sigma_e_gel_rel > PLAUSIBLE_SIGMA_E_GEL_REL)
    for i in np.flatnonzero(big):
        notes[i].append(
            f"sigma_e_gel_rel = {sigma_e_gel_rel[i]:.4g} is a fraction (0.1 = 10 %); "
            "a percentage typed?"
        )
    return np.array(["; ".join(n) for n in notes], dtype=object)
