"""Building a master surface through the sweep engine: the product grid, failed points
kept with their status, resume of an interrupted build, the CLI and its TOML spec.

The FE solve is replaced by the analytic stand-in (``solve_point`` monkeypatched), so
these tests check the machinery; tests/regression/test_surface_real.py runs FE solves.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import confiner.curves._build as build
from confiner import Config, ConfigError
from confiner.cli import main
from confiner.curves import MasterSurface, build_surface
from tests.identification._surface_analytic import lam

BASE = Config().with_updates({"load.mode": "pressure", "mesh.preset": "coarse"})
RATIOS = [10.0, 3.0, 1.0, 0.3, 0.1]
PRESSURES = [0.01, 0.02, 0.05]


def _stub(calls: list[tuple[float, float]], fail: set[tuple[float, float]] | None = None):
    def solve_point(config_data: dict[str, Any], ratio: float) -> dict[str, Any]:
        p = float(config_data["load"]["pressure_ratio"])
        calls.append((ratio, p))
        if fail and (ratio, p) in fail:
            return {"ratio": ratio, "status": "failed", "reason": "stub", "lambda_d": math.nan}
        return {
            "ratio": ratio,
            "status": "converged",
            "reason": "converged",
            "lambda_d": lam(ratio, p),
        }

    return solve_point


def test_build_solves_the_product_grid_with_provenance(tmp_path, monkeypatch):
    calls: list[tuple[float, float]] = []
    monkeypatch.setattr(build, "solve_point", _stub(calls))
    surface = build_surface(
        BASE, "load.pressure_ratio", PRESSURES, RATIOS, checkpoint=tmp_path / "c.jsonl"
    )
    assert sorted(calls) == sorted((r, p) for r in RATIOS for p in PRESSURES)
    ratios, values, grid, _status = surface.grid()
    assert ratios.tolist() == RATIOS and values.tolist() == PRESSURES
    np.testing.assert_array_equal(
        grid, lam(np.array(RATIOS)[:, None], np.array(PRESSURES)[None, :])
    )
    m = surface.metadata
    assert m["second_axis"]["key"] == "load.pressure_ratio"
    assert m["second_axis"]["interpolation"] == "log10"
    assert m["label"] == "axisymmetric-bonded-hemisphere-pressure_ratio"
    assert m["valid_region"]["effect"] == "every point is used"
    assert m["interpolation_error"]["n_points"] == 15
    for key in ("confiner_version", "git_commit", "created_utc", "config_hash", "units"):
        assert key in m
    back = MasterSurface.load(surface.save(tmp_path / "s.tsv"))
    assert back.table_id == surface.table_id and back.content_hash() == surface.content_hash()


def test_failed_points_are_kept_and_left_out_with_their_effect(tmp_path, monkeypatch):
    calls: list[tuple[float, float]] = []
    monkeypatch.setattr(build, "solve_point", _stub(calls, fail={(0.1, 0.05)}))
    surface = build_surface(BASE, "load.pressure_ratio", PRESSURES, RATIOS)
    assert surface.metadata["status_counts"] == {"converged": 14, "failed": 1}
    region = surface.metadata["valid_region"]
    # The largest converged block drops the soft row (3 points) rather than a column (5).
    assert region["ratio_min"] == 0.3 and region["axis_max"] == 0.05
    assert {(p["ratio"], p["status"]) for p in region["left_out"]} == {
        (0.1, "converged"),
        (0.1, "failed"),
    }
    assert "3 point(s)" in region["effect"] and "1 not converged" in region["effect"]
    _, _, grid, status = surface.grid()
    assert status[-1, -1] == "failed" and np.isnan(grid[-1, -1])


def test_an_interrupted_build_resumes_without_recomputing(tmp_path, monkeypatch):
    checkpoint = tmp_path / "points.jsonl"
    calls: list[tuple[float, float]] = []
    monkeypatch.setattr(build, "solve_point", _stub(calls))
    done: list[dict[str, Any]] = []

    def interrupt(point: dict[str, Any]) -> None:
        done.append(point)
        if len(done) == 4:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        build_surface(
            BASE,
            "load.pressure_ratio",
            PRESSURES,
            RATIOS,
            checkpoint=checkpoint,
            progress=interrupt,
        )
    first = list(calls)
    assert len(first) == 4
    calls.clear()
    surface = build_surface(BASE, "load.pressure_ratio", PRESSURES, RATIOS, checkpoint=checkpoint)
    assert len(calls) == 11 and not set(calls) & set(first)  # the 4 points are not recomputed
    assert surface.metadata["status_counts"] == {"converged": 15}
    calls.clear()  # a column of the surface is a master curve: its checkpoint serves it too
    curve = build.compute_points(
        BASE.with_updates({"load.pressure_ratio": 0.02}), RATIOS, checkpoint=checkpoint
    )
    assert calls == [] and [p["lambda_d"] for p in curve] == [lam(r, 0.02) for r in RATIOS]


@pytest.mark.parametrize(
    ("axis", "values", "match"),
    [
        ("cell.modulus_ratio", [1.0, 2.0], "cannot be cell.modulus_ratio"),
        ("model.kinematics", [1.0, 2.0], "not a numeric configuration key"),
        ("load.pressure_ratio", [0.01], "at least two distinct"),
        ("load.pressure_ratio", [0.01, 20.0], "load.pressure_ratio"),
    ],
)
def test_bad_axes_are_refused(axis, values, match):
    with pytest.raises(ConfigError, match=match):
        build_surface(BASE, axis, values, RATIOS)


def test_cli_build_from_a_toml_spec_and_show(tmp_path, monkeypatch, capsys):
    calls: list[tuple[float, float]] = []
    monkeypatch.setattr(build, "solve_point", _stub(calls))
    spec = tmp_path / "grid.toml"
    spec.write_text(
        '[fixed]\n"load.mode" = "pressure"\n"mesh.preset" = "coarse"\n\n'
        '[axes]\n"cell.modulus_ratio" = [10.0, 3.0, 1.0]\n"load.pressure_ratio" = [0.01, 0.05]\n'
    )
    out = tmp_path / "s.tsv"
    assert main(["surface", "build", str(spec), "--out", str(out), "-q"]) == 0
    assert len(calls) == 6 and out.is_file() and (tmp_path / "s.tsv.jsonl").is_file()
    assert "every point is used" in capsys.readouterr().out
    # A second build does not replace the table by surprise.
    assert main(["surface", "build", str(spec), "--out", str(out), "-q"]) == 2
    assert "exists" in capsys.readouterr().err
    assert main(["surface", "show", str(out)]) == 0
    text = capsys.readouterr().out
    assert "load.pressure_ratio" in text and "leave-one-out" in text and "1.0" in text
    abacus, against = tmp_path / "a.png", tmp_path / "p.svg"
    code = main(
        ["surface", "show", str(out), "--abacus", str(abacus), "--against-axis", str(against)]
    )
    assert code == 0 and abacus.stat().st_size > 1000 and against.stat().st_size > 1000


def test_cli_build_with_axis_option(tmp_path, monkeypatch, capsys):
    calls: list[tuple[float, float]] = []
    monkeypatch.setattr(build, "solve_point", _stub(calls))
    out = tmp_path / "s.tsv"
    args = ["surface", "build", "--axis", "load.pressure_ratio=0.01,0.02", "--ratios", "1,0.3,0.1"]
    assert main([*args, "--out", str(out), "-q"]) == 2  # the pressure load was not set
    assert "load.mode=pressure" in capsys.readouterr().err
    assert main([*args, "--set", "load.mode=pressure", "--out", str(out), "-q"]) == 0
    assert len(calls) == 6
    assert main(["surface", "build", "--out", str(tmp_path / "t.tsv")]) == 2
    assert "--axis" in capsys.readouterr().err


def test_cli_spec_needs_two_axes(tmp_path, capsys):
    spec = tmp_path / "grid.toml"
    spec.write_text('[axes]\n"cell.modulus_ratio" = [1.0, 0.3]\n')
    assert main(["surface", "build", str(spec), "--out", str(tmp_path / "s.tsv")]) == 2
    assert "exactly two [axes]" in capsys.readouterr().err


def test_a_tied_key_follows_the_second_axis(tmp_path, monkeypatch, capsys):
    """``[tied]`` sets a key equal to the second axis at every point (a cap pressed by
    its height); the surface records it and is looked up whatever that key's value."""
    seen: list[tuple[float, float, float]] = []

    def solve_point(config_data: dict[str, Any], ratio: float) -> dict[str, Any]:
        h = float(config_data["geometry"]["cell_height"])
        seen.append((ratio, h, float(config_data["load"]["displacement"])))
        return {"ratio": ratio, "status": "converged", "reason": "converged",
                "lambda_d": 1.0 + 0.2 * h / ratio}  # fmt: skip

    monkeypatch.setattr(build, "solve_point", solve_point)
    spec = tmp_path / "caps.toml"
    spec.write_text(
        '[fixed]\n"mesh.preset" = "coarse"\n\n[tied]\n"load.displacement" = '
        '"geometry.cell_height"\n\n[axes]\n"cell.modulus_ratio" = [10.0, 1.0, 0.1]\n'
        '"geometry.cell_height" = [0.25, 0.35, 0.5]\n'
    )
    out = tmp_path / "caps.tsv"
    assert main(["surface", "build", str(spec), "--out", str(out), "-q"]) == 0
    assert len(seen) == 9 and all(travel == h for _, h, travel in seen)
    surface = MasterSurface.load(out)
    assert surface.metadata["tied_keys"] == ["load.displacement"]
    assert surface.metadata["label"].endswith("-cap-dh0-cell_height")
    from confiner.curves._surface_shipped import surface_key

    config = Config.from_dict(surface.metadata["config"])
    for travel in (0.2, 0.5):
        assert surface_key(config.with_updates({"load.displacement": travel}), surface.axis) == (
            surface_key(config, surface.axis, surface.metadata["tied_keys"])
        )
    # A [tied] value that is not the second axis, or a tied swept axis: errors.
    bad = spec.read_text().replace(
        '"load.displacement" = "geometry.cell_height"', '"load.displacement" = "cell.nu"'
    )
    spec.write_text(bad)
    assert main(["surface", "build", str(spec), "--out", str(tmp_path / "x.tsv")]) == 2
    assert "[tied] maps keys to the second axis" in capsys.readouterr().err
    with pytest.raises(ConfigError, match="is a swept axis"):
        build_surface(
            Config(), "geometry.cell_height", [0.3, 0.5], [1.0], tied=["cell.modulus_ratio"]
        )
    with pytest.raises(ConfigError, match="not a numeric configuration key"):
        build_surface(Config(), "geometry.cell_height", [0.3, 0.5], [1.0], tied=["load.mode"])
