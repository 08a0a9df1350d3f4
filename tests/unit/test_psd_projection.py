"""The PSD projection of element blocks and the inertia the Newton solver reads.

Projected Newton (``NewtonSettings.convexify``) replaces every indefinite
element or contact block by its nearest positive semi-definite matrix. The
screen must find exactly the indefinite blocks (none among the stress-free
element matrices, whose rigid-body modes give zero pivots), the projection
must leave PSD blocks untouched, and PARDISO must report the inertia that
triggers it.
"""

import numpy as np
import pytest
import scipy.sparse as sp

from confiner import Config
from confiner.fem import _psd
from confiner.fem._psd import indefinite_blocks, project_psd
from confiner.model._build import build_model


def _blocks(seed: int = 0, n: int = 200, size: int = 18) -> tuple[np.ndarray, np.ndarray]:
    """Random symmetric blocks: PSD of rank size - 3 (three zero modes), some shifted."""
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, size, size - 3))
    H = A @ np.swapaxes(A, 1, 2)
    bad = rng.random(n) < 0.2
    H[bad] -= 0.5 * np.eye(size)  # a negative eigenvalue in these
    return H, bad


@pytest.mark.parametrize("compiled", [True, False])
def test_screen_finds_exactly_the_indefinite_blocks(compiled: bool, monkeypatch) -> None:
    if not compiled:
        monkeypatch.setattr(_psd, "compiled_kernels_available", lambda: False)
    elif not _psd.compiled_kernels_available():
        pytest.skip("numba not installed (the `fast` extra)")
    H, bad = _blocks()
    assert np.array_equal(indefinite_blocks(H), bad)


def test_projection_is_psd_and_leaves_psd_blocks_unchanged() -> None:
    H, bad = _blocks(seed=1)
    P = project_psd(H)
    assert np.linalg.eigvalsh(P).min() > -1e-12 * np.abs(H).max()
    assert np.array_equal(P[~bad], H[~bad])
    # The nearest PSD matrix keeps the eigenvectors and the non-negative eigenvalues.
    w, V = np.linalg.eigh(H[bad])
    expected = (V * np.maximum(w, 0.0)[:, None, :]) @ np.swapaxes(V, 1, 2)
    np.testing.assert_allclose(P[bad], expected, atol=1e-12 * np.abs(H).max())
    assert project_psd(H[~bad]) is not None and np.array_equal(project_psd(H[~bad]), H[~bad])


@pytest.mark.parametrize("kinematics", ["axisymmetric", "plane_strain"])
def test_stress_free_element_matrices_are_not_flagged(kinematics: str) -> None:
    """Zero-energy (rigid-body) modes are zero pivots, not negative ones."""
    model = build_model(Config().with_updates({"model.kinematics": kinematics}))
    u = np.zeros(model.problem.n_dofs)
    for body in model.problem.bodies:
        assert not indefinite_blocks(body.element_stiffness(u)).any()


@pytest.mark.parametrize("name", ["pardiso", "superlu"])
def test_linear_solvers_report_the_inertia(name: str) -> None:
    if name == "pardiso":
        pytest.importorskip("pypardiso")
    from confiner.solver._linear import make_linear_solver

    rng = np.random.default_rng(2)
    Q, _ = np.linalg.qr(rng.standard_normal((30, 30)))
    for negatives in (0, 1, 4):
        eig = np.concatenate([-np.linspace(1, 2, negatives), np.linspace(1, 3, 30 - negatives)])
        K = sp.csr_matrix((Q * eig) @ Q.T)
        solver = make_linear_solver(name)
        b = rng.standard_normal(30)
        np.testing.assert_allclose(K @ solver.solve(K, b), b, atol=1e-9)
        assert solver.negative_eigenvalues == negatives


def test_superlu_inertia_matches_pardiso_on_tangents_of_a_soft_solve() -> None:
    """Real tangents (E_cell/E_gel = 0.1, small model), definite and indefinite ones."""
    pytest.importorskip("pypardiso")
    from confiner.solver import NewtonSettings, newton_solve
    from confiner.solver._linear import PardisoSolver, SuperLUSolver

    small = {"mesh.preset": "coarse", "geometry.gel_radius": 10.0, "geometry.gel_height": 10.0}
    model = build_model(Config().with_updates({**small, "cell.modulus_ratio": 0.1}))
    problem = model.problem
    seen = []
    solve = PardisoSolver.solve

    def compare(self, K, b):
        x = solve(self, K, b)
        other = SuperLUSolver()
        other.solve(K, b)
        seen.append((other.negative_eigenvalues, self.negative_eigenvalues))
        return x

    PardisoSolver.solve = compare
    try:
        newton_solve(problem, np.zeros(problem.n_free), 0.05, PardisoSolver(), NewtonSettings())
    finally:
        PardisoSolver.solve = solve
    # SuperLU reports an inertia only when it pivoted on the diagonal (else None).
    reported = [(s, p) for s, p in seen if s is not None]
    assert any(p > 0 for _, p in reported) and any(p == 0 for _, p in reported)
    assert all(s == p for s, p in reported)


def test_a_zero_pivot_with_a_coupling_is_indefinite() -> None:
    """[[0, b], [b, 0]] has eigenvalues +-b: the compiled screen must flag it (it skipped
    zero pivots and reported such blocks PSD, found with the volume penalty's blocks)."""
    from confiner.fem._psd import indefinite_blocks

    blocks = np.array(
        [[[0.0, 1.0], [1.0, 0.0]], [[0.0, 0.0], [0.0, 2.0]], [[1e-20, 0.5], [0.5, 3.0]]]
    )
    assert indefinite_blocks(blocks).tolist() == [True, False, True]
