"""A master-curve build resumes from its checkpoint across step-control changes."""

from typing import Any

import confiner.curves._build as build
from confiner import Config


def _stub(calls: list[float]):
    def solve_point(config_data: dict[str, Any], ratio: float) -> dict[str, Any]:
        calls.append(ratio)
        return {"ratio": ratio, "status": "converged", "reason": "converged", "lambda_d": 1.0}

    return solve_point


def test_resume_ignores_step_controls_but_not_tolerances(tmp_path, monkeypatch) -> None:
    checkpoint = tmp_path / "points.jsonl"
    ratios = [1.0, 0.3, 0.1]
    calls: list[float] = []
    monkeypatch.setattr(build, "solve_point", _stub(calls))

    old = Config().with_updates({"solver.max_iterations": 40})
    build.compute_points(old, ratios, checkpoint=checkpoint)
    assert sorted(calls) == sorted(ratios)

    calls.clear()  # another iteration budget: the same curve, nothing to recompute
    points = build.compute_points(Config(), ratios, checkpoint=checkpoint)
    assert calls == []
    assert [p["ratio"] for p in points] == ratios

    calls.clear()  # a tolerance is part of the answer: everything is recomputed
    tighter = Config().with_updates({"solver.residual_rtol": 1e-10})
    build.compute_points(tighter, ratios, checkpoint=checkpoint)
    assert sorted(calls) == sorted(ratios)


def test_points_of_the_same_configuration_win(tmp_path, monkeypatch) -> None:
    checkpoint = tmp_path / "points.jsonl"
    calls: list[float] = []
    monkeypatch.setattr(build, "solve_point", _stub(calls))
    other = Config().with_updates({"solver.max_iterations": 40})
    build.compute_points(other, [0.5], checkpoint=checkpoint)
    build.compute_points(Config(), [0.7], checkpoint=checkpoint)
    key = build.curve_key(Config())
    this_hash = build.curve_base_config(Config()).digest()
    done = build.read_checkpoint(checkpoint, this_hash, key)
    assert set(done) == {0.5, 0.7}
    assert done[0.7]["config_hash"] == this_hash
    assert done[0.5]["config_hash"] != this_hash  # borrowed from the other step controls
    assert build.read_checkpoint(checkpoint, this_hash).keys() == {0.7}
