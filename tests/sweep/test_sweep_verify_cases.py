"""``make verify``'s study cases run through the sweep engine, stored per commit."""

from __future__ import annotations

from confiner.verify import _studies
from tests.sweep import _stubs


def test_sweep_verify_cases_resume_per_commit(tmp_path, monkeypatch) -> None:
    monkeypatch.setattr(_studies, "solve_case", _stubs.fake_solve)
    cases = _studies.variant_cases("steps", _studies.STEP_VARIANTS[:1], (0.3, 0.1))
    path = tmp_path / "runs.jsonl"
    seen: list[str] = []

    def progress(case, row):
        seen.append(case.key)

    runs = _studies.run_cases(cases, path, workers=2, commit="abc1234", progress=progress)
    assert sorted(seen) == sorted(c.key for c in cases) and len(runs) == 4
    for case in cases:
        row = runs[case.key]
        assert row["git_commit"] == "abc1234" and row["ratio"] == case.ratio
        assert row["updates"] == case.updates and "finished" in row
        assert row["lambda_d"] == _stubs.fake_solve(case.config().to_dict())["lambda_d"]
    assert _studies.load_runs(path, "abc1234") == runs

    seen.clear()  # the same commit: nothing to do
    assert _studies.run_cases(cases, path, commit="abc1234", progress=progress) == runs
    assert seen == []
    # New code recomputes, unless the old commit's converged rows are reused.
    reused = _studies.run_cases(
        cases, path, commit="def5678", reuse_commit="abc1234", progress=progress
    )
    assert seen == [] and reused == runs
    fresh = _studies.run_cases(cases, path, workers=2, commit="def5678", progress=progress)
    assert sorted(seen) == sorted(c.key for c in cases)
    assert {r["git_commit"] for r in fresh.values()} == {"def5678"}
