"""Fixed-pattern reduced assembly against SciPy's COO assembly."""

import numpy as np
import pytest
import scipy.sparse as sp

from confiner.fem import ReducedAssembler


def test_matches_coo_assembly_with_prescribed_dofs() -> None:
    rng = np.random.default_rng(0)
    n_dofs, n_elem, n_loc = 40, 15, 6
    dofs = np.array([rng.choice(n_dofs, n_loc, replace=False) for _ in range(n_elem)])
    Ke = rng.normal(size=(n_elem, n_loc, n_loc))
    Ke = Ke + np.swapaxes(Ke, 1, 2)
    reduced = np.arange(n_dofs)
    fixed = np.array([0, 5, 17])
    free = np.setdiff1d(np.arange(n_dofs), fixed)
    reduced[fixed] = -1
    reduced[free] = np.arange(len(free))
    asm = ReducedAssembler(reduced, [dofs], extra_blocks=[np.array([1, 2, 3])])
    extra = (np.array([1, 2]), np.array([3, 1]), np.array([2.5, -1.0]))
    K = asm.matrix([Ke], extra).toarray()
    rows = np.repeat(dofs, n_loc, axis=1).ravel()
    cols = np.tile(dofs, (1, n_loc)).ravel()
    full = sp.coo_matrix((Ke.ravel(), (rows, cols)), shape=(n_dofs, n_dofs)).toarray()
    full[1, 3] += 2.5
    full[2, 1] += -1.0
    assert np.allclose(K, full[np.ix_(free, free)], atol=1e-13)
    f = asm.full_vector([rng.normal(size=(n_elem, n_loc))], n_dofs)
    assert np.allclose(asm.reduce_vector(f), f[free])


def test_contact_entries_grow_the_pattern_and_sum_on_the_local_index() -> None:
    """Entries outside the element pattern extend it (once) and land where COO puts them."""
    rng = np.random.default_rng(1)
    n_dofs, n_loc = 30, 4
    dofs = np.array([np.arange(i, i + n_loc) for i in range(0, 24, 3)])  # a banded chain
    Ke = rng.normal(size=(len(dofs), n_loc, n_loc))
    reduced = np.arange(n_dofs)
    zone = np.array([0, 1, 2, 26, 27, 28, 29])
    rows = np.array([0, 28, 28, 2, 0, 29])  # couples the two ends of the chain, repeats
    cols = np.array([28, 0, 28, 29, 28, 2])
    vals = rng.normal(size=len(rows))
    expected = sp.coo_matrix(
        (Ke.ravel(), (np.repeat(dofs, n_loc, axis=1).ravel(), np.tile(dofs, (1, n_loc)).ravel())),
        shape=(n_dofs, n_dofs),
    ).toarray()
    np.add.at(expected, (rows, cols), vals)
    for extra_dofs in (None, zone):
        asm = ReducedAssembler(reduced, [dofs], extra_dofs=extra_dofs)
        nnz0 = asm.nnz
        K = asm.matrix([Ke], (rows, cols, vals))
        assert asm.nnz > nnz0 and asm.pattern_changes == 1
        assert np.allclose(K.toarray(), expected, atol=1e-13)
        K2 = asm.matrix([Ke], (rows, cols, vals))  # same couplings: pattern kept
        assert asm.pattern_changes == 1 and np.array_equal(K2.indices, K.indices)


def test_dense_blocks_match_their_coo_triplets() -> None:
    """Contact stencils passed as dense blocks land where their COO triplets would."""
    rng = np.random.default_rng(2)
    n_dofs, n_loc = 30, 4
    dofs = np.array([np.arange(i, i + n_loc) for i in range(0, 24, 3)])
    Ke = rng.normal(size=(len(dofs), n_loc, n_loc))
    reduced = np.arange(n_dofs)
    reduced[[1, 27]] = -1  # prescribed DOFs inside the zone are dropped
    reduced[reduced >= 0] = np.arange(n_dofs - 2)
    zone = np.array([0, 1, 2, 3, 26, 27, 28, 29])
    stencils = np.array([[0, 1, 28, 29], [2, 3, 26, 27], [0, 0, 29, 28]])  # repeats too
    values = rng.normal(size=(3, 4, 4))
    rows = np.repeat(stencils, 4, axis=1).ravel()
    cols = np.tile(stencils, (1, 4)).ravel()
    for extra_dofs in (None, zone):
        via_coo = ReducedAssembler(reduced, [dofs], extra_dofs=extra_dofs)
        via_blocks = ReducedAssembler(reduced, [dofs], extra_dofs=extra_dofs)
        K_coo = via_coo.matrix([Ke], (rows, cols, values.ravel())).toarray()
        K_blocks = via_blocks.matrix([Ke], blocks=[(stencils, values)]).toarray()
        assert np.allclose(K_blocks, K_coo, atol=1e-13)
        assert via_blocks.pattern_changes == 1


def test_blocks_outside_the_declared_zone_are_an_error() -> None:
    dofs = np.arange(8).reshape(2, 4)
    asm = ReducedAssembler(np.arange(8), [dofs], extra_dofs=np.array([0, 1]))
    with pytest.raises(ValueError, match="extra_dofs"):
        asm.matrix([np.ones((2, 4, 4))], blocks=[(np.array([[0, 7]]), np.ones((1, 2, 2)))])


def test_successive_growth_keeps_every_entry_in_place() -> None:
    """Patterns grown step by step (COO and blocks in one call) equal one built at once.

    A growth renumbers the positions of all earlier entries (mapped, not searched
    again); a wrong shift would put element entries in the wrong column.
    """
    rng = np.random.default_rng(3)
    n_dofs, n_loc = 40, 4
    dofs = np.array([np.arange(i, i + n_loc) for i in range(0, 34, 3)])
    Ke = rng.normal(size=(len(dofs), n_loc, n_loc))
    reduced = np.arange(n_dofs)
    reduced[[5, 33]] = -1
    reduced[reduced >= 0] = np.arange(n_dofs - 2)
    zone = np.array([0, 1, 2, 3, 4, 5, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39])
    element_part = sp.coo_matrix(
        (Ke.ravel(), (np.repeat(dofs, n_loc, axis=1).ravel(), np.tile(dofs, (1, n_loc)).ravel())),
        shape=(n_dofs, n_dofs),
    ).toarray()
    free = reduced >= 0
    grown = ReducedAssembler(reduced, [dofs], extra_dofs=zone)
    for step in range(4):
        stencils = rng.choice(zone, size=(2, 3))
        values = rng.normal(size=(2, 3, 3))
        rows, cols = rng.choice(zone, size=2), rng.choice(zone, size=2)
        vals = rng.normal(size=2)
        K = grown.matrix([Ke], (rows, cols, vals), blocks=[(stencils, values)]).toarray()
        this = element_part.copy()
        np.add.at(this, (rows, cols), vals)
        for s, v in zip(stencils, values, strict=True):
            np.add.at(this, (s[:, None], s[None, :]), v)
        assert np.allclose(K, this[np.ix_(free, free)], atol=1e-13), step
    assert grown.pattern_changes >= 2
    K_again = grown.matrix([Ke]).toarray()  # no extras: just the elements, in the grown pattern
    assert np.allclose(K_again, element_part[np.ix_(free, free)], atol=1e-13)
