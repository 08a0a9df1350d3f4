"""Grid specs: product or list of points, fixed settings, TOML, clear errors."""

from __future__ import annotations

import pytest

from confiner import Config, ConfigError
from confiner.sweep import Grid

SPEC = """
[fixed]
"load.displacement" = 0.05
mesh.preset = "coarse"

[axes]
"cell.modulus_ratio" = [1.0, 0.3]
model.kinematics = ["axisymmetric", "plane_strain"]
cell = { nu = [0.45, 0.49] }
"""


def test_sweep_grid_product_from_toml(tmp_path) -> None:
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC)
    grid = Grid.from_toml(spec)
    assert len(grid) == 8
    updates = grid.updates()
    assert updates[0] == {
        "cell.modulus_ratio": 1.0, "model.kinematics": "axisymmetric", "cell.nu": 0.45
    }  # fmt: skip
    assert updates[-1] == {
        "cell.modulus_ratio": 0.3, "model.kinematics": "plane_strain", "cell.nu": 0.49
    }  # fmt: skip
    config = grid.configs()[5]
    assert config == Config().with_updates(
        {"load.displacement": 0.05, "mesh.preset": "coarse", **updates[5]}
    )


def test_sweep_grid_points_and_base_file(tmp_path) -> None:
    (tmp_path / "model.toml").write_text('[mesh]\npreset = "coarse"\n')
    spec = tmp_path / "spec.toml"
    spec.write_text(
        'base = "model.toml"\n[[points]]\n"cell.modulus_ratio" = 1.0\n'
        '[[points]]\n"cell.modulus_ratio" = 0.1\n"cell.nu" = 0.45\n'
    )
    grid = Grid.from_toml(spec)
    assert [c.mesh.preset for c in grid.configs()] == ["coarse", "coarse"]
    assert [c.cell.nu for c in grid.configs()] == [Config().cell.nu, 0.45]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('[axes]\n"cell.modulus_ratio" = []\n', "axis 'cell.modulus_ratio' has no values"),
        ('[axes]\n"cell.modulus_ratio" = 1.0\n', "must be a list of values"),
        ('[axes]\n"cell.stiffness" = [1.0]\n', "unknown key cell.stiffness"),
        ('[axes]\n"cell.modulus_ratio" = [-1.0]\n', "cell.modulus_ratio"),
        ('[fixed]\n"cell.nu" = 0.4\n[axes]\n"cell.nu" = [0.45]\n', "both fixed and swept"),
        ('[axes]\n"cell.nu" = [0.45]\n[[points]]\n"cell.nu" = 0.4\n', "not both"),
        ("[sweep]\nx = 1\n", "unknown grid table(s) sweep"),
        ("[axes\n", "is not valid TOML"),
    ],
)
def test_sweep_grid_errors_name_the_problem(tmp_path, text, message) -> None:
    spec = tmp_path / "spec.toml"
    spec.write_text(text)
    with pytest.raises(ConfigError, match=message.replace("(", r"\(").replace(")", r"\)")):
        Grid.from_toml(spec)


def test_sweep_grid_missing_spec(tmp_path) -> None:
    with pytest.raises(ConfigError, match="not found"):
        Grid.from_toml(tmp_path / "none.toml")


def test_sweep_grid_specs_in_the_docs_are_valid() -> None:
    import re
    import tomllib
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "sweeps.md").read_text()
    blocks = re.findall(r"```toml\n(.*?)```", text, flags=re.S)
    grids = [Grid.from_dict(tomllib.loads(block)) for block in blocks]
    assert [len(g) for g in grids] == [12, 2]  # the three-axis product and two points
    assert len(grids[0].axes) == 3
