"""Monotone interpolation of a master surface, forward and inverse, vectorised.

Nodes: x_i = log10(E_cell/E_gel) (ascending) and y_j = the second axis, in log10
when every value is positive (PCHIP in log10 of a positive axis), else as it is.
At a query's second coordinate y, each ratio node's lambda_d is the PCHIP along y
through its row, ``L_i(y)``; the curve at that y is then exactly a 1D master curve
through ``(x_i, L_i(y))``, with the 1D path's two interpolants (PCHIP
forward in x, PCHIP inverse in lambda_d). So:

- at a node column ``y = y_j`` the surface *is* that column's 1D curve;
- along x at fixed y and along y at a node ratio, monotone data give monotone
  interpolants (no overshoot);
- the inverse needs ``L_i(y)`` strictly decreasing in i for every y: checked per
  column at the nodes and, between them, on 64 points per interval; a table that
  fails either is refused;
- except on a **foot**: the stiff end of a column may be flat at lambda_d = 1 (within
  :data:`NO_WIDENING`), as for a flat cap with a bonded base, whose outline does not
  widen at all when the cell is stiff. The foot is part of the forward surface (lambda_d
  = 1 there); the inverse at a y uses the nodes down to the first foot node, and a
  measured lambda_d within the foot is out of range ("no visible widening": the cell is
  at least as stiff as the last node that widens), never a number.

Outside the second axis' range the answer is NaN, never extrapolated; beyond the
ratio range, extrapolation is the 1D path's (linear from the end slope, opt-in).
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from confiner._errors import ExtrapolationWarning, OutOfTableRangeWarning
from confiner.curves._pchip import pchip_slopes
from confiner.curves._surface_pieces import hermite, hermite_slope, node_slope, slopes_rows
from confiner.curves._surface_table import MasterSurface

CHUNK = 1 << 14
"""Queries per vectorised block (keeps the (n, n_ratio) work arrays in cache)."""

_DENSE = 64
"""Points per interval of the second axis at which the row ordering is checked."""

NO_WIDENING = 1e-6
"""lambda_d - 1 at or below this is no widening (the foot of a column; 1.5e-5 µm on a
15 µm cell, far below what a microscope resolves)."""


def foot_nodes(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per row of ``rows`` (n, n_ratio), lambda_d at the ratio nodes: whether it has a
    foot, and the number of nodes its inverse uses (those that widen and the first foot
    node; at least 2)."""
    widening = np.count_nonzero(rows > 1.0 + NO_WIDENING, axis=1)
    n_x = rows.shape[1]
    foot = widening < n_x
    return foot, np.clip(np.where(foot, widening + 1, n_x), 2, n_x)


def order_faults(rows: np.ndarray) -> np.ndarray:
    """Per row of ``rows`` (n, n_ratio), lambda_d at the ratio nodes soft end first: the
    first step that breaks the ordering, or -1. The ordering: strictly decreasing down to
    the first foot node, then every node in the foot."""
    rows = np.atleast_2d(rows)
    in_foot = rows <= 1.0 + NO_WIDENING
    n = rows.shape[1]
    first = np.where(in_foot.any(axis=1), np.argmax(in_foot, axis=1), n - 1)[:, None]
    step = np.arange(n - 1)[None, :]  # step k joins nodes k and k + 1
    # Decreasing where the step ends at or before the first foot node; after it, in the
    # foot (a step that leaves the foot is the fault).
    ok = np.where(step < first, np.diff(rows, axis=1) < 0, in_foot[:, 1:])
    return np.where(ok.all(axis=1), -1, np.argmin(ok, axis=1))


def _compiled() -> bool:
    """Whether numba can run the compiled inverse (imports numba on first call)."""
    from confiner._jit import compiled_kernels_available

    return compiled_kernels_available()


class SurfaceCore:
    """The interpolant on a full grid of nodes (no statuses, no metadata).

    Parameters
    ----------
    x : numpy.ndarray
        log10(E_cell/E_gel), strictly increasing, at least two.
    y : numpy.ndarray
        The second axis in interpolation space (see ``log_axis``), strictly
        increasing, at least two.
    lam : numpy.ndarray
        lambda_d, shape (len(x), len(y)), strictly decreasing along x.
    log_axis : bool
        ``y`` is log10 of the axis values.
    name : str
        For the messages (the table's identifier).

    Attributes
    ----------
    compiled : bool
        Run the inverse with the numba kernel (:mod:`confiner.curves._surface_kernel`)
        when numba is available (the ``fast`` extra); False: the numpy form.
    """

    compiled = True

    def __init__(
        self, x: np.ndarray, y: np.ndarray, lam: np.ndarray, log_axis: bool, name: str = ""
    ) -> None:
        self.x, self.y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        self.lam = np.asarray(lam, dtype=float)
        self.log_axis, self.name = log_axis, name
        if len(self.x) < 2 or len(self.y) < 2 or self.lam.shape != (len(self.x), len(self.y)):
            raise ValueError(f"master surface {name!r}: needs a grid of at least 2 x 2 points")
        self.dy = np.array([pchip_slopes(self.y, row) for row in self.lam])
        h = np.diff(self.y)[None, :]
        y0, y1 = self.lam[:, :-1], self.lam[:, 1:]
        s0, s1 = h * self.dy[:, :-1], h * self.dy[:, 1:]
        # The cubic of each (ratio node, axis interval) in t = (y - y_j) / h_j.
        coef = np.stack([y0, s0, -3 * y0 - 2 * s0 + 3 * y1 - s1, 2 * y0 + s0 - 2 * y1 + s1])
        self._coef = np.ascontiguousarray(coef.transpose(2, 0, 1))  # (interval, power, node)
        self._check_order()

    def axis_value(self, y: np.ndarray | float) -> np.ndarray:
        """Second-axis values of interpolation coordinates ``y``."""
        y = np.asarray(y, dtype=float)
        return 10.0**y if self.log_axis else y

    def to_y(self, value: np.ndarray | float) -> np.ndarray:
        """Interpolation coordinates of second-axis values (NaN where log10 is undefined)."""
        value = np.asarray(value, dtype=float)
        if not self.log_axis:
            return value
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(value > 0, np.log10(np.where(value > 0, value, 1.0)), np.nan)

    def _check_order(self) -> None:
        """Refuse a grid whose lambda_d is not strictly decreasing in the ratio (down to a
        foot, see the module docstring)."""
        for j, value in enumerate(self.axis_value(self.y)):
            fault = int(order_faults(self.lam[:, j])[0])
            if fault >= 0:
                i = fault
                raise ValueError(
                    f"master surface {self.name!r}: lambda_d is not strictly decreasing in "
                    f"E_cell/E_gel at second axis = {value:g} (ratio {10 ** self.x[i]:g} -> "
                    f"{10 ** self.x[i + 1]:g}: lambda_d {self.lam[i, j]:.6g} -> "
                    f"{self.lam[i + 1, j]:.6g}); a point on another equilibrium branch? "
                    "Recompute or leave that point out"
                )
        t = np.linspace(0.0, 1.0, _DENSE + 1)[1:-1]
        yq = (self.y[:-1, None] + np.diff(self.y)[:, None] * t[None, :]).ravel()
        rows = self.rows(yq)
        bad = order_faults(rows) >= 0
        if bad.any():
            raise ValueError(
                f"master surface {self.name!r}: interpolated along the second axis, lambda_d "
                f"is not decreasing in E_cell/E_gel at second axis = "
                f"{float(self.axis_value(yq[bad][0])):g}; the columns cross between grid "
                "values: add a column between them"
            )

    def rows(self, yq: np.ndarray) -> np.ndarray:
        """lambda_d at every ratio node for each query ``yq``: shape (n, n_ratio); rows
        outside the second axis' range are NaN."""
        yq = np.asarray(yq, dtype=float)
        j = np.clip(np.searchsorted(self.y, yq, side="right") - 1, 0, len(self.y) - 2)
        h = self.y[j + 1] - self.y[j]
        t = ((yq - self.y[j]) / h)[:, None]
        hh = h[:, None]
        out = hermite(
            t, hh, self.lam[:, j].T, self.lam[:, j + 1].T, self.dy[:, j].T, self.dy[:, j + 1].T
        )
        outside = ~((yq >= self.y[0]) & (yq <= self.y[-1]))
        out[outside] = np.nan
        return out

    def inverse(
        self, lam: np.ndarray, yq: np.ndarray, *, extrapolate: bool = False
    ) -> dict[str, np.ndarray]:
        """log10 ratio at (lambda_d, y); vectorised over equal-length 1D arrays.

        Returns
        -------
        dict
            ``x`` (NaN outside unless extrapolated along the ratio), ``slope``
            (d x / d lambda_d; the end slope beyond the ends), ``inside`` (lambda_d
            within the column at y), ``y_inside`` (y within the axis range),
            ``lam_lo``, ``lam_hi`` (the lambda_d range at y), ``no_widening``
            (lambda_d in the foot at y: the cell did not widen, see the module
            docstring).
        """
        lam = np.ascontiguousarray(lam, dtype=float).ravel()
        yq = np.ascontiguousarray(yq, dtype=float).ravel()
        n = len(lam)
        out = {k: np.empty(n) for k in ("x", "slope", "lam_lo", "lam_hi")}
        for key in ("inside", "y_inside", "no_widening"):
            out[key] = np.empty(n, dtype=bool)
        if self.compiled and _compiled():
            from confiner.curves._surface_kernel import inverse_kernel

            inverse_kernel(
                lam, yq, self.x, self.y, self._coef, extrapolate, out["x"], out["slope"],
                out["inside"], out["y_inside"], out["lam_lo"], out["lam_hi"],
                out["no_widening"], NO_WIDENING,
            )  # fmt: skip
            return out
        for start in range(0, n, CHUNK):
            s = slice(start, start + CHUNK)
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                block = self._inverse_block(lam[s], yq[s], extrapolate)
            for key, value in block.items():
                out[key][s] = value
        return out

    def _rows_by_interval(self, j: np.ndarray, t: np.ndarray) -> np.ndarray:
        """L_i(y) at every ratio node, (n, n_ratio): one small matrix product per
        interval of the second axis (the queries grouped by interval)."""
        n_x = len(self.x)
        rows = np.empty((len(t), n_x))
        powers = np.stack([np.ones_like(t), t, t * t, t * t * t], axis=1)
        for jj in range(len(self.y) - 1):
            sel = np.flatnonzero(j == jj)
            if len(sel) == len(t):
                return powers @ self._coef[jj]
            if len(sel):
                rows[sel] = powers[sel] @ self._coef[jj]
        return rows

    def _inverse_block(
        self, lam: np.ndarray, yq: np.ndarray, extrapolate: bool
    ) -> dict[str, np.ndarray]:
        """The inverse on one block: the rows at each query's y, the interval of lambda_d
        among them, then the 1D inverse PCHIP's Hermite piece from 4 nodes."""
        j = np.clip(np.searchsorted(self.y, yq, side="right") - 1, 0, len(self.y) - 2)
        t = (yq - self.y[j]) / (self.y[j + 1] - self.y[j])
        y_in = (yq >= self.y[0]) & (yq <= self.y[-1])
        rows = self._rows_by_interval(j, t)
        # The usable nodes: all, or down to the first foot node (n_use per query).
        foot, n_use = foot_nodes(rows)
        # lambda_d decreases with the node index: L_k >= lam > L_(k+1).
        k = np.clip(np.count_nonzero(rows >= lam[:, None], axis=1) - 1, 0, n_use - 2)
        offsets = np.clip(k[:, None] + np.arange(-1, 3)[None, :], 0, (n_use - 1)[:, None])
        near = np.take_along_axis(rows, offsets, axis=1)
        lv = [near[:, c] for c in range(4)]
        xv = [self.x[offsets[:, c]] for c in range(4)]
        d0 = node_slope(k, n_use, lv[0], lv[1], lv[2], lv[3], xv[0], xv[1], xv[2], xv[3], left=True)
        d1 = node_slope(
            k + 1, n_use, lv[0], lv[1], lv[2], lv[3], xv[0], xv[1], xv[2], xv[3], left=False
        )
        l0, l1, x0, x1 = lv[1], lv[2], xv[1], xv[2]
        h = l1 - l0
        tt = (lam - l0) / h
        x = hermite(tt, h, x0, x1, d0, d1)
        slope = hermite_slope(tt, h, x0, x1, d0, d1)
        # The soft end x[0], the stiff end (the first foot node where there is a foot).
        lam_hi, lam_lo = rows[:, 0], np.take_along_axis(rows, (n_use - 1)[:, None], 1)[:, 0]
        in_foot = foot & (lam <= 1.0 + NO_WIDENING)
        inside = y_in & (lam >= lam_lo) & (lam <= lam_hi) & ~in_foot
        soft, stiff = y_in & (lam > lam_hi), y_in & ((lam < lam_lo) | in_foot)
        # Beyond an end, k is the end interval, so d0 (soft end) or d1 (stiff end) is
        # the end node's slope.
        slope = np.where(soft, d0, np.where(stiff, d1, slope))
        slope = np.where(y_in & np.isfinite(lam), slope, np.nan)
        if extrapolate:
            x = np.where(soft, self.x[0] + d0 * (lam - lam_hi), x)
            # Never beyond a foot: there the ratio is unbounded.
            x = np.where(stiff & ~foot, self.x[-1] + d1 * (lam - lam_lo), x)
            x = np.where(inside | soft | (stiff & ~foot), x, np.nan)
        else:
            x = np.where(inside, x, np.nan)
        nan = np.where(y_in, 0.0, np.nan)
        return {
            "x": x,
            "slope": slope,
            "inside": inside,
            "y_inside": y_in,
            "no_widening": y_in & in_foot,
            "lam_lo": lam_lo + nan,
            "lam_hi": lam_hi + nan,
        }

    def forward(self, xq: np.ndarray, yq: np.ndarray) -> np.ndarray:
        """lambda_d at (log10 ratio, y); NaN outside the grid."""
        xq = np.asarray(xq, dtype=float).ravel()
        yq = np.asarray(yq, dtype=float).ravel()
        out = np.full(len(xq), math.nan)
        hx = np.diff(self.x)
        for start in range(0, len(xq), CHUNK):
            s = slice(start, start + CHUNK)
            rows = self.rows(yq[s])
            h = np.broadcast_to(hx, (rows.shape[0], len(hx)))
            d = slopes_rows(h, np.diff(rows, axis=1) / h)
            q = xq[s]
            k = np.clip(np.searchsorted(self.x, q, side="right") - 1, 0, len(self.x) - 2)
            r = np.arange(len(q))
            t = (q - self.x[k]) / hx[k]
            value = hermite(t, hx[k], rows[r, k], rows[r, k + 1], d[r, k], d[r, k + 1])
            inside = (q >= self.x[0]) & (q <= self.x[-1])
            out[s] = np.where(inside, value, np.nan)
        return out


def valid_block(ok: np.ndarray) -> tuple[slice, slice]:
    """The largest contiguous block of grid points that are all valid.

    Interpolating across a failed point would bridge an unknown part of the
    surface, so the valid region is one rectangle of rows (ratios) and columns
    (second axis): the one with most points, then most ratios.
    """
    n_r = ok.shape[0]
    best, best_score = (slice(0, 0), slice(0, 0)), (0, 0)
    for i0 in range(n_r):
        for i1 in range(i0 + 1, n_r + 1):
            cols = [bool(ok[i0:i1, j].all()) for j in range(ok.shape[1])]
            j0 = None
            for j, flag in enumerate([*cols, False]):
                if flag and j0 is None:
                    j0 = j
                elif not flag and j0 is not None:
                    score = ((i1 - i0) * (j - j0), i1 - i0)
                    if score > best_score:
                        best, best_score = (slice(i0, i1), slice(j0, j)), score
                    j0 = None
    return best


class SurfaceInterpolant:
    """lambda_d(ratio, second axis) and ratio(lambda_d, second axis) from a surface.

    Parameters
    ----------
    surface : MasterSurface
        The valid block (:func:`valid_block`) must hold at least 2 x 2 converged
        points, lambda_d strictly decreasing in the ratio in every column.

    Raises
    ------
    ValueError
        Too few valid points, or lambda_d not monotone (see :class:`SurfaceCore`).

    Examples
    --------
    >>> s = MasterSurface.from_grid("load.pressure_ratio", [1.0, 0.1], [0.01, 0.1],
    ...                             [[1.1, 1.2], [1.3, 1.4]])
    >>> f = SurfaceInterpolant(s)
    >>> x, inside = f.log10_ratio([1.3], [0.01])
    >>> float(x[0]), bool(inside[0])
    (-1.0, True)
    """

    def __init__(self, surface: MasterSurface) -> None:
        ratios, values, lam, status = surface.grid()
        ok = (status == "converged") & np.isfinite(lam)
        rows, cols = valid_block(ok)
        name = surface.table_id
        if rows.stop - rows.start < 2 or cols.stop - cols.start < 2:
            raise ValueError(
                f"master surface {name!r} has no block of 2 x 2 converged points to interpolate"
            )
        self.surface, self.axis = surface, surface.axis
        self.rows_used, self.cols_used = rows, cols
        r, v = ratios[rows][::-1], values[cols]
        log_axis = bool(np.all(values > 0))
        y = np.log10(v) if log_axis else v
        self.core = SurfaceCore(np.log10(r), y, lam[rows, cols][::-1], log_axis, name)
        self.log_ratio_range = (float(np.log10(r[0])), float(np.log10(r[-1])))
        self.axis_range = (float(v[0]), float(v[-1]))
        block = lam[rows, cols]
        self.lambda_range = (float(block.min()), float(block.max()))

    @property
    def table_id(self) -> str:
        """The surface's identifier."""
        return self.surface.table_id

    def lambda_d(self, ratio: Any, value: Any) -> np.ndarray:
        """lambda_d at E_cell/E_gel ``ratio`` and second-axis ``value``; NaN outside (warns)."""
        ratio_arr, value_arr = np.broadcast_arrays(
            np.asarray(ratio, dtype=float), np.asarray(value, dtype=float)
        )
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self.core.forward(np.log10(ratio_arr), self.core.to_y(value_arr))
        _warn(np.isnan(out) & np.isfinite(ratio_arr.ravel()), self.table_id, "(ratio, axis)")
        return out.reshape(ratio_arr.shape)

    def invert(self, lambda_d: Any, value: Any, *, extrapolate: bool = False) -> dict[str, Any]:
        """The full inverse (see :meth:`SurfaceCore.inverse`), arrays in the input shape."""
        lam, val = np.broadcast_arrays(
            np.asarray(lambda_d, dtype=float), np.asarray(value, dtype=float)
        )
        out = self.core.inverse(lam.ravel(), self.core.to_y(val.ravel()), extrapolate=extrapolate)
        return {k: a.reshape(lam.shape) for k, a in out.items()}

    def log10_ratio(
        self, lambda_d: Any, value: Any, *, extrapolate: bool = False, warn: bool = True
    ) -> tuple[np.ndarray, np.ndarray]:
        """log10(E_cell/E_gel) for measured lambda_d at second-axis ``value``, and the
        mask of in-range points (as :meth:`CurveInterpolant.log10_ratio`).

        Points outside the second axis' range are NaN, extrapolation or not.
        """
        out = self.invert(lambda_d, value, extrapolate=extrapolate)
        x, inside = out["x"], out["inside"]
        if warn:
            outside = ~inside & np.isfinite(np.asarray(lambda_d, dtype=float))
            if extrapolate and np.any(outside & np.isfinite(x)):
                warnings.warn(
                    f"{int(np.sum(outside & np.isfinite(x)))} value(s) extrapolated beyond "
                    f"master surface {self.table_id!r} along E_cell/E_gel",
                    ExtrapolationWarning,
                    stacklevel=2,
                )
            _warn(outside & ~np.isfinite(x), self.table_id, "(lambda_d, axis)")
        return x, inside

    def slope(self, lambda_d: Any, value: Any) -> np.ndarray:
        """d log10(ratio) / d lambda_d at fixed second-axis value."""
        return np.asarray(self.invert(lambda_d, value)["slope"])

    def dlog10_ratio_dln_value(self, lambda_d: Any, value: Any) -> np.ndarray:
        """d log10(ratio) / d ln(value) at fixed lambda_d (central differences along
        the second axis, one-sided at its ends); NaN outside."""
        lam, val = np.broadcast_arrays(
            np.asarray(lambda_d, dtype=float), np.asarray(value, dtype=float)
        )
        lam, val = lam.ravel(), val.ravel()
        y = self.core.to_y(val)
        y0, y1 = self.core.y[0], self.core.y[-1]
        step = 1e-5 * (y1 - y0)
        lo, hi = np.clip(y - step, y0, y1), np.clip(y + step, y0, y1)
        a = self.core.inverse(lam, lo, extrapolate=True)["x"]
        b = self.core.inverse(lam, hi, extrapolate=True)["x"]
        with np.errstate(divide="ignore", invalid="ignore"):
            dx_dy = (b - a) / (hi - lo)
            dy_dln = np.full(len(y), 1.0 / math.log(10.0)) if self.core.log_axis else val
            return np.asarray(dx_dy * dy_dln).reshape(np.shape(np.asarray(lambda_d)))

    def curve_lambda(self, value: float, ratios: np.ndarray) -> np.ndarray:
        """lambda_d along ``ratios`` at one second-axis value (for charts)."""
        ratios = np.asarray(ratios, dtype=float)
        return self.lambda_d(ratios, np.full(ratios.shape, float(value)))


def _warn(mask: np.ndarray, table_id: str, what: str) -> None:
    n = int(np.count_nonzero(mask))
    if n:
        warnings.warn(
            f"{n} {what} value(s) outside the valid region of master surface {table_id!r}; "
            "the answer is NaN",
            OutOfTableRangeWarning,
            stacklevel=3,
        )
