"""The verification studies behind ``docs/verification.md`` (run by ``make verify``).

Every study is a list of :class:`Case` objects: one forward solve each, on its own
load ramp from the undeformed state, identified by the configuration digest. The
cases run as a sweep (:mod:`confiner.sweep`: parallel worker processes) and every
finished case is written to the sweep store ``runs.jsonl`` at once, so an
interrupted ``make verify`` resumes where it stopped (a case counts as done for
the configuration *and* the code commit, so a rerun on new code recomputes).
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from confiner.config import Config
from confiner.sweep import (
    LocalExecutor,
    Store,
    Task,
    commit_id,
    run_tasks,
    select_rows,
    simulate_point,
)

#: Modulus ratios of the mesh study: stiff, reference, the experimental range and
#: a soft cell (lambda_d ~ 2.2; the shipped curves reach 0.0046, 3x the cost per solve).
MESH_RATIOS = (10.0, 1.0, 0.3, 0.1, 0.01)
#: Uniform refinements of the default mesh (every count x f, every size / f): the
#: family for the observed order and Richardson extrapolation.
MESH_FAMILY = (0.75, 1.0, 1.5, 2.25)
#: Named presets whose error against the extrapolated value is reported.
NAMED_MESHES = ("coarse", "seed")
#: Ratios of the parameter, kinematics and shape studies.
STUDY_RATIOS = (1.0, 0.3, 0.1)
PARAMETER_RATIOS = (0.3, 0.1)

STEP_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("load steps / 2 (first 0.05, max 0.125)", {"solver.initial_step": 0.05,
                                                "solver.max_step": 0.125}),
    ("load steps / 4 (first 0.025, max 0.0625)", {"solver.initial_step": 0.025,
                                                  "solver.max_step": 0.0625}),
    ("Newton rtol 1e-7", {"solver.residual_rtol": 1e-7}),
    ("Newton rtol 1e-11, increment 1e-8", {"solver.residual_rtol": 1e-11,
                                           "solver.increment_atol": 1e-8}),
)  # fmt: skip
CONTACT_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    # A softer penalty closes the gaps more slowly (Uzawa rate ~ k / (k + p)).
    ("penalty 3", {"contact.penalty": 3.0, "contact.max_augmentations": 100}),
    ("penalty 30", {"contact.penalty": 30.0}),
    ("penalty 100", {"contact.penalty": 100.0}),
    ("KKT tolerance 1e-4", {"contact.gap_tolerance": 1e-4}),
    ("KKT tolerance 1e-6", {"contact.gap_tolerance": 1e-6}),
)
#: The near-incompressible cell: nu_cell = 0.499 (gel at the default 0.49), the
#: displacement element on refined meshes and the (stabilised) mixed element on the
#: default one: how much the displacement element's locking moves lambda_d on the
#: confiner mesh, from a stiff to the softest cell.
INCOMPRESSIBLE_BASE: dict[str, Any] = {"cell.nu": 0.499}
INCOMPRESSIBLE_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("mesh x1.5", {"mesh.refinement": 1.5}),
    ("mesh x2.25", {"mesh.refinement": 2.25}),
    ("mixed cell", {"cell.formulation": "mixed"}),
)
INCOMPRESSIBLE_RATIOS = (1.0, 0.3, 0.01)
SHAPE_VARIANTS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("plane strain", {"model.kinematics": "plane_strain"}),
    ("sliding base", {"geometry.cell_base": "sliding"}),
    ("suspended sphere", {"geometry.cell_shape": "suspended_sphere"}),
)


@dataclass(frozen=True)
class Case:
    """One forward solve of a study: dotted-key updates of the default configuration."""

    study: str
    label: str
    ratio: float
    updates: dict[str, Any] = field(default_factory=dict)

    def config(self) -> Config:
        """The validated configuration of this case."""
        return Config().with_updates({**self.updates, "cell.modulus_ratio": self.ratio})

    @property
    def key(self) -> str:
        """Identity in the checkpoint: the configuration digest."""
        return self.config().digest()


def mesh_cases(ratios: Iterable[float] = MESH_RATIOS) -> list[Case]:
    """Default-mesh family and named presets at every ratio."""
    cases = []
    for ratio in ratios:
        for f in MESH_FAMILY:
            cases.append(Case("mesh", f"default x{f:g}", ratio, {"mesh.refinement": f}))
        for name in NAMED_MESHES:
            cases.append(Case("mesh", name, ratio, {"mesh.preset": name}))
    return cases


def variant_cases(
    study: str,
    variants: Iterable[tuple[str, dict[str, Any]]],
    ratios: Iterable[float],
    base: dict[str, Any] | None = None,
) -> list[Case]:
    """The reference (the default configuration with ``base``) and each variant (the
    reference with its updates) at every ratio."""
    ratios, base = list(ratios), dict(base or {})
    cases = [Case(study, "reference", r, dict(base)) for r in ratios]
    for label, updates in variants:
        cases += [Case(study, label, r, {**base, **updates}) for r in ratios]
    return cases


def all_cases() -> list[Case]:
    """Every case of ``make verify`` (duplicates of the reference run once)."""
    return (
        mesh_cases()
        + variant_cases("steps", STEP_VARIANTS, PARAMETER_RATIOS)
        + variant_cases("contact", CONTACT_VARIANTS, PARAMETER_RATIOS)
        + variant_cases("shape", SHAPE_VARIANTS, STUDY_RATIOS)
        + variant_cases(
            "incompressible", INCOMPRESSIBLE_VARIANTS, INCOMPRESSIBLE_RATIOS, INCOMPRESSIBLE_BASE
        )
    )


def solve_case(config_data: dict[str, Any]) -> dict[str, Any]:
    """Run one configuration (in a worker); :func:`confiner.sweep.simulate_point`."""
    return simulate_point(config_data)


def read_runs(path: Path, commit: str | Iterable[str] | None = None) -> dict[str, dict[str, Any]]:
    """Finished runs in a checkpoint by configuration digest (optionally of given commits)."""
    wanted = [commit] if isinstance(commit, str) else None if commit is None else list(commit)
    commits = None if wanted is None else {commit_id(c) for c in wanted}
    runs: dict[str, dict[str, Any]] = {}
    for row in Store(path).rows():
        if "key" in row and (
            commits is None or commit_id(str(row.get("git_commit", ""))) in commits
        ):
            runs[row["key"]] = row
    return runs


def load_runs(
    path: Path, commit: str | None, reuse_commit: str | Sequence[str] | None = None
) -> dict[str, dict[str, Any]]:
    """Rows of ``commit`` plus the converged rows of ``reuse_commit`` (one or several;
    later commits and then ``commit`` win)."""
    reuse = [reuse_commit] if isinstance(reuse_commit, str) else list(reuse_commit or [])
    return select_rows(Store(path).rows(), None, commit, reuse_converged=reuse)


def case_task(case: Case) -> Task:
    """The sweep task of a case: its configuration, ratio and updates recorded; the
    slowest first (CalculiX, then the softest cells)."""
    if case.study == "calculix":
        solve: Callable[[dict[str, Any]], dict[str, Any]] = functools.partial(
            solve_calculix_case, timeout=calculix_timeout(case)
        )
    else:
        solve = solve_case
    return Task(
        case.config(),
        fields={"ratio": case.ratio, "updates": case.updates},
        solve=solve,
        priority=(case.study != "calculix", case.ratio),
    )


def run_cases(
    cases: Iterable[Case],
    checkpoint: str | os.PathLike[str],
    *,
    workers: int = 2,
    commit: str | None = None,
    reuse_commit: str | Sequence[str] | None = None,
    progress: Callable[[Case, dict[str, Any]], None] | None = None,
) -> dict[str, dict[str, Any]]:
    """Solve every case not yet in ``checkpoint`` (for ``commit``); return runs by digest.

    Converged rows of ``reuse_commit`` are reused too (a failed one is recomputed).
    The cases run through :func:`confiner.sweep.run_tasks`: each in a worker
    process (one BLAS/MKL thread each); cases of the ``"calculix"`` study also run
    CalculiX (capped, see ``CALCULIX_CASES``).
    """
    path = Path(checkpoint)
    reuse = [reuse_commit] if isinstance(reuse_commit, str) else list(reuse_commit or [])
    by_key: dict[str, Case] = {}
    for case in cases:
        by_key.setdefault(case.key, case)

    def report(entry: dict[str, Any]) -> None:
        if progress is not None:
            progress(by_key[entry["key"]], entry)

    result = run_tasks(
        [case_task(c) for c in by_key.values()],
        path,
        executor=LocalExecutor(workers, processes=True),
        commit=commit,
        any_commit=commit is None,
        reuse_converged=reuse,
        progress=False,
        label="verify",
        callback=report,
    )
    done = load_runs(path, commit, reuse) if commit is not None else read_runs(path)
    done.update({t.key: e for t, e in zip(result.tasks, result.entries, strict=True) if e})
    return done


#: The small model of the CalculiX cross-check (CalculiX needs minutes per solve on it).
SMALL_MODEL: dict[str, Any] = {
    "mesh.preset": "coarse",
    "geometry.gel_radius": 10.0,
    "geometry.gel_height": 10.0,
}
#: (kinematics, ratio, CalculiX time cap in s). Where CalculiX converges it needs
#: 3-7 min on one core; at 0.3 and 0.1 it did not finish in an earlier 8-10 min
#: (docs/data/calculix_runs.jsonl), so those get a shorter cap.
CALCULIX_CASES: tuple[tuple[str, float, float], ...] = (
    ("axisymmetric", 10.0, 900.0),
    ("axisymmetric", 1.0, 900.0),
    ("axisymmetric", 0.3, 300.0),
    ("axisymmetric", 0.1, 300.0),
    ("plane_strain", 1.0, 900.0),
)


def calculix_cases() -> list[Case]:
    """The small model at the cross-check's kinematics and ratios."""
    return [
        Case("calculix", kin, ratio, {**SMALL_MODEL, "model.kinematics": kin})
        for kin, ratio, _ in CALCULIX_CASES
    ]


def calculix_timeout(case: Case) -> float:
    """CalculiX time cap of a cross-check case (s)."""
    for kin, ratio, cap in CALCULIX_CASES:
        if case.updates.get("model.kinematics") == kin and case.ratio == ratio:
            return cap
    return 600.0


def solve_calculix_case(config_data: dict[str, Any], timeout: float) -> dict[str, Any]:
    """confiner and CalculiX on one configuration (in a worker); never raises."""
    import dataclasses
    import tempfile

    from confiner.verify._calculix import run_calculix

    row = solve_case(config_data)
    config = Config.from_dict(config_data)
    with tempfile.TemporaryDirectory() as tmp:
        try:
            ccx = dataclasses.asdict(run_calculix(config, Path(tmp), timeout=timeout, threads=1))
        except Exception as exc:  # a timeout or a crash is recorded, not hidden
            ccx = {"converged": False, "message": f"{type(exc).__name__}: {exc}",
                   "wall_time_s": timeout}  # fmt: skip
    row["calculix"] = ccx
    return row
