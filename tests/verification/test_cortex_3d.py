"""The cortex-shell cell in 3D: the homogeneous limit, and the fluid interior.

A cortex with the interior's law and modulus is the homogeneous cell: on the same
mesh (the cortex mesh as one region) the 3D answers agree to round-off; against the
plain 3D mesh they differ by the mesh difference (the layer's thin elements and the
interior's scaled O-grid), measured here. The comparison with the axisymmetric
cortex-shell cell at the default cortex is in docs/3d.md and the fast test below.
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner import Config, simulate
from confiner.fem import HEX27, Region, SolidBody
from confiner.materials import law_from_settings
from confiner.mesh import ConfinerMesh3D
from confiner.model import Model, build_model, solve
from confiner.model._build3d import SYMMETRY_FACTOR, confiner_supports_3d
from tests.conftest import SMALL_3D

SMALL = SMALL_3D
SHELL = {"cell.model": "cortex_shell", "cell.cortex_modulus_ratio": 1.0}


def _merged(model: Model) -> Model:
    """The same mesh and laws with the cortex and the interior as one ``cell`` body."""
    mesh = model.mesh
    assert isinstance(mesh, ConfinerMesh3D)
    cells = np.concatenate([mesh.regions["cortex"], mesh.regions["interior"]])
    merged = ConfinerMesh3D(
        mesh.points,
        {"cell": cells, "gel": mesh.regions["gel"]},
        dict(mesh.boundaries),
        dict(mesh.faces),
        mesh.symmetry,
        mesh.hanging,
        mesh.gel_layout,
    )
    config = model.config
    cell = SolidBody(
        Region(mesh.points, cells, HEX27, name="cell"),
        model.kinematics,
        law_from_settings(config.modulus_ratio, config.cell),
    )
    out = Model.assemble(
        config,
        merged,
        model.kinematics,
        {"cell": cell, "gel": model.bodies["gel"]},
        model.contacts,
        confiner_supports_3d(merged, config.geometry.cell_base),
        [],
        constraints=model.problem.constraints,
    )
    out.problem.force_scale = SYMMETRY_FACTOR[mesh.symmetry]
    return out


#: The cell shapes a 3D cortex is laid on, with the small model's measured mesh
#: difference (the cortex mesh against the plain mesh: lambda_d, piston force).
CORTEX_SHAPES = {
    "hemisphere": {},
    "cap": {"geometry.cell_height": 0.35},
    "elongated": {"geometry.cell_aspect": 2.0},
}


@pytest.mark.parametrize("shape", sorted(CORTEX_SHAPES))
def test_a_3d_cortex_of_the_interiors_law_is_the_homogeneous_cell(record, shape: str) -> None:  # type: ignore[no-untyped-def]
    """On the hemisphere, a cap (h0 = 0.35) and the elongated cell (aspect 2): the
    cortex-shell cell of one law is the homogeneous cell, to round-off on its own mesh
    and within the mesh difference on the plain one (lambda_d within 3e-3, the
    piston force within 1 %: measured at most 9e-4 and 0.36 %; the lambdas along both
    axes and the projected area of the elongated cell within 3e-3)."""
    extra = CORTEX_SHAPES[shape]
    config = Config().with_updates({**SMALL, **SHELL, **extra})
    shell = solve(build_model(config))
    same_mesh = solve(_merged(build_model(config)))
    plain = simulate(Config().with_updates({**SMALL, **extra}))
    for r in (shell, same_mesh, plain):
        assert r.steps and r.newton_iterations > 0, r.reason
    split = abs(shell.lambda_d / same_mesh.lambda_d - 1)
    mesh_difference = shell.lambda_d / plain.lambda_d - 1
    force_difference = shell.piston_force / plain.piston_force - 1
    record(
        f"3D cortex shell ({shape}) with the interior's law vs one body on the same mesh",
        f"{split:.1e}",
        "homogeneous, same mesh",
        "1e-9",
        "the same equations, assembled in two bodies",
    )
    record(
        f"3D cortex shell ({shape}) with the interior's law vs the plain 3D mesh",
        f"lambda_d {mesh_difference:+.1e}, force {force_difference:+.1e}",
        "homogeneous 3D, the same preset",
        "3e-3, 1e-2",
        "mesh difference (the small 3D model: coarse at refinement 0.5)",
    )
    assert split < 1e-9
    assert shell.piston_force == pytest.approx(same_mesh.piston_force, rel=1e-8)
    assert abs(mesh_difference) < 3e-3
    assert abs(force_difference) < 1e-2
    for key in ("lambda_x", "lambda_y", "lambda_area"):
        assert shell.footprint[key] == pytest.approx(plain.footprint[key], rel=3e-3)
    assert np.isfinite(shell.interior_pressure) and np.isnan(plain.interior_pressure)


def _free_octant(thickness: float, tension: float):  # type: ignore[no-untyped-def]
    """An eighth of a free sphere with a cortex: the quarter hemisphere held only on its
    three symmetry planes (x = 0, y = 0 and the equator z = 0, normal displacements 0),
    one law (neo-Hooke, nu = 0.49) in both regions, the tension T on its surface."""
    from confiner.fem import ThreeD
    from confiner.fem._surface_tension_3d import SurfaceTension3D
    from confiner.materials import NeoHooke
    from confiner.mesh import MeshSpec3D, build_confiner_mesh_3d
    from confiner.model import Problem

    spec = MeshSpec3D(cell_core=2, cell_shell=2, gel_size=0.5, rim_split=True)
    mesh = build_confiner_mesh_3d(
        spec, gel_height=1.0, gel_half_width=1.0, cortex_thickness=thickness
    )
    cell = np.unique(np.concatenate([mesh.regions["cortex"], mesh.regions["interior"]]))
    points = mesh.points
    law = NeoHooke.from_youngs(1.0, 0.49)
    bodies = [
        SolidBody(Region(points, mesh.regions[name], HEX27, name=name), ThreeD(), law, name=name)
        for name in ("cortex", "interior")
    ]
    term = SurfaceTension3D(points, mesh.faces["cell_surface"], tension, name="cortex tension")
    n = len(points)
    prescribed = np.ones((n, 3), dtype=bool)
    prescribed[cell] = False
    for axis in range(3):
        prescribed[np.abs(points[:, axis]) < 1e-12, axis] = True
    problem = Problem(
        points, bodies, [], prescribed.ravel(), np.zeros(3 * n), np.zeros(0, np.int64),
        terms=[term],
    )  # fmt: skip
    return mesh, problem, bodies, term


def test_tension_pressurises_a_free_3d_sphere_by_laplaces_law(record) -> None:  # type: ignore[no-untyped-def]
    """The 3D form of the 2D check (tests/verification/test_cortex_shell.py): the free
    sphere with the surface energy T A(u) stays round and its interior carries the
    uniform pressure 2T/R (R its current radius), measured as the interior's mean
    pressure (the virial of its nodal forces). The quad9 faces' area on this mesh is
    good to 6.5e-5 (tests/unit/test_surface_tension_3d.py); the pressure, measured
    4.0e-5 from Laplace (3.6e-5 at T = 0.2), is held to 2e-4; the surface nodes' radii
    spread by 2.7e-4 R (the O-grid's faces are not all alike), held to 1e-3."""
    from confiner.model._cortex import interior_pressure
    from confiner.solver import NewtonSettings, make_linear_solver
    from confiner.solver._low_rank import LowRankSolver
    from confiner.solver._newton import newton_solve

    T = 0.05
    mesh, problem, bodies, term = _free_octant(0.013, T)
    settings = NewtonSettings(residual_rtol=1e-11, residual_atol=1e-13, increment_atol=1e-10)
    result = newton_solve(
        problem,
        np.zeros(problem.n_free),
        0.0,
        LowRankSolver(make_linear_solver("superlu")),
        settings,
    )
    assert result.converged, result.reason
    u = problem.displacement(result.q, 0.0)
    x = mesh.points + u.reshape(-1, 3)
    radii = np.linalg.norm(x[mesh.boundaries["cell_surface"]], axis=1)
    R = float(np.mean(radii))
    assert R < 0.5  # it shrank: the interior is compressible (nu = 0.49)
    roundness = (radii.max() - radii.min()) / R
    p = interior_pressure({"interior": bodies[1]}, [term], mesh.points, u)
    error = abs(p / (2 * T / R) - 1)
    record(
        "3D cortex tension: free sphere's interior pressure vs 2T/R (2 / 2 mesh)",
        f"{error:.1e}, roundness {roundness:.1e}",
        "Laplace 2T/R",
        "2e-4",
        "quad9 faces' area to 6.5e-5 on this mesh",
    )
    assert roundness < 1e-3
    assert error < 2e-4


def test_a_3d_fluid_interior_resists_a_fast_ramp_more_than_a_slow_one(record) -> None:  # type: ignore[no-untyped-def]
    """The 3D form of the 2D check: the same travel in 0.1 t_s and in 100 t_s; the
    viscous interior (eta = 0.04) makes the fast ramp's piston force larger, the slow
    one is the near-inviscid limit, and the interior keeps its volume either way (the
    volume penalty on its closed boundary). Measured on the small 3D model: 0.109 /
    0.068 (1.59), volume ratios 1 + 4e-6 and 1 + 1.8e-4, interior pressures 0.114 and
    0.106 E_gel."""
    from confiner.solver import PistonProgram

    config = Config().with_updates(
        {**SMALL, "cell.model": "cortex_shell", "cell.interior": "fluid"}
    )
    results = {}
    for duration in (0.1, 100.0):
        program = PistonProgram((0.0, duration), (0.0, 0.2))
        results[duration] = solve(build_model(config), program=program)
        assert results[duration].steps and results[duration].newton_iterations > 0
        assert results[duration].displacement == pytest.approx(0.2)
    fast, slow = results[0.1], results[100.0]
    record(
        "3D cortex shell, fluid interior: piston force, ramp in 0.1 t_s over 100 t_s",
        f"{fast.piston_force / slow.piston_force:.3f}",
        "> 1 (viscous resistance)",
        "> 1.01",
        "eta / (E_gel t_s) = 0.04 against the cortex's E = 10",
    )
    assert fast.piston_force > 1.01 * slow.piston_force
    for r in (fast, slow):
        assert abs(r.volume_ratio - 1.0) < 1e-3
        assert r.interior_pressure > 0.0


COMPARISON_GEL = {"geometry.gel_height": 3.0, "geometry.gel_radius": 10.0}


def test_the_cortex_shell_sphere_in_3d_against_the_axisymmetric_one(record) -> None:  # type: ignore[no-untyped-def]
    """The default cortex (E/E_gel = 10, 0.013 D0, a solid interior of E_cell/E_gel = 1)
    on the resting sphere, pressed by 0.5 D0 on the comparison's gel: the coarse 3D mesh
    against the axisymmetric default, lambda_d within 0.3 % (measured +0.017 %) and the
    interior's pressure within 1 % (measured -0.60 %; 0.0961 E_gel). The cortex on the
    hemisphere, whose bonded foot the coarse mesh resolves worse, is the slow test
    below and docs/3d.md."""
    base = {"cell.model": "cortex_shell", "geometry.cell_shape": "suspended_sphere",
            **COMPARISON_GEL}  # fmt: skip
    reference = simulate(Config().with_updates(base))
    assert reference.converged
    r = simulate(Config().with_updates(base | {"model.kinematics": "3d", "mesh.preset": "coarse"}))
    assert r.status == "converged" or r.reason.startswith("penetration"), r.reason
    assert r.displacement == pytest.approx(0.5)
    error = r.lambda_d / reference.lambda_d - 1.0
    pressure = r.interior_pressure / reference.interior_pressure - 1.0
    record("3D (coarse) cortex-shell sphere against axisymmetric",
           f"lambda_d {100 * error:+.3f} %, interior pressure {100 * pressure:+.2f} %",
           "axisymmetric default mesh", "0.3 % and 1 %",
           "the issue's bound; the pressure is a mean over the coarse interior")  # fmt: skip
    assert abs(error) < 0.003
    assert abs(pressure) < 0.01


@pytest.mark.slow
def test_the_3d_cortex_on_the_hemisphere_approaches_the_axisymmetric_one() -> None:
    """The default cortex on the bonded hemisphere, the comparison's gel, 0.5 D0: the 3D
    lambda_d rises towards the axisymmetric one (at the same mesh.refinement) as the
    mesh is refined, -1.16 % on the coarse mesh, -0.57 % at refinement 1.5 (~3 min);
    the default mesh, +0.12 % and valid, is a 25-min solve left to the study
    (studies/hex3d_cortex_sphere.py, docs/3d.md)."""
    base = {"cell.model": "cortex_shell", **COMPARISON_GEL}
    errors = []
    for refinement in (1.0, 1.5):
        updates = {**base, "mesh.refinement": refinement}
        reference = simulate(Config().with_updates(updates))
        assert reference.converged
        r = simulate(
            Config().with_updates({**updates, "model.kinematics": "3d", "mesh.preset": "coarse"})
        )
        assert r.steps and r.displacement == pytest.approx(0.5), r.reason
        errors.append(r.lambda_d / reference.lambda_d - 1.0)
    assert errors[0] < errors[1] < 0.0
    assert abs(errors[1]) < 0.007
