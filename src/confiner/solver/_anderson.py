"""Anderson acceleration of a fixed-point iteration (here: the Uzawa multiplier update)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


class AndersonMixer:
    """Anderson acceleration (type II, full step) of ``x <- G(x)``.

    Keeps the last ``depth`` pairs (x_k, G(x_k)) and returns the combination of
    the G(x_k) whose scaled residuals ``scale * (G(x) - x)`` have the least
    squared norm (Walker & Ni, SIAM J. Numer. Anal. 49, 2011). With ``depth = 0``
    it is the plain iteration.

    Parameters
    ----------
    depth : int
        Number of differences kept (0 = no acceleration).
    scale : ndarray
        Per-component weight of the residual in the least-squares problem
        (``1 / penalty`` makes multiplier residuals gap lengths).
    """

    def __init__(self, depth: int, scale: Array) -> None:
        self.depth = int(depth)
        self.scale = np.asarray(scale, dtype=float)
        self._x: list[Array] = []
        self._g: list[Array] = []

    def reset(self) -> None:
        """Forget the history (the next step is a plain iteration)."""
        self._x.clear()
        self._g.clear()

    def mix(self, x: Array, g: Array) -> Array:
        """Record the pair (x, G(x)) and return the next iterate.

        Parameters
        ----------
        x : ndarray
            Current iterate.
        g : ndarray
            The fixed-point map at ``x``.
        """
        self._x.append(np.array(x, dtype=float))
        self._g.append(np.array(g, dtype=float))
        if len(self._x) > self.depth + 1:
            self._x.pop(0)
            self._g.pop(0)
        if len(self._x) < 2:
            return self._g[-1].copy()
        F = np.array([(gk - xk) * self.scale for xk, gk in zip(self._x, self._g, strict=True)])
        dF = np.diff(F, axis=0).T
        dG = np.diff(np.array(self._g), axis=0).T
        gamma, *_ = np.linalg.lstsq(dF, F[-1], rcond=1e-12)
        return self._g[-1] - dG @ gamma
