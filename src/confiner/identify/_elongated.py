"""Elongated cells: the outline's two axes, read on the round cell's curve with a correction.

A cell whose footprint is an ellipse (axes ``d0_major_um``, ``d0_minor_um`` before
and ``df_major_um``, ``df_minor_um`` under the gel, e.g. Fiji's fitted-ellipse Major
and Minor) is identified through its **area-equivalent** diameters, D = sqrt(major x
minor): the diameter of the round footprint of the same area, what a projected-area
measurement gives. lambda_area = Df / D0 of an elongated cell widens a little more
than a round cell of the same moduli (docs/3d.md: the 3D half-ellipsoid), so before
the round curve is read its widening is divided by the factor

    k(aspect, ratio) = (lambda_area(aspect, ratio) - 1) / (lambda_round(ratio) - 1),

measured by 3D solves (``studies/hex3d_elongated.py``, the coarse 3D mesh on which
the mesh error cancels in the ratio; the table is ``confiner/data/elongation.json``).
k is interpolated linearly in (ln aspect)^2 through its three measured aspects (1,
where k = 1, 1.5 and 2; k is even in ln aspect, an outline of aspect a being one of 1 / a
turned by 90 degrees) and linearly in log10(E_cell/E_gel) between its ratios (held at
the end values beyond them). The ratio is not known before the look-up, so
the correction is a fixed point: read the ratio with the current corrected
lambda_d, update k, three passes (k changes by < 1e-4 after the second).

An aspect above :data:`MAX_ASPECT` is out of the measured range: no number.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from importlib import resources
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from confiner._errors import UsageError
from confiner.identify._read import numeric_column

Array = NDArray[np.float64]

ELONGATED_COLUMNS = ("d0_major_um", "d0_minor_um", "df_major_um", "df_minor_um")
"""The outline's axes before and under the gel (µm)."""

MAX_ASPECT = 2.0
"""The largest footprint aspect (major / minor) the correction is measured for."""

PASSES = 3
"""Fixed-point passes of the correction (see the module docstring)."""


@dataclass(frozen=True)
class ElongationTable:
    """The widening factor k(aspect, ratio) of an elongated cell (module docstring).

    Attributes
    ----------
    aspects : numpy.ndarray
        Footprint aspects major / minor, ascending, the first 1.
    log10_ratios : numpy.ndarray
        log10(E_cell/E_gel), ascending.
    k : numpy.ndarray
        Shape (aspects, ratios); the first row is 1.
    source : dict
        Provenance: the study, its mesh and commit.
    """

    aspects: Array
    log10_ratios: Array
    k: Array
    source: dict[str, Any]

    def factor(self, aspect: Array, log10_ratio: Array) -> Array:
        """k at each (aspect, log10 ratio): piecewise linear in (ln aspect)^2 through
        the tabulated aspects (held beyond the last), linear in log10 ratio (held
        beyond the ratio range).

        An outline of aspect a is one of aspect 1 / a turned by 90 degrees, so k is
        even in ln a: its slope at the round cell is zero and its first term is
        (ln a)^2. Linear in that variable between the nodes, k stays between the
        nodes' values (>= 1 where they are; the quadratic in the aspect that this
        replaced dipped to 0.9985 at aspect 1.19 for soft cells, and rose linearly
        from the round cell).

        Examples
        --------
        >>> t = ElongationTable(np.array([1.0, 1.5, 2.0]), np.array([0.0]),
        ...                     np.array([[1.0], [1.03], [1.08]]), {})
        >>> [round(float(v), 4) for v in t.factor(np.array([1.0, 1.5, 2.0]), 0.0)]
        [1.0, 1.03, 1.08]
        >>> f"{float(t.factor(1.01, 0.0)) - 1.0:.2e}"  # (ln 1.01 / ln 1.5)^2 x 0.03
        '1.81e-05'
        """
        aspect = np.asarray(aspect, dtype=float)
        lo, hi = self.log10_ratios[0], self.log10_ratios[-1]
        x = np.clip(np.asarray(log10_ratio, dtype=float), lo, hi)
        rows = np.array([np.interp(x, self.log10_ratios, row) for row in self.k])  # (A, n)
        nodes = np.log(self.aspects) ** 2
        with np.errstate(invalid="ignore"):
            s = np.clip(np.log(np.maximum(aspect, 1.0)) ** 2, nodes[0], nodes[-1])
        shape = np.broadcast(s, x).shape
        s, rows = np.broadcast_to(s, shape), np.broadcast_to(rows, (len(nodes), *shape))
        i = np.clip(np.searchsorted(nodes, s, side="right") - 1, 0, len(nodes) - 2)
        left = np.take_along_axis(rows, i[None], axis=0)[0]
        right = np.take_along_axis(rows, (i + 1)[None], axis=0)[0]
        t = (s - nodes[i]) / (nodes[i + 1] - nodes[i])
        return np.asarray(left + t * (right - left))


@cache
def elongation_table() -> ElongationTable:
    """The shipped table (``confiner/data/elongation.json``)."""
    text = resources.files("confiner.data").joinpath("elongation.json").read_text("utf-8")
    data = json.loads(text)
    return ElongationTable(
        np.asarray(data["aspects"], dtype=float),
        np.log10(np.asarray(data["ratios"], dtype=float)),
        np.asarray(data["k"], dtype=float),
        dict(data["source"]),
    )


def has_axes(columns: Any) -> bool:
    """Whether a table gives the outline's axes instead of diameters: all four
    :data:`ELONGATED_COLUMNS` (some of them alone are a :class:`UsageError`)."""
    given = [c for c in ELONGATED_COLUMNS if c in columns]
    if given and len(given) < len(ELONGATED_COLUMNS):
        missing = [c for c in ELONGATED_COLUMNS if c not in columns]
        raise UsageError(
            f"an elongated cell needs all four of {', '.join(ELONGATED_COLUMNS)}; the table "
            f"has {', '.join(given)} but not {', '.join(missing)}"
        )
    return bool(given)


def area_equivalent(major: Array, minor: Array) -> tuple[Array, Array]:
    """The area-equivalent diameter sqrt(major minor) and the aspect max / min."""
    major, minor = np.asarray(major, dtype=float), np.asarray(minor, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        diameter = np.sqrt(major * minor)
        aspect = np.maximum(major, minor) / np.minimum(major, minor)
    return diameter, aspect


def round_equivalent_widening(
    lambda_area: Array,
    aspect: Array,
    log10_ratio_of: Any,
    table: ElongationTable | None = None,
) -> tuple[Array, Array]:
    """The round cell's lambda_d that reads as the elongated cell's moduli.

    Parameters
    ----------
    lambda_area : array_like
        Df / D0 of the area-equivalent diameters.
    aspect : array_like
        The footprint's aspect before confinement (>= 1).
    log10_ratio_of : callable
        lambda_d -> log10(E_cell/E_gel) on the round curve (NaN outside).
    table : ElongationTable, optional
        Default: :func:`elongation_table`.

    Returns
    -------
    lambda_round, k : numpy.ndarray
        1 + (lambda_area - 1) / k, and k (1 for a round cell; NaN where the aspect is
        beyond :data:`MAX_ASPECT` or not a number).
    """
    table = table or elongation_table()
    lam = np.asarray(lambda_area, dtype=float)
    aspect = np.asarray(aspect, dtype=float)
    usable = (aspect >= 1.0) & (aspect <= MAX_ASPECT)
    k = np.ones_like(lam)
    corrected = lam.copy()
    for _ in range(PASSES):
        x = np.asarray(log10_ratio_of(corrected), dtype=float)
        x = np.where(np.isfinite(x), x, np.asarray(log10_ratio_of(lam), dtype=float))
        k = table.factor(aspect, np.where(np.isfinite(x), x, 0.0))
        corrected = 1.0 + (lam - 1.0) / k
    k = np.where(usable, k, np.nan)
    return np.where(usable, corrected, np.nan), k


@dataclass
class ElongatedCells:
    """The elongated cells of a table: their measured area widening and correction."""

    lambda_area: np.ndarray
    aspect: np.ndarray
    k: np.ndarray
    df_lookup: np.ndarray
    sigma_scale: np.ndarray
    missing: np.ndarray

    def finish(self, out: pd.DataFrame) -> pd.DataFrame:
        """Write the measured lambda_d back, the correction beside it, and the cells
        beyond the measured aspects as out of range."""
        out = out.copy()
        out["lambda_d"] = self.lambda_area
        out.insert(list(out.columns).index("lambda_d") + 1, "elongation_factor", self.k)
        beyond = np.isfinite(self.aspect) & (self.aspect > MAX_ASPECT)
        has_number = out["status"].astype(str).isin(["ok", "implausible", "extrapolated"])
        cut = beyond & has_number.to_numpy()
        for name in ("e_cell_pa", "e_cell_low_pa", "e_cell_high_pa"):
            out.loc[cut, name] = np.nan
        out.loc[cut, "status"] = "out_of_range"
        out.loc[cut, "note"] = [
            f"footprint aspect {a:.3g} beyond {MAX_ASPECT:g}, the largest the elongated "
            "cell's correction is measured for (3D solves, docs/3d.md)"
            for a in self.aspect[cut]
        ]
        corrected = np.isfinite(self.k) & (self.k != 1.0) & has_number.to_numpy()
        notes = out["note"].astype(str).to_numpy(dtype=object)
        for i in np.flatnonzero(corrected):
            text = (
                f"elongated footprint (aspect {self.aspect[i]:.3g}): area-equivalent "
                f"diameters, widening divided by k = {self.k[i]:.4g}"
            )
            if "sigma_d_um = " in notes[i]:  # the checked sigma is the diameter's, not the axis'
                text += (
                    "; sigma_d_um is one axis' uncertainty, carried to the area-equivalent "
                    f"d0_um as {self.sigma_scale[i]:.4g} of it"
                )
            notes[i] = f"{notes[i]}; {text}" if notes[i] else text
        out["note"] = notes
        # A missing axis is named, not the derived diameter.
        status = out["status"].astype(str).to_numpy(dtype=object)
        for i in np.flatnonzero(self.missing != ""):
            if status[i].startswith("invalid_input"):
                status[i] = f"invalid_input: {self.missing[i]} missing or not a number"
        out["status"] = status
        return out


def area_equivalent_columns(work: pd.DataFrame, curve: Any) -> tuple[pd.DataFrame, ElongatedCells]:
    """``d0_um`` and ``df_um`` from the outline's axes (new columns, the area-equivalent
    diameters; the user's axis columns kept) and what the look-up needs: the final
    diameter corrected for the elongation, the diameters' uncertainty scale.

    Raises
    ------
    UsageError
        When ``curve`` is not the round attached cell's axisymmetric curve, or not
        over E_cell/E_gel of the homogeneous neo-Hookean cell, the cell the
        correction was measured for (a cortex-shell cell's k differs: 1.040 at aspect
        1.5 and 1.121 at 2 with the default cortex, docs/3d.md).
    """
    from confiner.curves import CurveInterpolant, default_curve

    curve = curve if curve is not None else default_curve()
    metadata = curve.metadata if hasattr(curve, "metadata") else {}
    config = metadata.get("config", {})
    kinematics = config.get("model", {}).get("kinematics")
    shape = config.get("geometry", {}).get("cell_shape")
    surface = type(curve).__name__ in ("MasterSurface", "SurfaceInterpolant")
    if surface or kinematics != "axisymmetric" or shape != "attached_hemisphere":
        raise UsageError(
            "elongated cells (d0_major_um, ...) are read on the round attached cell's "
            "axisymmetric master curve, the one their correction is measured against; "
            f"{curve.table_id!r} is not one"
        )
    cell = config.get("cell", {})
    model, material = cell.get("model", "homogeneous"), cell.get("material", "neo_hooke")
    parameter = metadata.get("parameter", "cell.modulus_ratio")
    if (model, material, parameter) != ("homogeneous", "neo_hooke", "cell.modulus_ratio"):
        raise UsageError(
            "elongated cells (d0_major_um, ...): their correction k(aspect, E_cell/E_gel) "
            "was measured for the homogeneous neo-Hookean cell over E_cell/E_gel, and "
            f"{curve.table_id!r} is a curve of a {model} cell ({material}) over "
            f"{parameter}. Area-equivalent diameters sqrt(major x minor) given as d0_um, "
            "df_um are read as a round cell's, uncorrected (the default cortex-shell "
            "cell of aspect 2 widens 12 % more than a round one, docs/3d.md)"
        )
    axes = {c: numeric_column(work, c) for c in ELONGATED_COLUMNS}
    d0, aspect = area_equivalent(axes["d0_major_um"], axes["d0_minor_um"])
    df, _ = area_equivalent(axes["df_major_um"], axes["df_minor_um"])
    with np.errstate(invalid="ignore", divide="ignore"):
        lambda_area = df / d0
    interp = curve if isinstance(curve, CurveInterpolant) else CurveInterpolant(curve)
    lambda_round, k = round_equivalent_widening(
        lambda_area,
        np.where(aspect > MAX_ASPECT, 1.0, aspect),
        lambda lam: interp.log10_ratio(lam, warn=False)[0],
    )
    k = np.where((aspect > MAX_ASPECT) | ~np.isfinite(lambda_area), np.nan, k)
    missing = np.full(len(work), "", dtype=object)
    for name in reversed(ELONGATED_COLUMNS):  # the first missing axis of each row
        missing[~(np.isfinite(axes[name]) & (axes[name] > 0))] = name
    df_lookup = np.where(np.isfinite(lambda_round), d0 * lambda_round, df)
    work = work.copy()
    position = min(list(work.columns).index(c) for c in ELONGATED_COLUMNS)
    work.insert(position, "d0_um", d0)  # new columns: the measured area-equivalent ones
    work.insert(position + 1, "df_um", df)
    # sigma_d_um is one axis' uncertainty; sqrt(M m) carries (D / 2) sqrt(1/M^2 + 1/m^2).
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = 0.5 * d0 * np.sqrt(1.0 / axes["d0_major_um"] ** 2 + 1.0 / axes["d0_minor_um"] ** 2)
    return work, ElongatedCells(lambda_area, aspect, k, df_lookup, scale, missing)
