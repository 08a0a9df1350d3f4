"""Shared fixtures: small, fast configurations of the full model."""

from __future__ import annotations

import pytest

from confiner import Config, simulate

#: A small but complete model (coarse mesh, 10 x 10 D0 gel): ~10 s per solve.
SMALL = {"mesh.preset": "coarse", "geometry.gel_radius": 10.0, "geometry.gel_height": 10.0}


def small_config(**updates: object) -> Config:
    """The small model with dotted-key overrides."""
    return Config().with_updates({**SMALL, **updates})


@pytest.fixture(scope="session")
def small_result():
    """One converged solve of the small model at E_cell/E_gel = 1 (shared)."""
    return simulate(small_config())
