"""Configuration: validation with clear errors, immutable updates, TOML."""

import re

import pytest

from confiner import Config, ConfigError, load_config
from confiner.config import parse_assignments


def test_defaults_are_the_documented_ones() -> None:
    c = Config()
    assert c.geometry.cell_shape == "attached_hemisphere"
    assert c.geometry.cell_base == "bonded"
    assert c.model.kinematics == "axisymmetric"
    assert c.load.mode == "displacement"
    assert c.load.displacement == 0.5
    assert c.cell.nu == c.gel.nu == 0.49
    assert c.modulus_ratio == 1.0


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("cell.nu", 0.5, "cell.nu = 0.5 is outside the allowed range [0, 0.5)"),
        ("cell.modulus_ratio", -1.0, "cell.modulus_ratio"),
        ("model.kinematics", "4d", "'axisymmetric', 'plane_strain', '3d'"),
        ("load.mode", "force", "load.mode"),
        ("cell.colour", "red", "unknown key cell.colour"),
        ("nosuch.key", 1, "unknown section 'nosuch'"),
        ("mesh.preset", "huge", "mesh.preset"),
        ("contact.ramp_penalty", 0.0, "contact.ramp_penalty = 0.0 is outside the allowed range"),
        ("contact.ramp_penalty", 1.5, "contact.ramp_penalty = 1.5 is outside the allowed range"),
    ],
)
def test_bad_values_name_key_value_and_range(key: str, value: object, message: str) -> None:
    with pytest.raises(ConfigError, match=re.escape(message)):
        Config().with_updates({key: value})


def test_physical_moduli_reduce_to_the_ratio() -> None:
    c = Config().with_updates({"cell.E_pa": 500.0, "gel.E_pa": 2000.0})
    assert c.modulus_ratio == pytest.approx(0.25)
    with pytest.raises(ConfigError, match="contradicts"):
        c.with_updates({"cell.modulus_ratio": 0.3})
    with pytest.raises(ConfigError, match=r"gel\.E_pa is not"):
        Config().with_updates({"cell.E_pa": 500.0})


def test_updates_return_new_objects_and_round_trip() -> None:
    c = Config()
    d = c.with_updates({"cell.modulus_ratio": 0.3})
    assert c.cell.modulus_ratio is None and d.cell.modulus_ratio == 0.3
    assert Config.from_dict(d.to_dict()) == d
    assert c.digest() != d.digest()


def test_toml_and_assignments(tmp_path) -> None:
    f = tmp_path / "c.toml"
    f.write_text('[cell]\nmodulus_ratio = 0.2\n[model]\nkinematics = "plane_strain"\n')
    c = load_config(f)
    assert c.modulus_ratio == 0.2 and c.model.kinematics == "plane_strain"
    assert parse_assignments(["cell.nu=0.45", "model.kinematics=plane_strain"]) == {
        "cell.nu": 0.45,
        "model.kinematics": "plane_strain",
    }
    with pytest.raises(ConfigError, match="does not exist"):
        load_config(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[cell\n")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_config(bad)


def test_digest_is_stable_when_keys_are_added() -> None:
    # The default configuration's digest of confiner 0.3 (in the shipped tables' ids,
    # the curve checkpoints and the verification runs): keys added since then, at
    # their defaults, leave it unchanged; set to another value, they change it.
    assert Config().digest() == "96275f7f5926e7d2"
    ogden = Config().with_updates({"cell.material": "ogden", "cell.ogden_alpha": [5.0]})
    assert ogden.digest() != Config().digest()
    assert Config.from_dict(ogden.to_dict()) == ogden
    assert ogden.to_dict()["cell"]["ogden_alpha"] == [5.0]  # plain data: a list
