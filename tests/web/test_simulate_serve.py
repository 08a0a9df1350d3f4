"""The Simulate tab's routes (progress, result, cancel) and the ``confiner serve`` command."""

from __future__ import annotations

import html
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from confiner import Config
from confiner.cli import main
from tests.web._http import post_form, request

CHEAP = [("displacement", "0.05"), ("mesh_preset", "coarse"), ("modulus_ratio", "0.5")]


def _poll(server, job: str, timeout_s: float = 120.0) -> str:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        status, _, body = request(f"{server.url}simulate/{job}")
        assert status == 200
        text = body.decode()
        if 'data-state="running"' not in text:
            return text
        time.sleep(0.2)
    raise AssertionError("the simulation did not finish")


def _job(text: str) -> str:
    return text.split('data-job="')[1].split('"')[0]


def test_simulation_gives_the_solver_numbers_and_the_shape(server, cheap_solve) -> None:
    status, _, body = post_form(server.url + "simulate", CHEAP)
    assert status == 200
    first = body.decode()
    assert 'data-state="running"' in first and "<progress" in first and 'id="cancel"' in first
    done = _poll(server, _job(first))
    assert 'data-state="done"' in done and 'id="shape"' in done
    shown = float(done.split('data-key="lambda_d">')[1].split("<")[0])
    # the page shows 6 significant digits of the same deterministic solve: half a unit of
    # the 6th digit
    assert shown == pytest.approx(cheap_solve.lambda_d, abs=5e-6)


def test_a_running_simulation_can_be_cancelled(server) -> None:
    # ~10 load steps of 1-2 s each on 2 busy cores: a cancel ends it at the next one
    fields = [("displacement", "0.6"), ("modulus_ratio", "0.2"), ("mesh_preset", "coarse")]
    start = time.monotonic()
    status, _, body = post_form(server.url + "simulate", fields)
    job = _job(body.decode())
    status, _, body = post_form(server.url + "simulate", CHEAP)
    assert status == 400 and b"a simulation is running already" in body
    status, _, body = request(f"{server.url}simulate/{job}/cancel", "POST")
    assert status == 200 and b"cancelling" in body
    text = _poll(server, job, timeout_s=60)
    assert 'data-state="cancelled"' in text and "cancelled: no result" in text
    steps = int(text.split('data-steps="')[1].split('"')[0])
    assert steps < 10, f"cancelled after {steps} steps, {time.monotonic() - start:.1f} s"


@pytest.mark.parametrize(
    ("fields", "words"),
    [
        ([("modulus_ratio", "soft")], "modulus ratio E_cell/E_gel: expected a number"),
        ([("modulus_ratio", "-1")], "cell.modulus_ratio"),
        ([("displacement", "5")], "load.displacement"),
        ([("mesh_preset", "huge")], "mesh.preset"),
        ([("colour", "red")], "unknown field 'colour'"),
    ],
)
def test_simulation_input_errors_are_words(server, fields, words) -> None:
    status, _, body = post_form(server.url + "simulate", fields)
    text = html.unescape(body.decode())
    assert status == 400 and words in text
    assert "Traceback" not in text


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_serve_refuses_a_taken_port(capsys) -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen(1)
        port = s.getsockname()[1]
        assert main(["serve", "--port", str(port), "--no-browser"]) == 2
    err = capsys.readouterr().err
    assert f"port {port} is in use" in err and "--port" in err and err.count("\n") == 1
    with pytest.raises(SystemExit) as exc:
        main(["serve", "--port", "70000"])
    assert exc.value.code == 2


def test_serve_command_answers_curl_like_the_cli(tmp_path, measurements, cli_results) -> None:
    # The acceptance check, as a user runs it: confiner serve --port P --no-browser, then curl.
    port = _free_port()
    src = Path(__file__).resolve().parents[2] / "src"
    env = {**os.environ, "PYTHONPATH": f"{src}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "confiner", "serve", "--port", str(port), "--no-browser"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env=env,
        text=True,
    )
    url = f"http://127.0.0.1:{port}/"
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                if request(url + "api/health")[0] == 200:
                    break
            except OSError:
                if time.monotonic() > deadline or proc.poll() is not None:
                    raise
                time.sleep(0.1)
        curl = shutil.which("curl")
        if curl:
            out = subprocess.run(
                [curl, "-s", "-F", f"file=@{measurements}", url + "api/identify"],
                capture_output=True,
                check=True,
            ).stdout
        else:
            _, _, out = post_form(
                url + "api/identify", files=[("file", "m.csv", measurements.read_bytes())]
            )
        assert out == cli_results
    finally:
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=30)
    assert proc.returncode == 0, stderr
    assert f"confiner serves http://127.0.0.1:{port}/" in stdout
    assert "Traceback" not in stderr


class _Step:
    def __init__(self, load: float, piston_force: float) -> None:
        self.load, self.piston_force = load, piston_force


def test_progress_is_the_load_over_its_target(tmp_path) -> None:
    from confiner.model._simulate import piston_area
    from confiner.web._simulate import CancelledError, SimulationRun

    travel = SimulationRun("0" * 32, tmp_path, Config().with_updates({"load.displacement": 0.4}))
    travel._callback(_Step(0.1, 0.0))
    assert travel.progress == pytest.approx(0.25, abs=1e-12) and travel.steps == 1
    config = Config().with_updates({"load.mode": "pressure", "load.pressure_ratio": 0.02})
    force = SimulationRun("1" * 32, tmp_path, config)
    target = 0.02 * piston_area(config)
    force._callback(_Step(0.3, -0.5 * target))  # the force's sign is the solver's convention
    assert force.progress == pytest.approx(0.5, abs=1e-12)
    force.cancel()
    assert "cancelling" in force.message
    with pytest.raises(CancelledError):
        force._callback(_Step(0.4, 0.6 * target))
