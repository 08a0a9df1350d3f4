"""Sweeps on Dask distributed: a 2-worker LocalCluster gives the local path's answers,
its workers get the worker environment, a killed worker costs only its task, and the
batch-system job script starts single-threaded workers with that environment."""

from __future__ import annotations

import sys
from collections import Counter

import pytest

distributed = pytest.importorskip("distributed")
cloudpickle = pytest.importorskip("cloudpickle")

from confiner.sweep import WORKER_ENV, Grid, LocalExecutor, Store, run_sweep  # noqa: E402
from tests.sweep import _stubs  # noqa: E402

#: Two cheap real solves (coarse mesh at half resolution, a small load: ~1 s each).
CHEAP = Grid(
    axes={"cell.modulus_ratio": [1.0, 0.1]},
    fixed={"load.displacement": 0.05, "mesh.preset": "coarse", "mesh.refinement": 0.5},
)


@pytest.fixture(scope="module")
def client():
    from confiner.sweep._dask import local_cluster

    # The stubs travel by value: the Dask workers need not import the tests package.
    cloudpickle.register_pickle_by_value(_stubs)
    with (
        local_cluster(2, dashboard_address=None) as cluster,
        distributed.Client(cluster) as dask_client,
    ):
        yield dask_client
    cloudpickle.unregister_pickle_by_value(_stubs)


def test_sweep_local_cluster_equals_local_path(tmp_path, client) -> None:
    dask = run_sweep(CHEAP, tmp_path / "dask.jsonl", executor=client, progress=False)
    local = run_sweep(CHEAP, tmp_path / "local.jsonl", executor=LocalExecutor(2), progress=False)
    assert local.entries[0]["provenance"]["executor"] == "local, 2 processes"  # type: ignore[index]
    assert dask.status_counts() == {"converged": 2}
    for a, b in zip(dask.entries, local.entries, strict=True):
        assert a is not None and b is not None and a["key"] == b["key"]
        # Same code, same single-threaded solve: the same numbers, bit for bit.
        for name in ("lambda_d", "height", "energy", "piston_force", "newton_iterations"):
            assert a[name] == b[name], name
        assert a["provenance"]["executor"].startswith("dask ")


def test_sweep_dask_workers_get_the_worker_environment(client) -> None:
    from confiner.sweep._dask import DaskExecutor, worker_environment_of

    DaskExecutor(client)  # registers the worker plugin
    seen = worker_environment_of(client)
    assert len(seen) == 2 and all(env == WORKER_ENV for env in seen.values())


@pytest.mark.slow  # the nanny restarts the killed worker: ~10 s on 2 busy cores
def test_sweep_kill_dask_worker_mid_task_then_resume(tmp_path, client, markers) -> None:
    grid = Grid(axes={"cell.modulus_ratio": [1.0, 0.3, 0.1, 0.03]})
    store = Store(tmp_path / "s.jsonl")
    result = run_sweep(grid, store, executor=client, solve=_stubs.dying_solve, progress=False)
    assert sorted(p.name for p in markers.iterdir()) == ["died-0.1"]
    assert result.status_counts() == {"converged": 4}
    assert [e["lambda_d"] for e in result.entries] == [  # type: ignore[index]
        _stubs.fake_solve(c.to_dict())["lambda_d"] for c in grid.configs()
    ]
    keys = Counter(row["key"] for row in store.rows())
    assert len(keys) == 4 and set(keys.values()) == {1}
    again = run_sweep(grid, store, executor=client, solve=_stubs.dying_solve, progress=False)
    assert (again.reused, again.computed) == (4, 0)


@pytest.fixture
def markers(tmp_path, monkeypatch, client):
    folder = tmp_path / "markers"
    folder.mkdir()

    def point_to(path: str) -> None:
        import os

        os.environ[_stubs.MARKERS] = path

    client.run(point_to, str(folder))
    return folder


@pytest.mark.parametrize("system", ["slurm", "pbs"])
def test_sweep_jobqueue_job_script(system) -> None:
    pytest.importorskip("dask_jobqueue")
    from confiner.sweep._dask import jobqueue_cluster

    cluster = jobqueue_cluster(
        system, cores=4, memory="8GB", walltime="01:00:00", queue="short", account="lab"
    )
    try:
        script = cluster.job_script()
    finally:
        cluster.close()
    for name, value in WORKER_ENV.items():
        assert f"export {name}={value}" in script
    assert "--nworkers 4" in script and "--nthreads 1" in script
    assert sys.executable in script and "distributed.cli.dask_worker" in script
    directive = "#SBATCH" if system == "slurm" else "#PBS"
    assert f"{directive} -A lab" in script and "short" in script
