"""The Young-Laplace drop between frictionless plates (the reference for a cortex-shell
drop, ``tests/verification/_drop.py``): its sphere limit and its force balance.

The plate force p pi a^2 must equal what crosses the mid-plane: the pressure on the
equatorial disc less the tension on its rim, p pi R_eq^2 - 2 pi R_eq T (an
independent check of the shooting, which never uses it).
"""

from __future__ import annotations

import numpy as np
import pytest

from tests.verification._drop import drop_between_plates


def test_a_drop_between_plates_one_diameter_apart_is_the_free_sphere() -> None:
    drop = drop_between_plates(1.0 - 1e-6, np.pi / 6)
    assert drop.pressure == pytest.approx(4.0, rel=1e-5)  # 2T/R, R = 1/2
    assert drop.equator_radius == pytest.approx(0.5, rel=1e-6)
    assert drop.contact_radius < 1e-2


@pytest.mark.parametrize("h", [0.8, 0.7, 0.6, 0.5])
def test_the_plate_force_balances_the_mid_plane(h: float) -> None:
    T = 0.3
    drop = drop_between_plates(h, np.pi / 6, T)
    mid_plane = drop.pressure * np.pi * drop.equator_radius**2 - 2 * np.pi * drop.equator_radius * T
    assert drop.force == pytest.approx(mid_plane, rel=1e-8)
    assert drop.contact_radius > 0.0 and drop.equator_radius > 0.5
