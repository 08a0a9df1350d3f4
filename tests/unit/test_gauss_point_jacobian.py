"""The validity check sees J at the Gauss points, not only at the 5x5 samples."""

import numpy as np
import pytest

from confiner.fem import Region, SolidBody
from confiner.fem._kinematics import Axisymmetric, PlaneStrain
from confiner.fem._quad9 import NODE_XI
from confiner.materials import NeoHooke
from confiner.model._problem import Problem

# A displacement of the reference square [-1, 1]^2 (found by a random search) that
# keeps J > 0.029 at all 25 samples but folds the element at a Gauss point (J = -0.19).
FOLDED_BETWEEN_SAMPLES = np.array(
    [-0.147, 0.276, -0.023, 0.239, -0.206, 0.018, -0.04, 0.068, -0.394,
     -0.301, -0.162, 1.282, 0.509, 0.051, 0.3, -0.312, 0.067, -0.679]
)  # fmt: skip


def _element() -> tuple[SolidBody, Problem]:
    points = NODE_XI.astype(float)
    body = SolidBody(
        Region(points, np.arange(9)[None]), PlaneStrain(), NeoHooke.from_youngs(1.0, 0.3)
    )
    prescribed = np.zeros(18, dtype=bool)
    prescribed[:2] = True
    problem = Problem(points, [body], [], prescribed, np.zeros(18), np.array([1]))
    return body, problem


def test_gauss_point_jacobian_is_det_f() -> None:
    body, _ = _element()
    u = 0.1 * np.sin(np.arange(18.0))
    F = body.deformation_gradient(u)
    assert np.allclose(body.jacobian_at_gauss_points(u), np.linalg.det(F), rtol=1e-13)


def test_a_fold_between_the_samples_is_caught() -> None:
    body, problem = _element()
    u = FOLDED_BETWEEN_SAMPLES
    assert body.jacobian_at_samples(u).min() > 0.02  # the samples alone pass it
    assert body.jacobian_at_gauss_points(u).min() < -0.1
    assert problem.min_jacobian(u) < -0.1
    assert not np.isfinite(body.energy(u))  # the energy there is +inf, as it must be


def test_axisymmetric_sample_jacobian_on_the_axis_is_the_volume_ratio() -> None:
    """On the axis r/R is 0/0: the hoop stretch there is its limit dr/dR. Under a
    homogeneous stretch (r = a R, z = s Z) J = a^2 s at every sample, axis included."""
    xs = np.linspace(0.0, 1.0, 5)
    X, Y = np.meshgrid(xs, xs, indexing="ij")
    points = np.column_stack([X.ravel(), Y.ravel()])
    n = np.arange(25).reshape(5, 5)
    cells = np.array([[n[i, j], n[i + 2, j], n[i + 2, j + 2], n[i, j + 2], n[i + 1, j],
                       n[i + 2, j + 1], n[i + 1, j + 2], n[i, j + 1], n[i + 1, j + 1]]
                      for i in (0, 2) for j in (0, 2)])  # fmt: skip
    points[:, 0] **= 1.3  # graded radially: the mapping is not affine
    a, s = 1.4, 0.6
    u = np.column_stack([(a - 1.0) * points[:, 0], (s - 1.0) * points[:, 1]]).ravel()
    for compiled in (False, True):
        body = SolidBody(Region(points, cells), Axisymmetric(), NeoHooke.from_youngs(1.0, 0.45))
        if not compiled:
            body._compiled = None
        elif not body.compiled:
            continue  # numba not installed
        J = body.jacobian_at_samples(u)
        assert np.allclose(J, a * a * s, rtol=1e-12)
        assert body.min_jacobian(u) == pytest.approx(a * a * s, rel=1e-12)
