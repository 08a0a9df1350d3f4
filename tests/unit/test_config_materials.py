"""The material keys of the cell and gel sections: parsing, validation, round trips."""

import tomllib

import pytest

from confiner import ConfigError
from confiner.config import Config, load_config, parse_assignments
from confiner.config._template import config_template


def test_defaults_are_the_seed_law() -> None:
    for section in (Config().cell, Config().gel):
        assert section.material == "neo_hooke"
        assert section.ogden_alpha == (2.0,) and section.ogden_mu_fractions == (1.0,)
        assert section.mooney_rivlin_c01_fraction == 0.0


def test_lists_from_toml_and_from_the_command_line(tmp_path) -> None:
    path = tmp_path / "c.toml"
    path.write_text('[cell]\nmaterial = "ogden"\nogden_alpha = [5, -2.0]\n'
                    "ogden_mu_fractions = [0.75, 0.25]\n")  # fmt: skip
    config = load_config(path)
    assert config.cell.ogden_alpha == (5.0, -2.0)  # stored as a tuple of floats
    updates = parse_assignments(["cell.material=ogden", "cell.ogden_alpha=[2.0]",
                                 "cell.ogden_mu_fractions=[1.0]"])  # fmt: skip
    assert updates["cell.ogden_alpha"] == [2.0]
    again = Config().with_updates(updates)
    assert again.cell.ogden_alpha == (2.0,)
    assert Config.from_dict(again.to_dict()) == again
    assert hash(again) == hash(Config.from_dict(again.to_dict()))  # frozen and hashable
    one = Config().with_updates({"gel.ogden_alpha": 5})  # one number: a one-term list
    assert one.gel.ogden_alpha == (5.0,)


def test_the_template_writes_lists_as_toml() -> None:
    text = config_template()
    assert "ogden_alpha = [2.0]" in text
    assert Config.from_dict(tomllib.loads(text)) == Config()


@pytest.mark.parametrize(
    ("updates", "message"),
    [
        ({"cell.material": "yeoh"}, "cell.material = 'yeoh' is not one of 'neo_hooke'"),
        ({"gel.mooney_rivlin_c01_fraction": 0.95}, r"outside the allowed range \[0, 0.9\]"),
        ({"cell.ogden_alpha": []}, "non-empty list of numbers"),
        ({"cell.ogden_alpha": ["a"]}, "must be a list of numbers"),
        ({"cell.ogden_alpha": [0.0]}, "every exponent must be non-zero"),
        ({"cell.ogden_alpha": [2.0, 4.0]}, "has 1 entries but cell.ogden_alpha has 2"),
        ({"cell.ogden_mu_fractions": [0.5]}, "must sum to 1"),
        (
            {
                "cell.material": "mooney_rivlin",
                "cell.nu": 0.2,
                "cell.mooney_rivlin_c01_fraction": 0.5,
            },
            "needs cell.nu >= 0.25",
        ),
    ],
)
def test_bad_material_settings_give_one_line_errors(updates, message) -> None:
    with pytest.raises(ConfigError, match=message) as info:
        Config().with_updates(updates)
    assert "\n" not in str(info.value)


def test_the_cli_names_the_bad_value(capsys) -> None:
    from confiner.cli import main

    code = main(["simulate", "--set", "cell.ogden_mu_fractions=[0.5, 0.6]", "--json"])
    assert code == 2
    assert "cell.ogden_mu_fractions" in capsys.readouterr().err


def test_a_curve_of_another_law_has_its_own_label_and_key() -> None:
    from confiner.curves import curve_key
    from confiner.curves._curve import curve_label

    ogden = Config().with_updates({"cell.material": "ogden", "cell.ogden_alpha": [5.0]})
    assert curve_label(Config()) == "axisymmetric-bonded-hemisphere-d0.5"  # shipped names
    assert curve_label(ogden) == "axisymmetric-bonded-hemisphere-d0.5-cell-ogden5"
    assert curve_key(ogden) != curve_key(Config())
    # an old table's configuration (no material keys) reads back as neo-Hooke
    old = Config().to_dict()
    for section in ("cell", "gel"):
        for key in ("material", "mooney_rivlin_c01_fraction", "ogden_alpha",
                    "ogden_mu_fractions"):  # fmt: skip
            del old[section][key]
    assert curve_key(Config.from_dict(old)) == curve_key(Config())
