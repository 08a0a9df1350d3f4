"""The compiled neo-Hooke kernels give the numpy element routines' numbers.

The numpy routines are the reference: they evaluate the material law
(:class:`~confiner.materials.NeoHooke`, whose tangent is checked against finite
differences in ``test_materials.py``) through the B operator; the kernels use a
closed-form contraction of the tangent (see :mod:`confiner.fem._compiled`).
Agreement to round-off on distorted elements, in both kinematics, shows the
contraction is the same tangent.
"""

import numpy as np
import pytest

from confiner import Config
from confiner.fem import ReducedAssembler, Region, SolidBody, _compiled
from confiner.fem._compiled import compiled_kernels_available, missing_block_entries
from confiner.fem._kinematics import Axisymmetric, PlaneStrain
from confiner.materials import NeoHooke
from confiner.model import build_model, solve
from tests.unit.test_gauss_point_jacobian import FOLDED_BETWEEN_SAMPLES, _element

pytestmark = pytest.mark.skipif(
    not compiled_kernels_available(), reason="numba not installed (the `fast` extra)"
)


def _both(body: SolidBody, u: np.ndarray) -> tuple[dict, dict]:
    """(compiled, numpy) energy, forces, stiffness and min J of ``body`` at ``u``."""
    assert body.compiled
    compiled = {
        "energy": body.energy(u),
        "forces": body.element_forces(u),
        "stiffness": body.element_stiffness(u),
        "min_j": body.min_jacobian(u),
    }
    kernels, body._compiled = body._compiled, None
    try:
        reference = {
            "energy": body.energy(u),
            "forces": body.element_forces(u),
            "stiffness": body.element_stiffness(u),
            "min_j": body.min_jacobian(u),
        }
    finally:
        body._compiled = kernels
    return compiled, reference


def _distorted_body(kinematics, formulation: str = "displacement") -> tuple[SolidBody, np.ndarray]:
    """A 3x2 patch of quad9 elements (off the axis and touching it), strongly deformed."""
    nx, ny = 3, 2
    xs, ys = np.linspace(0.0, 1.5, 2 * nx + 1), np.linspace(0.0, 1.0, 2 * ny + 1)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    points = np.column_stack([X.ravel(), Y.ravel()])
    node = np.arange(len(points)).reshape(X.shape)
    cells = []
    for i in range(nx):
        for j in range(ny):
            a, b = 2 * i, 2 * j
            cells.append(
                [node[a, b], node[a + 2, b], node[a + 2, b + 2], node[a, b + 2],
                 node[a + 1, b], node[a + 2, b + 1], node[a + 1, b + 2], node[a, b + 1],
                 node[a + 1, b + 1]]
            )  # fmt: skip
    material = NeoHooke.from_youngs(1.0, 0.45)
    body = SolidBody(Region(points, np.array(cells)), kinematics, material, formulation=formulation)
    rng = np.random.default_rng(7)
    u = np.zeros(2 * len(points))
    u[0::2] = 0.3 * points[:, 0] * points[:, 1]  # shear-like bulge, r stays >= 0
    u[1::2] = -0.35 * points[:, 1] + 0.1 * points[:, 0] ** 2
    u += 0.02 * rng.standard_normal(u.shape) * (points[:, 0].repeat(2) > 0)
    return body, u


@pytest.mark.parametrize("kinematics", [Axisymmetric(), PlaneStrain()], ids=lambda k: k.name)
def test_kernels_match_numpy_on_distorted_elements(kinematics) -> None:
    body, u = _distorted_body(kinematics)
    compiled, reference = _both(body, u)
    assert 0.05 < reference["min_j"] < 0.5  # a valid, strongly distorted state
    assert compiled["energy"] == pytest.approx(reference["energy"], rel=1e-13)
    scale_f = np.abs(reference["forces"]).max()
    assert np.abs(compiled["forces"] - reference["forces"]).max() <= 1e-13 * scale_f
    scale_k = np.abs(reference["stiffness"]).max()
    assert np.abs(compiled["stiffness"] - reference["stiffness"]).max() <= 1e-13 * scale_k
    assert compiled["min_j"] == pytest.approx(reference["min_j"], rel=1e-13)


def test_kernels_match_numpy_on_the_default_model() -> None:
    problem = build_model(Config()).problem
    u = problem.displacement(np.zeros(problem.n_free), 0.3)
    u += 1e-4 * np.random.default_rng(3).standard_normal(u.shape)
    for body in problem.bodies:
        compiled, reference = _both(body, u)
        assert compiled["energy"] == pytest.approx(reference["energy"], rel=1e-12)
        diff = np.abs(compiled["stiffness"] - reference["stiffness"]).max()
        assert diff <= 1e-12 * np.abs(reference["stiffness"]).max()
        diff = np.abs(compiled["forces"] - reference["forces"]).max()
        assert diff <= 1e-12 * np.abs(reference["forces"]).max()
        assert compiled["min_j"] == pytest.approx(reference["min_j"], rel=1e-13)


@pytest.mark.parametrize("kinematics", [Axisymmetric(), PlaneStrain()], ids=lambda k: k.name)
def test_chunked_and_parallel_kernels_give_the_serial_numbers(kinematics, monkeypatch) -> None:
    """A body above PARALLEL_MIN_ELEMENTS: chunks in parallel == chunks in order, bitwise;
    both equal the one-range kernels to round-off (the energy's summation order)."""
    body, u = _distorted_body(kinematics)
    kernels = body._compiled

    def evaluate() -> dict:
        return {
            "energy": kernels.energy(u),
            "forces": kernels.element_forces(u),
            "stiffness": kernels.element_stiffness(u),
            "convex": kernels.element_stiffness(u, convex=True),
            "min_j": kernels.min_jacobian(u),
        }

    whole = evaluate()
    monkeypatch.setattr(_compiled, "PARALLEL_MIN_ELEMENTS", 2)
    monkeypatch.setattr(_compiled, "CHUNKS", 4)
    body, u = _distorted_body(kinematics)  # the ranges are fixed at construction
    kernels = body._compiled
    assert len(kernels._chunks()[0]) == 5
    monkeypatch.setenv("CONFINER_KERNEL_THREADS", "1")
    assert not kernels._chunks()[1]
    serial = evaluate()
    monkeypatch.setenv("CONFINER_KERNEL_THREADS", "2")
    assert kernels._chunks()[1]
    parallel = evaluate()
    for key in whole:
        assert np.array_equal(parallel[key], serial[key]), key
    assert serial["energy"] == pytest.approx(whole["energy"], rel=1e-14)
    for key in ("forces", "stiffness", "convex", "min_j"):
        assert np.array_equal(serial[key], whole[key]), key


def test_inverted_states_are_caught_by_the_kernels() -> None:
    body, problem = _element()
    assert body.compiled
    u = FOLDED_BETWEEN_SAMPLES  # J > 0 at every sample, J = -0.19 at a Gauss point
    assert body.min_jacobian(u) < -0.1
    assert problem.min_jacobian(u) < -0.1
    assert body.energy(u) == np.inf
    bad = np.full(18, np.nan)
    assert np.isnan(body.min_jacobian(bad))  # NaN propagates, as numpy's min does


def test_mixed_formulation_uses_the_kernels_for_its_deviatoric_part() -> None:
    mixed, u = _distorted_body(Axisymmetric(), formulation="mixed")
    assert mixed.compiled
    compiled, reference = _both(mixed, u)
    assert compiled["energy"] == pytest.approx(reference["energy"], rel=1e-13)
    scale_k = np.abs(reference["stiffness"]).max()
    assert np.abs(compiled["stiffness"] - reference["stiffness"]).max() <= 1e-13 * scale_k


def test_compiled_scatter_equals_bincount_assembly() -> None:
    problem = build_model(Config()).problem
    assembler: ReducedAssembler = problem.assembler
    assert assembler._scatter is not None
    u = problem.displacement(np.zeros(problem.n_free), 0.2)
    K_e = [b.element_stiffness(u) for b in problem.bodies]
    fast = assembler.matrix(K_e)
    scatter, assembler._scatter = assembler._scatter, None
    try:
        slow = assembler.matrix(K_e)
    finally:
        assembler._scatter = scatter
    assert np.array_equal(fast.indptr, slow.indptr)
    assert np.array_equal(fast.indices, slow.indices)
    assert np.array_equal(fast.data, slow.data)  # same summation order: bitwise equal


@pytest.mark.parametrize("large_zone", [False, True], ids=["summed-first", "grown-first"])
def test_contact_blocks_scattered_straight_into_the_pattern(monkeypatch, large_zone) -> None:
    """The contact stencils of a real contact state: scattered by CSR position (compiled
    path) or summed on the local index first (numpy path), the same matrix. New couplings
    are summed on the local index first (a small zone) or grow the pattern entry by entry
    (a zone above ``LOCAL_SUM_LIMIT``, the 3D gel-cell pair's): the same matrix too."""
    import confiner.fem._assembly as assembly

    if large_zone:
        monkeypatch.setattr(assembly, "LOCAL_SUM_LIMIT", 0)
    config = Config().with_updates({"mesh.preset": "coarse", "load.displacement": 0.3})
    model = build_model(config)
    result = solve(model)
    assert result.converged
    problem = model.problem
    u = result.steps[-1].u
    for contact in problem.contacts:
        contact.multiplier = contact.pressure(problem.positions(u)) + 0.1
    assembler: ReducedAssembler = problem.assembler
    x = problem.positions(u)
    blocks = [(d, h) for c in problem.contacts for d, _, h in c.contribution(x).blocks if len(d)]
    assert sum(len(d) for d, _ in blocks) > 20
    zero = [np.zeros((b.n_cells, 18, 18)) for b in problem.bodies]
    first = assembler.matrix(zero, blocks=blocks)  # may grow the pattern
    n1 = len(assembler._local_reduced) + 1
    table = assembler._compiled_table()
    for d, v in assembler._local_blocks(blocks):  # now every entry is in it
        assert len(missing_block_entries(d, v, table, n1)) == 0
    direct = assembler.matrix(zero, blocks=blocks)
    scatter, assembler._scatter = assembler._scatter, None
    try:
        summed = assembler.matrix(zero, blocks=blocks)
    finally:
        assembler._scatter = scatter
    scale = abs(summed).max()
    assert scale > 0
    assert abs(direct - summed).max() <= 1e-14 * scale
    assert abs(first - summed).max() <= 1e-14 * scale


def test_compiled_projection_matches_numpy(monkeypatch) -> None:
    """Gel-cell gaps, gradients and Hessians with the compiled projection and without."""
    problem = build_model(Config()).problem
    u = 1e-3 * np.random.default_rng(5).standard_normal(problem.n_dofs)
    x = problem.positions(u)
    mortar = [c for c in problem.contacts if hasattr(c, "_compute_point_gaps")]
    assert mortar

    def evaluate() -> list[tuple[np.ndarray, ...]]:
        out = []
        for c in mortar:
            c._cache = None
            pg = c._compute_point_gaps(x)
            out.append((pg.gap, pg.grad, pg.hess, c._point_distances(x), c.weighted_gaps(x)))
        return out

    compiled = evaluate()
    monkeypatch.setenv("CONFINER_NO_NUMBA", "1")
    reference = evaluate()
    n_near = 0
    for got, want in zip(compiled, reference, strict=True):
        n_near += int(np.count_nonzero(want[1].any(axis=1)))
        for a, b in zip(got, want, strict=True):
            assert np.abs(a - b).max() <= 1e-12 * max(np.abs(b).max(), 1.0)
    assert n_near > 20  # the check covers many projected points


def test_compiled_point_gaps_match_numpy_beyond_the_curve_end(monkeypatch) -> None:
    """The gel lowered past the glass: its points next to the cell's base corner lie
    beyond the end of the cell's master curve (the distance to its end node, the other
    branch of the gap)."""
    from confiner.contact._curve import project_curve

    problem = build_model(Config().with_updates({"mesh.preset": "coarse"})).problem
    gel = next(b for b in problem.bodies if b.name == "gel")
    u = np.zeros(problem.n_dofs)
    u[2 * np.unique(gel.cells) + 1] = -0.55
    u += 1e-3 * np.random.default_rng(11).standard_normal(u.shape)
    x = problem.positions(u)
    mortar = [c for c in problem.contacts if hasattr(c, "_compute_point_gaps")]
    n_end = 0
    for c in mortar:
        p = c.surface.point_positions(x)
        near = np.flatnonzero(c._point_distances(x) < c.near)
        seg, xi = project_curve(c.curve, p[near], x)
        last = c.curve.n_segments - 1
        n_end += int(np.count_nonzero(((seg == 0) & (xi <= 0)) | ((seg == last) & (xi >= 1))))
        c._cache = None
        got = c._compute_point_gaps(x)
        monkeypatch.setenv("CONFINER_NO_NUMBA", "1")
        want = c._compute_point_gaps(x)
        monkeypatch.delenv("CONFINER_NO_NUMBA")
        for a, b in ((got.gap, want.gap), (got.grad, want.grad), (got.hess, want.hess)):
            assert np.abs(a - b).max() <= 1e-12 * max(np.abs(b).max(), 1.0)
        assert np.array_equal(got.nodes, want.nodes)
        c._cache = None  # the line-search path: the same gaps, bitwise
        assert np.array_equal(c._point_distances(x), got.gap)
    assert n_end > 5


def test_forked_children_run_serial_kernels() -> None:
    """GNU OpenMP is not fork-safe: a forked worker never enters a parallel kernel."""
    import multiprocessing

    from confiner import _jit

    context = multiprocessing.get_context("fork")
    with context.Pool(1) as pool:
        assert pool.apply(_jit.kernel_threads) == 1


def test_force_blocks_are_the_gradient_of_contribution() -> None:
    """The residual path's contact gradient (no Hessians) equals contribution()'s."""
    problem = build_model(Config().with_updates({"mesh.preset": "coarse"})).problem
    gel = next(b for b in problem.bodies if b.name == "gel")
    u = np.zeros(problem.n_dofs)
    u[2 * np.unique(gel.cells) + 1] = -0.52  # gel into the cell and onto the glass
    x = problem.positions(u)
    touched = 0
    for c in problem.contacts:
        c.multiplier = c.multiplier + 0.05
        full = np.zeros(problem.n_dofs)
        for dofs, grad, _ in c.contribution(x).blocks:
            full += np.bincount(dofs.ravel(), weights=grad.ravel(), minlength=problem.n_dofs)
        fast = np.zeros(problem.n_dofs)
        for dofs, grad in c.force_blocks(x):
            fast += np.bincount(dofs.ravel(), weights=grad.ravel(), minlength=problem.n_dofs)
        assert np.array_equal(fast, full)
        touched += int(np.count_nonzero(full))
    assert touched > 20
