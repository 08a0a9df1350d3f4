"""A cell of two bonded regions: with one law in both, it is the homogeneous cell."""

from __future__ import annotations

import numpy as np
import pytest

from confiner.fem import Region, SolidBody, kinematics_from_name
from confiner.materials import law_from_settings
from confiner.model import Model, config_mesh, confiner_contacts, confiner_supports, solve
from tests.conftest import small_config


def _split_model(config, cortex_law, interior_law):
    mesh = config_mesh(config)
    radius = np.hypot(*mesh.points[mesh.regions["cell"]].mean(axis=1).T)
    mesh = mesh.split_region("cell", {"cortex": radius > 0.35, "interior": radius <= 0.35})
    kin = kinematics_from_name(config.model.kinematics)
    laws = {"cortex": cortex_law, "interior": interior_law,
            "gel": law_from_settings(1.0, config.gel)}  # fmt: skip
    bodies = {n: SolidBody(Region(mesh.points, mesh.regions[n], name=n), kin, law)
              for n, law in laws.items()}  # fmt: skip
    contacts = confiner_contacts(mesh, kin, config.contact.penalty, max(config.modulus_ratio, 1))
    supports = confiner_supports(mesh, config.geometry.cell_base)
    return Model.assemble(config, mesh, kin, bodies, contacts, supports)


def test_one_law_in_both_regions_is_the_homogeneous_cell(small_result, record) -> None:
    config = small_config()
    law = law_from_settings(config.modulus_ratio, config.cell)
    model = _split_model(config, law, law)
    assert len(model.mesh.regions["cortex"]) and len(model.mesh.regions["interior"])
    result = solve(model)
    assert result.status == "converged", result.reason
    change = abs(result.lambda_d / small_result.lambda_d - 1.0)
    record(
        "two bonded regions with one law vs the homogeneous cell",
        f"{change:.1e}",
        "homogeneous small model",
        "1e-9",
        "the same equations; assembly order only",
    )
    assert change < 1e-9
    assert result.volume_ratio == pytest.approx(small_result.volume_ratio, rel=1e-9)


def test_a_stiffer_cortex_widens_the_cell_less(small_result) -> None:
    config = small_config()
    law = law_from_settings(config.modulus_ratio, config.cell)
    stiff = law.scaled(5.0)
    result = solve(_split_model(config, stiff, law))
    assert result.status == "converged", result.reason
    assert 1.0 < result.lambda_d < small_result.lambda_d


def test_split_region_checks_its_parts() -> None:
    mesh = config_mesh(small_config())
    n = len(mesh.regions["cell"])
    with pytest.raises(ValueError, match="in no part"):
        mesh.split_region("cell", {"a": np.zeros(n, bool), "b": np.zeros(n, bool)})
    with pytest.raises(ValueError, match="exist already"):
        mesh.split_region("cell", {"gel": np.ones(n, bool)})
