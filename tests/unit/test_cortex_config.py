"""The cortex-shell configuration keys: defaults leave today's model unchanged, bad
values give one-line errors naming the key, the value and the range."""

from __future__ import annotations

import pytest

from confiner import Config, ConfigError
from confiner.model import build_model
from confiner.model._cortex import interior_modulus
from tests.conftest import small_config


def test_the_defaults_are_the_homogeneous_cell_with_todays_digest() -> None:
    config = Config()
    assert config.cell.model == "homogeneous"
    assert config.digest() == "96275f7f5926e7d2"
    assert Config().with_updates({"cell.cortex_tension": 0.0}).digest() == "96275f7f5926e7d2"
    assert Config().with_updates({"cell.model": "cortex_shell"}).digest() != "96275f7f5926e7d2"


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        (
            "cell.model",
            "shell",
            "is not one of 'homogeneous', 'cortex_shell'",
        ),
        ("cell.interior", "gas", "'gas' is not one of 'solid', 'fluid'"),
        (
            "cell.cortex_thickness",
            0.2,
            r"0.2 is outside the allowed range \[0.005, 0.1\]",
        ),
        (
            "cell.cortex_tension",
            -0.1,
            r"-0.1 is outside the allowed range \[0, 1\]",
        ),
        (
            "cell.cortex_modulus_ratio",
            0.0,
            r"0.0 is outside the allowed range \(0, 10000\]",
        ),
        ("cell.interior_modulus_ratio", -1.0, r"cell.interior_modulus_ratio = -1.0 is outside"),
        (
            "cell.interior_viscosity",
            0.0,
            r"0.0 is outside the allowed range \(0, 1e\+06\]",
        ),
    ],
)
def test_bad_values_are_refused_with_the_range(key, value, message) -> None:
    with pytest.raises(ConfigError, match=message) as error:
        Config().with_updates({key: value})
    assert str(error.value).startswith(key)  # the key named first


def test_the_interior_modulus_defaults_to_the_cells() -> None:
    config = Config().with_updates({"cell.modulus_ratio": 0.3})
    assert interior_modulus(config) == 0.3
    assert interior_modulus(config.with_updates({"cell.interior_modulus_ratio": 2.0})) == 2.0


def test_the_built_cortex_shell_model() -> None:
    config = small_config(
        **{"cell.model": "cortex_shell", "cell.cortex_tension": 0.01, "cell.modulus_ratio": 0.5}
    )
    model = build_model(config)
    assert list(model.bodies) == ["cortex", "interior", "gel"]
    assert model.mesh.cell_regions == ("cortex", "interior")
    names = [term.name for term in model.problem.terms]
    assert names == ["cortex tension", "interior"]  # the tension, and the volume it pressurises
    homogeneous = build_model(small_config())
    assert list(homogeneous.bodies) == ["cell", "gel"] and not homogeneous.problem.terms
    fluid = build_model(config.with_updates({"cell.interior": "fluid", "cell.cortex_tension": 0.0}))
    assert fluid.bodies["interior"].stateful
    assert [term.name for term in fluid.problem.terms] == ["interior"]
