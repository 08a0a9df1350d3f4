"""A liquid drop between two frictionless plates: the axisymmetric Young-Laplace solution.

No gravity: the free surface has a constant total curvature p/T. With a contact
angle of 180 degrees the surface leaves each plate tangentially at the contact
radius a; the plates carry the pressure over the contact disc only, so the force
is F = p pi a^2. Symmetric about the mid-plane: the meridian from the contact line
(r = a, z = 0, tangent angle psi = 0) to the equator (psi = pi/2, z = h/2), by arc
length s,

    dr/ds = cos psi,  dz/ds = sin psi,  dpsi/ds = k - sin(psi) / r,   k = p / T,

and the volume V = 2 integral pi r^2 dz. Shooting: (a, k) such that the equator is
at z = h/2 and V is the drop's volume. h = D (a sphere): a = 0, k = 4/D.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve


@dataclass(frozen=True)
class Drop:
    """The drop's contact radius a, pressure p, plate force F (lengths / D0, T = 1 units)."""

    contact_radius: float
    pressure: float
    force: float
    equator_radius: float


def _shoot(a: float, k: float) -> tuple[float, float, float]:
    """(z at the equator, volume, r at the equator) from the contact line."""

    def rhs(_s, y):
        r, _z, psi, _v = y
        return [np.cos(psi), np.sin(psi), k - np.sin(psi) / r, 2 * np.pi * r * r * np.sin(psi)]

    def equator(_s, y):
        return y[2] - 0.5 * np.pi

    equator.terminal = True  # type: ignore[attr-defined]
    sol = solve_ivp(rhs, (0.0, 10.0), [a, 0.0, 0.0, 0.0], events=equator, rtol=1e-12, atol=1e-14)
    r, z, _, v = sol.y_events[0][0]
    return float(z), float(v), float(r)


def drop_between_plates(h: float, volume: float, tension: float = 1.0) -> Drop:
    """The Young-Laplace drop of ``volume`` (D0^3) between plates ``h`` (D0) apart.

    Examples
    --------
    >>> d = drop_between_plates(0.999999, np.pi / 6)  # almost the free sphere D0 = 1
    >>> round(d.pressure, 3), round(d.equator_radius, 3)
    (4.0, 0.5)
    """
    R = (3 * volume / (4 * np.pi)) ** (1 / 3)
    guess = (max(np.sqrt(max(R * R - (h / 2) ** 2, 0.0)) * 0.8, 1e-3), 2 / R)

    def residual(x):
        z, v, _ = _shoot(x[0], x[1])
        return [2 * z / h - 1, v / volume - 1]

    (a, k), _info, ok, msg = fsolve(residual, guess, full_output=True, xtol=1e-13)
    if ok != 1 or max(abs(np.asarray(residual((a, k))))) > 1e-9:
        raise RuntimeError(f"Young-Laplace shooting failed at h = {h}: {msg}")
    p = k * tension
    return Drop(float(a), float(p), float(p * np.pi * a * a), _shoot(a, k)[2])
