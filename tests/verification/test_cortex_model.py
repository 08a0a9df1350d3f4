"""The cortex-shell cell in the confiner model: the homogeneous limit, and valid solves.

A cortex with the interior's law and modulus is the homogeneous cell: on the same
mesh (the cortex mesh as one region) the answers agree to round-off; against
today's homogeneous mesh they differ by the mesh difference (the cortex layer's
elements and the interior's mapped O-grid), measured here.
"""

from __future__ import annotations

import numpy as np
import pytest

from confiner import simulate
from confiner.fem import Region, SolidBody
from confiner.materials import law_from_settings
from confiner.mesh import ConfinerMesh
from confiner.model import Model, build_model, solve
from tests.conftest import small_config

SHELL = {"cell.model": "cortex_shell", "cell.cortex_modulus_ratio": 1.0}


def _merged(model: Model) -> Model:
    """The same mesh and laws with the cortex and the interior as one ``cell`` body."""
    mesh = model.mesh
    cells = np.concatenate([mesh.regions["cortex"], mesh.regions["interior"]])
    merged = ConfinerMesh(
        mesh.points, {"cell": cells, "gel": mesh.regions["gel"]}, dict(mesh.boundaries)
    )
    config = model.config
    cell = SolidBody(
        Region(mesh.points, cells, name="cell"),
        model.kinematics,
        law_from_settings(config.modulus_ratio, config.cell),
    )
    bodies = {"cell": cell, "gel": model.bodies["gel"]}
    return Model.assemble(
        config, merged, model.kinematics, bodies, model.contacts, _supports(model), []
    )


def _supports(model: Model):
    from confiner.model import confiner_supports

    return confiner_supports(model.mesh, model.config.geometry.cell_base)


def test_a_cortex_of_the_interiors_law_is_the_homogeneous_cell(record) -> None:
    config = small_config(**SHELL, **{"load.displacement": 0.2})
    shell = solve(build_model(config))
    same_mesh = solve(_merged(build_model(config)))
    today = simulate(small_config(**{"load.displacement": 0.2}))
    assert shell.converged and same_mesh.converged and today.converged
    split = abs(shell.lambda_d / same_mesh.lambda_d - 1)
    mesh_difference = abs(shell.lambda_d / today.lambda_d - 1)
    record(
        "cortex shell with the interior's law vs one body on the same mesh",
        f"{split:.1e}",
        "homogeneous, same mesh",
        "1e-9",
        "the same equations, assembled in two bodies",
    )
    record(
        "cortex shell with the interior's law vs today's homogeneous mesh",
        f"lambda_d {mesh_difference:.1e}",
        "homogeneous, default O-grid",
        "2e-3",
        "mesh difference (small model, coarse preset)",
    )
    assert split < 1e-9
    assert mesh_difference < 2e-3
    assert shell.piston_force == pytest.approx(same_mesh.piston_force, rel=1e-8)


@pytest.mark.slow
def test_a_fluid_interior_resists_a_fast_ramp_more_than_a_slow_one(record) -> None:
    """The same travel in 0.1 t_s and in 100 t_s: the viscous interior (eta = 0.04) makes
    the fast ramp's piston force larger; the slow one is the near-inviscid limit."""
    from confiner.solver import PistonProgram

    config = small_config(**{"cell.model": "cortex_shell", "cell.interior": "fluid",
                             "load.displacement": 0.2})  # fmt: skip
    results = {}
    for duration in (0.1, 100.0):
        program = PistonProgram((0.0, duration), (0.0, 0.2))
        results[duration] = solve(build_model(config), program=program)
        assert results[duration].converged, results[duration].reason
    fast, slow = results[0.1], results[100.0]
    record(
        "cortex shell, fluid interior: piston force, ramp in 0.1 t_s over 100 t_s",
        f"{fast.piston_force / slow.piston_force:.3f}",
        "> 1 (viscous resistance)",
        "> 1.01",
        "eta / (E_gel t_s) = 0.04 against the cortex's E = 10",
    )
    assert fast.piston_force > 1.01 * slow.piston_force
    assert abs(fast.volume_ratio - slow.volume_ratio) < 1e-3
