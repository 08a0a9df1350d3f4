"""The 3D confiner model solved end to end: symmetry, equilibrium, contact, the CLI.

The small model here (the coarse 3D preset at refinement 0.5: one core and one shell
element across the cell, gel elements of 0.5 D0, a 2 x 2 x 2 D0 gel quarter) is far
too coarse for accurate numbers (its gel faces cannot follow the contact edge: the
cell's nodes end 0.016 D0 inside the gel's faces, which validity reports); the
accuracy study against the axisymmetric model is ``studies/hex3d_vs_axisym.py``
(docs/3d.md). What is checked here holds on any mesh.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from confiner import Config, simulate
from confiner._errors import ConfigError
from confiner.cli import main
from confiner.model import build_model, solve
from tests.conftest import SMALL_3D

SMALL = SMALL_3D


@pytest.fixture(scope="module")
def solved():  # type: ignore[no-untyped-def]
    out = {}
    for symmetry in ("quarter", "half"):
        # Gaps closed to 1e-9 D0: the symmetry comparison below is then not limited by
        # the default 1e-7, within which the heights may differ (1.1e-7 D0 measured
        # with another choice of the master surface's corrections).
        updates = {**SMALL, "geometry.symmetry": symmetry, "contact.gap_tolerance": 1e-9}
        model = build_model(Config().with_updates(updates))
        out[symmetry] = (model, solve(model))
    return out


def test_quarter_and_half_models_agree(solved) -> None:  # type: ignore[no-untyped-def]
    """The quarter model (two symmetry planes) and the half model (one) give the same
    answer to the solver's tolerances (forces to 1e-9, gaps to 1e-9 D0 here): measured
    3.5e-11 in lambda_d, 3.7e-9 in the height and 5.0e-10 in the piston force."""
    (_, q), (_, h) = solved["quarter"], solved["half"]
    assert q.newton_iterations > 0 and h.newton_iterations > 0
    for key in ("lambda_d", "height", "piston_force", "volume_ratio", "contact_radius"):
        assert getattr(q, key) == pytest.approx(getattr(h, key), rel=1e-7), key
    assert q.lambda_d > 1.005  # the cell widened


def test_the_solved_state_is_in_equilibrium_with_closed_gaps(solved) -> None:  # type: ignore[no-untyped-def]
    """Vertical balance of each body: the piston's force on the gel = the cell's push on
    the gel + the glass under the gel; the gel's push on the cell = the base reaction +
    the glass under the cell. The gel-cell forces are equal and opposite (the pair's
    gradient sums to zero vertically), and the gaps are closed to
    ``contact.gap_tolerance`` (the KKT residual)."""
    model, result = solved["quarter"]
    assert result.steps, result.reason
    problem = model.problem
    u = result.steps[-1].u
    x = problem.positions(u)
    f_int = problem.internal_force(u)
    n = problem.n_dofs

    def force(pair: str) -> np.ndarray:
        out = np.zeros(n)
        for dofs, grad in model.contacts[pair].force_blocks(x):
            out += np.bincount(dofs.ravel(), weights=grad.ravel(), minlength=n)
        return out.reshape(-1, 3)

    gel_cell, cell_glass, gel_glass = force("gel-cell"), force("cell-glass"), force("gel-glass")
    scale = abs(problem.piston_force(f_int))
    assert scale > 1e-3
    # z only: the mirror images of the gel's nodes beyond the symmetry planes make the
    # pair push across those planes (their supports take it), as the model does.
    assert abs(gel_cell[:, 2].sum()) < 1e-10 * scale
    gel_nodes = np.unique(model.mesh.regions["gel"])
    cell_nodes = np.unique(model.mesh.regions["cell"])
    # The gel's hanging nodes hand their forces on to the nodes they follow (P^T).
    nodal = f_int + (gel_cell + cell_glass + gel_glass).ravel()
    total = problem.handed_on(nodal).reshape(-1, 3)[:, 2]
    # The z-reactions: the piston (gel top) and the base (cell), and free DOFs ~0.
    tol = 1e-6 * scale
    on_gel = gel_cell[gel_nodes, 2].sum()
    on_cell = gel_cell[cell_nodes, 2].sum()
    top = model.mesh.boundaries["gel_top"]
    base = model.mesh.boundaries["cell_base"]
    free_z = np.ones(len(x), dtype=bool)
    free_z[top] = free_z[base] = False
    assert np.abs(total[free_z]).max() < tol
    assert -4.0 * total[top].sum() == pytest.approx(problem.piston_force(f_int), abs=4 * tol)
    # Each body's elastic forces sum to zero, so its supports carry what touches it.
    assert on_gel + gel_glass[:, 2].sum() == pytest.approx(total[top].sum(), abs=tol)
    assert on_cell + cell_glass[:, 2].sum() == pytest.approx(total[base].sum(), abs=tol)
    assert on_cell == pytest.approx(-on_gel, abs=1e-10 * scale)
    assert problem.max_complementarity(u) <= model.config.contact.gap_tolerance


def test_pressure_mode_reaches_the_travel_of_the_same_force(solved) -> None:  # type: ignore[no-untyped-def]
    """The pressure mode in 3D (the piston a rigid body loaded by P A, the quarter
    model carrying a quarter of it): at the whole piston's pressure of the solved
    displacement-driven quarter model it ends at that model's travel and widening.
    Measured: travel 6.0e-10, lambda_d 1.6e-10 (the Newton tolerance; the half model
    1.3e-9 and 7.9e-11, not run here)."""
    _, travel_driven = solved["quarter"]
    pressure = travel_driven.piston_pressure
    assert pressure > 0
    config = Config().with_updates(
        {**SMALL, "load.mode": "pressure", "load.pressure_ratio": pressure}
    )
    result = solve(build_model(config))
    assert result.steps, result.reason
    assert result.displacement == pytest.approx(SMALL["load.displacement"], abs=1e-7)
    assert result.lambda_d == pytest.approx(travel_driven.lambda_d, abs=1e-8)
    assert result.piston_pressure == pytest.approx(pressure, rel=1e-7)
    assert result.status == travel_driven.status  # the same (coarse, invalid) state


SPHERE = {**SMALL, "geometry.cell_shape": "suspended_sphere", "contact.gap_tolerance": 1e-9}


def test_the_resting_sphere_is_the_same_in_the_quarter_half_and_whole_models() -> None:
    """The suspended sphere rests on the glass by contact alone; in the half and whole
    models its axis is held sideways and its equator's node on +x along y (the rigid
    motions no frictionless contact resists; their reactions are zero by symmetry),
    so the three models give the same answer to the solver's tolerances (measured
    1e-11 in lambda_d, 3e-11 in the height, 6e-10 in the piston force)."""
    results = {}
    for symmetry in ("quarter", "half", "none"):
        model = build_model(Config().with_updates({**SPHERE, "geometry.symmetry": symmetry}))
        results[symmetry] = solve(model)
        assert results[symmetry].steps and results[symmetry].newton_iterations > 0
    q = results["quarter"]
    assert q.lambda_d > 1.01 and q.height < 0.9  # widened and flattened (the gel gives too)
    for other in ("half", "none"):
        for key in ("lambda_d", "height", "piston_force", "volume_ratio", "contact_radius"):
            assert getattr(results[other], key) == pytest.approx(getattr(q, key), rel=1e-7), key


def test_the_resting_sphere_in_3d_against_the_axisymmetric_sphere(record) -> None:  # type: ignore[no-untyped-def]
    """The suspended sphere pressed by 0.5 D0 on the comparison's gel (3 D0 thick,
    half-width 10 D0): the coarse 3D mesh's lambda_d within 0.3 % of the axisymmetric
    default (measured -0.043 %, -0.018 % with the glass at the nodes; the default 3D
    mesh in docs/3d.md). No bonded rim
    rolls over the glass here, so the coarse mesh is closer than for the hemisphere
    (-0.46 % at E_cell/E_gel = 1); its contact points end 0.0078 D0 inside the gel
    (invalid: a coarse mesh cannot follow the contact edge)."""
    base = {"geometry.cell_shape": "suspended_sphere", "geometry.gel_height": 3.0,
            "geometry.gel_radius": 10.0}  # fmt: skip
    reference = simulate(Config().with_updates(base))
    assert reference.converged
    r = simulate(Config().with_updates(base | {"model.kinematics": "3d", "mesh.preset": "coarse"}))
    assert r.status == "converged" or r.reason.startswith("penetration"), r.reason
    assert r.displacement == pytest.approx(0.5)
    error = r.lambda_d / reference.lambda_d - 1.0
    record("3D (coarse) resting sphere against axisymmetric, E_cell/E_gel = 1",
           f"{100 * error:+.3f} %", "axisymmetric default mesh", "|error| < 0.3 %",
           "the issue's bound; measured -0.043 %")  # fmt: skip
    assert abs(error) < 0.003
    assert r.volume_ratio == pytest.approx(reference.volume_ratio, abs=1e-4)


def test_cli_simulate_3d_json(solved, capsys: pytest.CaptureFixture[str]) -> None:  # type: ignore[no-untyped-def]
    """``confiner simulate --set model.kinematics=3d ... --json`` prints the in-process
    solve's answer (an equilibrium: converged, or invalid by the penetration check on
    this coarse mesh, with exit code 1); a 2D-only option (--plot) is a usage error."""
    args = ["simulate", "--json", *[f"--set={k}={v}" for k, v in SMALL.items()]]
    code = main(args)
    data = json.loads(capsys.readouterr().out)
    assert data["config"]["model"]["kinematics"] == "3d"
    _, expected = solved["quarter"]
    assert data["status"] == expected.status and code == (0 if expected.converged else 1)
    lam = data["lambda_d"] if data["lambda_d"] is not None else data["last_converged_lambda_d"]
    assert lam == pytest.approx(expected.lambda_d, rel=1e-9)
    assert main([*args, "--plot", "x.png"]) == 2
    assert "--vtu" in capsys.readouterr().err


def test_cli_simulate_3d_writes_paraview_files(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    """``--vtu`` in 3D writes hexahedron27 cells with the 3D stress components, and the
    summary prints (no interior: its pressure is not a number, not a crash)."""
    meshio = pytest.importorskip("meshio")
    out = tmp_path / "cell3d"
    code = main(["simulate", *[f"--set={k}={v}" for k, v in SMALL.items()], "--vtu", str(out)])
    assert code in (0, 1)
    assert "lambda_d" in capsys.readouterr().out
    mesh = meshio.read(out.with_suffix(".vtu"))
    assert mesh.cells[0].type == "hexahedron27"
    assert {"displacement", "cauchy_stress_xz", "contact_pressure"} <= set(mesh.point_data)
    assert mesh.point_data["contact_pressure"].max() > 0.0


def test_elongated_cell_mesh_and_footprint_before_loading() -> None:
    """geometry.cell_aspect stretches the hemisphere into a half-ellipsoid of the same
    height, volume and footprint area; unloaded, every footprint ratio is 1."""
    from confiner.model._measure3d import footprint_3d

    for aspect in (1.5, 2.0):
        model = build_model(Config().with_updates({**SMALL, "geometry.cell_aspect": aspect}))
        mesh = model.mesh
        surface = mesh.points[mesh.boundaries["cell_surface"]]
        assert surface[:, 0].max() == pytest.approx(0.5 * np.sqrt(aspect), rel=1e-12)
        assert surface[:, 1].max() == pytest.approx(0.5 / np.sqrt(aspect), rel=1e-12)
        assert surface[:, 2].max() == pytest.approx(0.5, rel=1e-12)
        volume = 4 * model.cell.reference_volume()
        hemisphere = 4 * build_model(Config().with_updates(SMALL)).cell.reference_volume()
        assert volume == pytest.approx(hemisphere, rel=1e-12)
        ratios = footprint_3d(mesh.points, mesh.points, mesh.faces["cell_surface"], "quarter")
        assert ratios == pytest.approx(
            {"lambda_x": 1.0, "lambda_y": 1.0, "area_ratio": 1.0, "lambda_area": 1.0}, abs=1e-14
        )


def test_elongated_cell_is_refused_in_2d() -> None:
    """An elongated cell needs the 3D model: the 2D build says so with the key."""
    with pytest.raises(ConfigError, match=r"geometry\.cell_aspect"):
        build_model(Config().with_updates({"geometry.cell_aspect": 1.5}))
    with pytest.raises(ConfigError, match=r"geometry\.cell_aspect"):
        Config().with_updates({"geometry.cell_aspect": 0.5})


def test_unit_cell_of_a_square_array_in_3d() -> None:
    """geometry.cell_spacing in 3D: the quarter model is the unit cell of a square array
    (half-width spacing / 2, every side a symmetry plane); the cell widens equally along
    both axes and bulges most towards the diagonal gaps between its neighbours."""
    config = Config().with_updates(
        {k: v for k, v in SMALL.items() if k != "geometry.gel_radius"}
        | {"geometry.cell_spacing": 1.5}
    )
    model = build_model(config)
    points = model.mesh.points
    assert np.abs(points[:, :2]).max() == pytest.approx(0.75, abs=1e-12)
    dofs = np.arange(points.size).reshape(-1, 3)
    for axis in (0, 1):
        side = np.flatnonzero(np.abs(points[:, axis] - 0.75) < 1e-12)
        assert model.problem.prescribed[dofs[side, axis]].all()
        below_piston = np.setdiff1d(side, model.mesh.boundaries["gel_top"])
        assert not model.problem.prescribed[dofs[below_piston, 2]].any()
    result = solve(model)
    assert result.steps
    fp = result.footprint
    assert fp["lambda_x"] == pytest.approx(fp["lambda_y"], rel=1e-9)
    assert result.lambda_d > fp["lambda_x"] > 1.0


def test_coarse_3d_is_within_its_mesh_error_of_the_axisymmetric_model(record) -> None:
    """The fast check of 3D against axisymmetric (the full one is the slow test below
    and the study): E_cell/E_gel = 1, gel 3 D0 thick, box half-width 10 D0 against a
    cylinder of radius 10 D0. On the coarse 3D mesh at half resolution (2,100
    unknowns) lambda_d lies 1.84 % below (measured; -0.46 % on the coarse mesh, -0.09 %
    on the default one, docs/3d.md: 3D approaches from below as the mesh is refined),
    so it must lie between -2.5 % and 0."""
    base = {"cell.modulus_ratio": 1.0, "geometry.gel_height": 3.0, "geometry.gel_radius": 10.0}
    reference = simulate(Config().with_updates(base))
    assert reference.converged
    r = simulate(
        Config().with_updates(
            base | {"model.kinematics": "3d", "mesh.preset": "coarse", "mesh.refinement": 0.5}
        )
    )
    assert r.steps and r.newton_iterations > 0, r.reason
    error = r.lambda_d / reference.lambda_d - 1.0
    record("3D (coarse, half resolution) against axisymmetric, E_cell/E_gel = 1",
           f"{100 * error:+.2f} %", "axisymmetric default mesh", "-2.5 % .. 0",
           "the coarse 3D mesh's error, which shrinks under refinement (docs/3d.md)")  # fmt: skip
    assert -0.025 < error < 0.0


def test_a_spherical_cap_in_3d_is_within_its_mesh_error_of_the_axisymmetric_cap(record) -> None:  # type: ignore[no-untyped-def]
    """geometry.cell_height = 0.3 (a cap of contact angle 62 degrees), E_cell/E_gel = 1,
    the comparison's gel (3 D0 thick, half-width 10 D0). The small 3D mesh's cell is too
    stiff: its height after loading is 13.9 % above the axisymmetric cap's (measured;
    +5.1 % on the coarse mesh, +1.4 % on the default one, whose lambda_d is within
    0.013 % of the axisymmetric model's: docs/3d.md), so it must lie between 0 and
    +20 %, its cell must start with the cap's volume and end lower than it began, and
    the gel that lands beside it must not dip below the glass."""
    from confiner.mesh._cap import cap_volume

    base = {
        "cell.modulus_ratio": 1.0,
        "geometry.gel_height": 3.0,
        "geometry.gel_radius": 10.0,
        "geometry.cell_height": 0.3,
    }
    reference = simulate(Config().with_updates(base))
    assert reference.converged
    updates = base | {"model.kinematics": "3d", "mesh.preset": "coarse", "mesh.refinement": 0.5}
    model = build_model(Config().with_updates(updates))
    assert 4 * model.cell.reference_volume() == pytest.approx(cap_volume(0.3), rel=5e-3)
    r = solve(model)
    assert r.steps and r.newton_iterations > 0, r.reason
    error = r.height / reference.height - 1.0
    record("3D cap h0 = 0.3 (coarse, half resolution) against the axisymmetric cap: height",
           f"{100 * error:+.1f} %", "axisymmetric default mesh", "0 .. +20 %",
           "the small 3D mesh's stiffness, which falls under refinement (docs/3d.md)")  # fmt: skip
    assert 0.0 < error < 0.2
    assert r.height < 0.3
    # The gel lands on the glass around the cap: its fine box's faces are held at their
    # control points, so none of them dips below the glass between its nodes (measured
    # 9e-9 D0, the KKT tolerance's order; 1.35e-3 when they were held at their nodes).
    assert r.penetrations["the gel surface below the glass"] < 1e-6


def test_a_soft_cell_rolls_over_its_split_rim_in_3d(record) -> None:  # type: ignore[no-untyped-def]
    """E_cell/E_gel = 0.3 on the comparison's gel (3 D0 thick, half-width 10 D0): the
    soft cell's flank rolls onto the glass over its bonded rim, which the presets split
    so that two elements share it (``MeshSpec3D.rim_split``; with one element there the
    default mesh's rim folds before the full travel, docs/3d.md). The coarse mesh
    reaches the full travel with every element valid, its lambda_d 0.067 % above the
    axisymmetric model's (measured, the glass on the faces' control points; at the
    nodes -0.005 %; the default mesh +0.074 %, the fine +0.018 %); its band, 1 %, is the
    coarse mesh's error at E_cell/E_gel = 1 (-0.46 %) with room. Its contact points
    end 0.011 D0 inside the gel (invalid: a coarse mesh cannot follow the edge)."""
    base = {"cell.modulus_ratio": 0.3, "geometry.gel_height": 3.0, "geometry.gel_radius": 10.0}
    reference = simulate(Config().with_updates(base))
    assert reference.converged
    r = simulate(Config().with_updates(base | {"model.kinematics": "3d", "mesh.preset": "coarse"}))
    assert r.status in ("converged", "invalid") and r.steps, r.reason
    assert r.status == "converged" or r.reason.startswith("penetration"), r.reason
    assert r.min_jacobian > 0.05
    error = r.lambda_d / reference.lambda_d - 1.0
    record("3D (coarse, split rim) against axisymmetric, E_cell/E_gel = 0.3",
           f"{100 * error:+.3f} %, min J {r.min_jacobian:.2f}", "axisymmetric default mesh",
           "|error| < 1 %", "the coarse mesh's error at E_cell/E_gel = 1 is -0.46 %")  # fmt: skip
    assert abs(error) < 0.01


@pytest.mark.slow
def test_3d_approaches_the_axisymmetric_model_as_the_mesh_is_refined() -> None:
    """E_cell/E_gel = 1, gel 3 D0 thick, box half-width 10 D0 against a cylinder of
    radius 10 D0 (11.28 D0, the box's area, changes 2D lambda_d by 1e-4): the 3D
    lambda_d rises towards the 2D one as both element sizes halve (measured with the
    transition layout -1.84 % at refinement 0.5, whose one-element shell has no split
    rim, -0.46 % on the coarse mesh, -0.57 % before its rim was split; the tensor
    layout's -2.52 %, -0.56 %, -0.34 % on the default mesh, docs/3d.md; the default mesh
    is a 10-min solve, left to the study)."""
    base = {
        "cell.modulus_ratio": 1.0,
        "geometry.gel_height": 3.0,
        "geometry.gel_radius": 10.0,
    }
    reference = simulate(Config().with_updates(base))
    assert reference.converged
    errors = []
    for refinement in (0.5, 1.0):
        r = simulate(
            Config().with_updates(
                {**base, "model.kinematics": "3d", "mesh.preset": "coarse",
                 "mesh.refinement": refinement}
            )
        )  # fmt: skip
        assert r.steps and r.newton_iterations > 0, r.reason
        errors.append(r.lambda_d / reference.lambda_d - 1.0)
    assert errors[0] < errors[1] < 0.0
    assert abs(errors[1]) < 0.007


@pytest.mark.slow
def test_the_acceptance_command_is_valid_and_within_the_axisymmetric_model(record) -> None:  # type: ignore[no-untyped-def]
    """Issue 17's acceptance: ``confiner simulate --set model.kinematics=3d --set
    cell.modulus_ratio=1`` (the seed's gel, the default 3D mesh with its split rim,
    74,008 unknowns; ~8 min) converges, passes every validity check and lies within
    0.3 % of the axisymmetric default. Measured: -0.097 %, deepest penetration 9.48e-4
    D0 (bound 1e-3: the margin is 5 %, docs/3d.md; before the rim split -0.196 %)."""
    reference = simulate(Config().with_updates({"cell.modulus_ratio": 1.0}))
    assert reference.converged
    r = simulate(Config().with_updates({"model.kinematics": "3d", "cell.modulus_ratio": 1.0}))
    assert r.converged, r.reason
    error = r.lambda_d / reference.lambda_d - 1.0
    record("3D acceptance: the default 3D mesh on the seed's gel against axisymmetric, ratio 1",
           f"{100 * error:+.3f} % (penetration {r.max_penetration:.2e} D0)",
           "axisymmetric default mesh", "0.3 %", "the 3D mesh's error, from below")  # fmt: skip
    assert abs(error) < 0.003


def test_a_neighbouring_cell_shields_its_side() -> None:
    """geometry.neighbour_distance: the half model with the mid-plane x = distance / 2 a
    symmetry plane. The gel runs from x = -L to the mid-plane, whose nodes are held in
    x; the cell is no longer symmetric about x = 0 (it reaches differently towards and
    away from its neighbour). How much a neighbour changes the widening is the
    study's (studies/hex3d_neighbours.py, docs/3d.md): this one-element cell is far
    too coarse for it. The limit is exact: with the neighbour at twice the box's
    half-width and roller sides, the mid-plane is the box's side and the model is the
    isolated cell's (the same mesh, mirrored), to the solver's tolerance."""
    config = Config().with_updates(
        SMALL | {"geometry.symmetry": "half", "geometry.neighbour_distance": 1.5}
    )
    model = build_model(config)
    points = model.mesh.points
    assert points[:, 0].min() == pytest.approx(-2.0) and points[:, 0].max() == pytest.approx(0.75)
    plane = model.mesh.boundaries["gel_neighbour_plane"]
    assert len(plane) and np.allclose(points[plane, 0], 0.75)
    dofs = np.arange(points.size).reshape(-1, 3)
    assert model.problem.prescribed[dofs[plane, 0]].all()
    result = solve(model)
    assert result.steps, result.reason
    fp = result.footprint
    assert fp["lambda_plus_x"] > 1.0 and fp["lambda_minus_x"] > 1.0
    assert abs(fp["lambda_plus_x"] - fp["lambda_minus_x"]) > 1e-5
    rollers = SMALL | {"geometry.lateral": "roller", "mesh.gel_layout": "tensor"}
    far = solve(
        build_model(
            Config().with_updates(
                rollers | {"geometry.symmetry": "half", "geometry.neighbour_distance": 4.0}
            )
        )
    )
    alone = solve(build_model(Config().with_updates(rollers)))
    assert far.steps and alone.steps
    for key in ("lambda_plus_x", "lambda_minus_x"):
        assert far.footprint[key] == pytest.approx(alone.footprint["lambda_x"], rel=1e-7)
    assert far.footprint["lambda_y"] == pytest.approx(alone.footprint["lambda_y"], rel=1e-7)
    assert far.piston_force == pytest.approx(alone.piston_force, rel=1e-6)


def test_a_neighbour_needs_the_half_model_and_3d() -> None:
    with pytest.raises(ConfigError, match=r"geometry\.symmetry = 'half'"):
        Config().with_updates({"geometry.neighbour_distance": 2.0})
    with pytest.raises(ConfigError, match=r"model\.kinematics = '3d'"):
        build_model(
            Config().with_updates({"geometry.symmetry": "half", "geometry.neighbour_distance": 2.0})
        )
    with pytest.raises(ConfigError, match="outside"):
        Config().with_updates({"geometry.symmetry": "half", "geometry.neighbour_distance": 1.0})
