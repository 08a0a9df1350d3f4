"""A real server (uvicorn on 127.0.0.1, a free port) shared by the web tests."""

from __future__ import annotations

import pytest

pytest.importorskip("starlette", reason="the web page needs confiner[web]")
pytest.importorskip("uvicorn", reason="the web page needs confiner[web]")
pytest.importorskip("python_multipart", reason="the web page needs confiner[web]")


@pytest.fixture(scope="session")
def server():
    """The server, started once; stopped (its temporary folder removed) at the end."""
    from confiner.web._serve import LocalServer

    srv = LocalServer().start()
    yield srv
    srv.stop()


@pytest.fixture(scope="session")
def measurements(tmp_path_factory):
    """The shipped example experiment (36 cells, one with a missing diameter) as a file."""
    from confiner.cli import main

    path = tmp_path_factory.mktemp("web") / "measurements.csv"
    assert main(["example", "--out", str(path), "-q"]) == 0
    return path


@pytest.fixture(scope="session")
def cli_results(measurements, tmp_path_factory):
    """``confiner identify measurements.csv --out r.csv``: the bytes of r.csv."""
    from confiner.cli import main

    out = tmp_path_factory.mktemp("cli") / "r.csv"
    assert main(["identify", str(measurements), "--out", str(out), "-q"]) == 0
    return out.read_bytes()


CHEAP_SOLVE = {"load.displacement": 0.05, "mesh.preset": "coarse", "cell.modulus_ratio": 0.5}
"""A small simulation (coarse mesh, 0.05 D0 of travel): ~1.5 s."""


@pytest.fixture(scope="session")
def cheap_solve():
    """:data:`CHEAP_SOLVE` solved directly (what the page must show)."""
    from confiner import Config, simulate

    return simulate(Config().with_updates(CHEAP_SOLVE))
