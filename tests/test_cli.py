"""The CLI, in-process."""

import json

import pytest

from confiner import __version__
from confiner.cli import main

SMALL = [
    "--set",
    "mesh.preset=coarse",
    "--set",
    "geometry.gel_radius=10",
    "--set",
    "geometry.gel_height=10",
]


def test_version(capsys) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert __version__ in capsys.readouterr().out


def test_simulate_json_plot_and_vtu(capsys, tmp_path) -> None:
    code = main(
        [
            "simulate",
            *SMALL,
            "--json",
            "--plot",
            str(tmp_path / "p.png"),
            "--vtu",
            str(tmp_path / "s.pvd"),
        ]
    )
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    for key in (
        "lambda_d",
        "height",
        "contact_radius",
        "energy",
        "converged",
        "status",
        "newton_iterations",
        "wall_time_s",
        "n_nodes",
    ):
        assert key in data
    assert data["converged"] is True
    assert data["lambda_d"] == pytest.approx(1.0938931289, rel=1e-6)
    assert (tmp_path / "p.png").stat().st_size > 10_000
    pvd = (tmp_path / "s.pvd").read_text()
    assert pvd.count("<DataSet") == len(data["history"])
    import meshio

    mesh = meshio.read(tmp_path / "s.vtu")
    assert {"displacement", "cauchy_stress_zz", "contact_pressure"} <= set(mesh.point_data)


def test_config_file_and_bad_input(tmp_path, capsys) -> None:
    assert main(["simulate", "--set", "cell.nu=0.7"]) == 2
    assert "cell.nu = 0.7" in capsys.readouterr().err
    assert main(["simulate", "--config", str(tmp_path / "none.toml")]) == 2
    assert main(["simulate", "--set", "novalue"]) == 2
    assert main([]) == 2


def test_unconverged_run_exits_nonzero(capsys) -> None:
    # Two Newton iterations cannot reach the 1e-9 residual: a reported failure, exit 1.
    code = main(
        ["simulate", *SMALL, "--set", "solver.max_iterations=2", "--set", "solver.min_step=0.05"]
    )
    out = capsys.readouterr().out
    assert code == 1
    assert "failed" in out
    # A failed solve prints no lambda_d as if it were the answer, and says the units.
    assert "lambda_d        none: not converged" in out
    assert "dimensionless: lengths in initial cell diameters D0" in out
    code = main(
        [
            "simulate",
            *SMALL,
            "--set",
            "solver.max_iterations=2",
            "--set",
            "solver.min_step=0.05",
            "--json",
        ]
    )
    data = json.loads(capsys.readouterr().out)
    assert code == 1 and data["lambda_d"] is None and "last_converged_lambda_d" in data


def test_simulate_progress_bar_on_a_terminal(capsys, monkeypatch) -> None:
    monkeypatch.setenv("CONFINER_PROGRESS", "1")
    assert main(["simulate", *SMALL]) == 0
    err = capsys.readouterr().err
    assert "load:" in err and "100/100" in err


def test_simulate_3d_elongated_text_output(capsys) -> None:
    """The text summary of a 3D elongated cell prints its footprint (what a microscope
    measures of a non-round cell) and says what lambda_d is for it; a converged solve
    outside the model's validity (the small coarse model fails the penetration check)
    is named as such, not as "not converged", and prints no number as the answer."""
    from tests.conftest import SMALL_3D

    settings = {**SMALL_3D, "geometry.cell_aspect": 1.5}
    code = main(["simulate", *[f"--set={k}={v}" for k, v in settings.items()]])
    out = capsys.readouterr().out
    footprint = next(line for line in out.splitlines() if line.startswith("footprint"))
    assert "lambda_x" in footprint and "lambda_area" in footprint
    if code == 0:
        assert "see the footprint" in out and "(seen from above)" in footprint
    else:
        assert "status          invalid" in out
        assert "lambda_d        none: the solve converged to a result outside" in out
        assert "none: not an answer" in footprint
        assert "not converged" not in out
