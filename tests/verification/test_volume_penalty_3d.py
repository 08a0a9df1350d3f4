"""The volume penalty (seed eq. 32-33) in 3D: a homogeneous block against the closed
form, the derivatives through the nested gel's hanging nodes, and the 3D model against
the axisymmetric one.

The block: [0, 1]^3 of compressible neo-Hooke (E = 1, nu = 0.3) on a distorted hex27
mesh, stretched to s = 0.7 along z (symmetry planes x = 0, y = 0, z = 0, free sides),
with (p / 2) E V0 (V/V0 - 1)^2 on the volume its closed boundary encloses. The exact
field is homogeneous, F = diag(a, a, s), with a the root of the homogeneous energy's
derivative P_xx + p E (J - 1) a s = 0 (J = a^2 s); it lies in the hex27 space, so the
error is round-off.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import brentq

from confiner import Config
from confiner.fem import HEX27, Region, SolidBody, ThreeD
from confiner.fem._enclosed_volume_3d import EnclosedVolume3D, closed_boundary_faces
from confiner.fem._hex27 import FACE_NODES
from confiner.fem._volume_penalty import VolumePenalty
from confiner.materials import NeoHooke
from confiner.model import Problem, build_model, solve
from confiner.solver import NewtonSettings, SteppingSettings, SuperLUSolver, ramp
from confiner.solver._low_rank import LowRankSolver, LowRankTangent

from ..unit.test_hex27 import distorted_cube
from .test_hanging_patch_3d import (
    HEIGHT,
    WIDTH,
    assert_derivatives_match_central_differences,
    pressed_box,
)
from .test_patch_3d import uniaxial_supports

NU, STRETCH = 0.3, 0.7
PENALTIES = (1.0, 10.0, 100.0, 1000.0)
TOL = 1e-8  # round-off, as the patch tests (verification.md 5.1)
NEWTON = NewtonSettings(residual_rtol=1e-12, residual_atol=1e-13, increment_atol=1e-12)


def _lateral_stretch(p: float) -> float:
    law = NeoHooke.from_youngs(1.0, NU)

    def derivative(a: float) -> float:
        P = law.stress(np.diag([a, a, STRETCH])[None])[0]
        return float(P[0, 0] + p * (a * a * STRETCH - 1.0) * a * STRETCH)

    return float(brentq(derivative, 1.0, 2.0, xtol=1e-15, rtol=1e-15))


def test_homogeneous_block_with_penalty_matches_the_closed_form(record) -> None:  # type: ignore[no-untyped-def]
    points, cells = distorted_cube(n=2, seed=8)
    x, y, z = points.T
    prescribed, values = uniaxial_supports(points, STRETCH)
    faces = closed_boundary_faces(cells[:, FACE_NODES].reshape(-1, 9))
    worst, strains = 0.0, []
    for p in PENALTIES:
        body = SolidBody(Region(points, cells, HEX27), ThreeD(), NeoHooke.from_youngs(1.0, NU))
        term = VolumePenalty(EnclosedVolume3D(points, faces), p, 1.0, "block")
        problem = Problem(points, [body], [], prescribed, values,
                          loaded_dofs=np.array([], dtype=int), terms=[term])  # fmt: skip
        assert isinstance(problem.tangent(np.zeros(problem.n_dofs)), LowRankTangent)
        result = ramp(problem, 1.0, LowRankSolver(SuperLUSolver()), NEWTON,
                      SteppingSettings(initial_step=0.25))  # fmt: skip
        assert result.converged, result.reason
        u = problem.displacement(result.q, 1.0)
        a = _lateral_stretch(p)
        exact = np.column_stack([(a - 1.0) * x, (a - 1.0) * y, (STRETCH - 1.0) * z])
        worst = max(worst, float(np.abs(u - exact.ravel()).max()))
        J = a * a * STRETCH
        assert term.volume_ratio(u) == pytest.approx(J, abs=1e-10)
        strains.append(1.0 - J)
    slope = np.polyfit(np.log(PENALTIES[1:]), np.log(strains[1:]), 1)[0]
    record(
        "volume penalty, homogeneous hex27 block (nu 0.3, s 0.7), 3D: max |u - u_exact|; "
        "1 - V/V0 at p = 1, 10, 100, 1000",
        f"{worst:.1e}; " + ", ".join(f"{s:.3g}" for s in strains) + f" (slope {slope:.3f})",
        "lateral stretch from the homogeneous energy's 1D root",
        "1e-8; log-log slope -1 +- 0.05 over p = 10 to 1000",
        "the exact field is in the hex27 space: round-off",
    )
    assert worst < TOL
    assert abs(slope + 1.0) < 0.05
    assert all(later < earlier for earlier, later in itertools.pairwise(strains))


def test_penalised_gradient_and_tangent_through_the_hanging_nodes() -> None:
    """The nested gel box (hanging nodes) with the penalty on its closed boundary,
    bottom fixed, top pressed and sheared, at a finite deformation with a random
    perturbation: the constrained gradient P^T g and the tangent P^T K P plus the
    penalty's rank-one part against central differences of the energy and gradient."""
    _, problem, q, rng = pressed_box(penalty=50.0)
    (term,) = problem.terms
    assert term.reference_volume == pytest.approx(HEIGHT * WIDTH**2, rel=1e-13)
    u = problem.displacement(q, 1.0)
    assert abs(term.volume_ratio(u) - 1.0) > 1e-3
    assert isinstance(problem.tangent(u), LowRankTangent)
    assert_derivatives_match_central_differences(problem, q, rng)


SMALL = {
    "mesh.preset": "coarse",
    "mesh.refinement": 0.5,
    "geometry.gel_height": 2.0,
    "geometry.gel_radius": 2.0,
    "load.displacement": 0.2,
}


def test_the_3d_penalty_holds_the_volume_as_the_axisymmetric_one(record) -> None:  # type: ignore[no-untyped-def]
    """The small 3D model (as in test_simulate_3d) and the axisymmetric default mesh,
    nu = 0.49, with and without cell.volume_penalty = 100 (gel 10): the penalised 3D
    cell keeps V/V0 within 1e-3 of 1 as the axisymmetric one does, its boundary and
    Gauss-point volumes agree, and the penalty widens both cells by the same share of
    lambda_d - 1 to within the small 3D mesh's own error (its lambda_d - 1 is 9 % below
    the axisymmetric model's)."""
    out = {}
    for kinematics, mesh in (("3d", {}), ("axisymmetric", {"mesh.preset": "default"})):
        for p in (0.0, 100.0):
            updates = {**SMALL, **mesh, "model.kinematics": kinematics}
            updates |= {"cell.volume_penalty": p, "gel.volume_penalty": p / 10}
            if kinematics != "3d":
                del updates["mesh.refinement"]
            model = build_model(Config().with_updates(updates))
            result = solve(model)
            assert result.steps, result.reason
            out[kinematics, p] = result
            if p:
                u = result.steps[-1].u
                for term in model.problem.terms:
                    body = model.bodies[term.name]
                    gauss = body.volume(u) / body.reference_volume()
                    assert term.volume_ratio(u) == pytest.approx(gauss, abs=1e-10)
    effect = {
        k: (out[k, 100.0].lambda_d - out[k, 0.0].lambda_d) / (out[k, 0.0].lambda_d - 1.0)
        for k in ("3d", "axisymmetric")
    }
    record(
        "volume penalty 100 (gel 10), nu 0.49: V/V0 of the cell and the widening it adds, "
        "3D small model against axisymmetric",
        f"3D V/V0 {out['3d', 100.0].volume_ratio:.5f} (p = 0: {out['3d', 0.0].volume_ratio:.5f}), "
        f"axisymmetric {out['axisymmetric', 100.0].volume_ratio:.5f}; lambda_d - 1 "
        f"+{100 * effect['3d']:.2f} % (3D) against +{100 * effect['axisymmetric']:.2f} %",
        "the axisymmetric model with the same penalty",
        "|V/V0 - 1| < 1e-3; the widening's share within 15 %",
        "the small 3D mesh's lambda_d - 1 is 9 % below the axisymmetric one",
    )
    for k in ("3d", "axisymmetric"):
        assert abs(out[k, 100.0].volume_ratio - 1.0) < 1e-3
        assert abs(out[k, 0.0].volume_ratio - 1.0) > 4e-3
        assert effect[k] > 0.0
    assert effect["3d"] == pytest.approx(effect["axisymmetric"], rel=0.15)
