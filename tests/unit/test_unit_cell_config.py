"""The unit-cell keys: validation errors, the derived radius and area, the density helper."""

from __future__ import annotations

import math
import re

import pytest

from confiner import Config, ConfigError
from confiner.model import build_model, piston_area
from confiner.model._unit_cell import (
    area_per_cell,
    beyond_the_side,
    confined_modulus,
    lateral_boundary,
    outer_radius,
    spacing_from_density,
)


@pytest.mark.parametrize(
    ("updates", "message"),
    [
        ({"geometry.lateral": "fixed"}, "geometry.lateral = 'fixed' is not one of 'free'"),
        ({"geometry.cell_spacing": 1.0}, "= 1.0 is outside the allowed range (1, 2000]"),
        ({"geometry.cell_spacing": 0.8}, "must exceed one diameter"),
        ({"geometry.cell_spacing": 5000.0}, "outside the allowed range (1, 2000]"),
        ({"geometry.cell_spacing": "2"}, "geometry.cell_spacing must be a number, got '2'"),
        (
            {"geometry.cell_spacing": 3.0, "geometry.gel_radius": 10.0},
            "geometry.gel_radius = 10.0 contradicts geometry.cell_spacing = 3.0",
        ),
    ],
)  # fmt: skip
def test_bad_unit_cell_keys_name_key_value_and_range(updates, message) -> None:
    with pytest.raises(ConfigError, match=re.escape(message)):
        Config().with_updates(updates)


def test_unit_cell_radius_and_area_per_cell() -> None:
    axi = Config().with_updates({"geometry.cell_spacing": 3.0})
    assert outer_radius(axi) == pytest.approx(3.0 / math.sqrt(math.pi), rel=1e-15)
    assert area_per_cell(axi) == pytest.approx(9.0, rel=1e-15)  # spacing^2 per cell
    assert piston_area(axi) == area_per_cell(axi)
    assert lateral_boundary(axi) == "roller"  # a unit cell is always a roller
    plane = axi.with_updates({"model.kinematics": "plane_strain"})
    assert outer_radius(plane) == area_per_cell(plane) == 1.5  # a row: half-width s / 2
    free = Config()
    assert outer_radius(free) == 50.0 and lateral_boundary(free) == "free"
    assert piston_area(free) == pytest.approx(math.pi * 2500.0, rel=1e-15)
    assert lateral_boundary(free.with_updates({"geometry.lateral": "roller"})) == "roller"


def test_new_keys_at_their_defaults_keep_the_digest() -> None:
    assert Config().digest() == "96275f7f5926e7d2"
    assert Config().with_updates({"geometry.lateral": "roller"}).digest() != Config().digest()


def test_spacing_from_cell_density() -> None:
    # 1 mm^2 / 400 cells = 2500 µm^2 per cell: 50 µm apart, 2.5 D0 of 20 µm cells.
    assert spacing_from_density(400.0, 20.0) == pytest.approx(2.5, rel=1e-14)
    with pytest.raises(ConfigError, match=r"closer than one diameter; at most 2500 cells"):
        spacing_from_density(5000.0, 20.0)
    with pytest.raises(ConfigError, match=r"d0_um = -1 must be a positive number"):
        spacing_from_density(400.0, -1)
    assert confined_modulus(0.49) == pytest.approx(0.51 / (1.49 * 0.02), rel=1e-15)


def test_roller_holds_the_gel_side_and_the_unit_cell_mesh_fits() -> None:
    for spacing in (1.2, 2.0, 10.0):
        model = build_model(Config().with_updates({"geometry.cell_spacing": spacing}))
        mesh, problem = model.mesh, model.problem
        assert mesh.points[mesh.gel_outer, 0] == pytest.approx(outer_radius(model.config))
        assert problem.prescribed[2 * mesh.gel_outer].all()  # u_r = 0
        assert not problem.prescribed[2 * mesh.gel_outer[1:-1] + 1].any()  # u_z free
    row = build_model(Config().with_updates({"geometry.cell_spacing": 2.0,
                                             "model.kinematics": "plane_strain"}))  # fmt: skip
    assert row.mesh.points[row.mesh.gel_outer, 0] == pytest.approx(1.0)  # half-width s / 2
    free = build_model(Config().with_updates({"mesh.preset": "coarse"}))
    assert not free.problem.prescribed[2 * free.mesh.gel_outer[:-1]].any()


def test_simulate_cli_turns_a_cell_density_into_the_spacing(capsys) -> None:
    from confiner.cli import main

    # Half of the pair: a clear one-line usage error, exit code 2.
    assert main(["simulate", "--cells-per-mm2", "1000"]) == 2
    assert "--cells-per-mm2 and --d0-um go together" in capsys.readouterr().err
    # Too dense for the diameter: the density, the largest one that fits, exit 2.
    assert main(["simulate", "--cells-per-mm2", "9000", "--d0-um", "15"]) == 2
    assert "at most 4444 cells per mm^2" in capsys.readouterr().err


def test_a_cell_wider_than_its_unit_cell_is_reported() -> None:
    config = Config().with_updates({"geometry.cell_spacing": 1.2})  # 1.354 D0 across
    assert beyond_the_side(config, 1.35) is None
    assert "wider than its unit cell (1.354 D0 across)" in str(beyond_the_side(config, 1.36))
    assert beyond_the_side(Config(), 5.0) is None  # an isolated cell has no neighbours
