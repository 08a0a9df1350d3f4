"""Patch tests with the Mooney-Rivlin and Ogden laws (verification.md 1, 5.1, 11).

The full nonlinear FE problem on a distorted quad9 mesh must reproduce the
homogeneous states exactly (the field is in the quad9 space): round-off, 1e-8.
The lateral stretch comes from the principal-stretch form of each law
(tests/unit/test_material_laws.py), not from the FE code.
"""

import numpy as np
import pytest
from scipy.optimize import brentq

from confiner.fem import Axisymmetric, PlaneStrain
from confiner.materials import MooneyRivlin, Ogden

from ..unit.test_material_laws import _kirchhoff_principal
from ._patch import distorted_block, solve_patch
from .test_patch_tests import TOL, _boundary

LAWS = {
    "mooney_rivlin_0.5": MooneyRivlin.from_youngs(1.0, 0.45, 0.5),
    "ogden_alpha_5": Ogden.from_youngs(1.0, 0.45, (5.0,), (1.0,)),
    "ogden_3_terms": Ogden.from_youngs(1.0, 0.45, (1.3, 5.0, -2.0), (0.4, 0.4, 0.2)),
}


@pytest.mark.parametrize("name", list(LAWS))
@pytest.mark.parametrize("kin", [Axisymmetric(), PlaneStrain()], ids=lambda k: k.name)
def test_uniaxial_stress_with_a_free_side(kin, name, record) -> None:
    law, s = LAWS[name], 0.7
    if kin.name == "axisymmetric":  # (r, z, theta) = (a, s, a)

        def lateral(x: float) -> float:
            return _kirchhoff_principal(law, np.array([x, x, s]))[0]
    else:  # plane strain (a, s, 1)

        def lateral(x: float) -> float:
            return _kirchhoff_principal(law, np.array([x, s, 1.0]))[0]

    a = brentq(lateral, 0.5, 2.0, xtol=1e-15, rtol=1e-15)
    points, cells = distorted_block(seed=1)
    x, y = points[:, 0], points[:, 1]
    top, bottom, axis = np.abs(y - 1.0) < 1e-12, np.abs(y) < 1e-12, np.abs(x) < 1e-12
    prescribed = np.zeros(2 * len(points), dtype=bool)
    prescribed[0::2] = axis
    prescribed[1::2] = top | bottom
    values = np.zeros(2 * len(points))
    values[1::2] = np.where(top, s - 1.0, 0.0)
    u, body = solve_patch(points, cells, kin, 0.45, prescribed, values, material=law)
    exact = np.column_stack([(a - 1.0) * x, (s - 1.0) * y]).ravel()
    err = np.abs(u - exact).max()
    P = body.material.stress(body.deformation_gradient(u))
    record(f"patch, uniaxial stress, free side, {name}, {kin.name}, s {s}", f"u {err:.1e}",
           "u = ((a - 1) r, (s - 1) z), a from the principal-stretch form", "1e-8",
           "round-off")  # fmt: skip
    assert err < TOL
    assert np.abs(P[..., 0, 0]).max() < 1e-9


@pytest.mark.parametrize("name", list(LAWS))
def test_simple_shear_plane_strain(name) -> None:
    law, gamma = LAWS[name], 0.4
    points, cells = distorted_block(seed=2)
    exact = np.column_stack([gamma * points[:, 1], np.zeros(len(points))]).ravel()
    prescribed = np.repeat(_boundary(points), 2)
    u, body = solve_patch(points, cells, PlaneStrain(), 0.45, prescribed, exact, material=law)
    assert np.abs(u - exact).max() < TOL
    F = body.deformation_gradient(u)
    expected = law.stress(np.array([[1.0, gamma, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))
    assert np.abs(body.material.stress(F) - expected).max() < TOL
