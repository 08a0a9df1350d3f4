"""Sparse assembly into the reduced (free-DOF) system with a pattern computed once."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from confiner.fem._compiled import (
    compiled_kernels_available,
    local_position_table,
    missing_block_entries,
    scatter_add,
    scatter_blocks,
)

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Largest (local DOFs + 1)^2 for which new contact couplings are summed on a dense
#: local index before they join the pattern (the 2D contact zones). Above it (the 3D
#: gel-cell zone: 5000+ local DOFs, a 28 M-entry sum per new coupling) the missing
#: entries grow the pattern first and the blocks are scattered straight into it.
LOCAL_SUM_LIMIT = 4_000_000


class ReducedAssembler:
    """Scatter element matrices straight into CSR storage of the free DOFs.

    Parameters
    ----------
    reduced_index : ndarray of int, shape (n_dofs,)
        For every global DOF its index among the free DOFs, or -1 if prescribed.
    element_dofs : sequence of ndarray, each shape (E_b, n_b)
        Global DOFs of the elements of each body.
    extra_blocks : sequence of ndarray of int
        Global DOF sets whose full coupling is added to the pattern up front.
    extra_dofs : ndarray of int, optional
        Every global DOF that extra (contact) entries can touch. The entries are
        then summed on this small dense index before they are located in the
        pattern (many contact entries share a position).

    Notes
    -----
    The CSR pattern is kept as sorted ``row * n + col`` keys; each assembly is one
    ``np.bincount`` over the element entries, so there is no Python loop over
    elements and no COO-to-CSR conversion per Newton step. Extra (contact)
    entries that fall outside the pattern *grow* it: the pattern is the union of
    the element couplings and every contact coupling met so far. It changes only
    when a contact stencil reaches new nodes, so the linear solver's symbolic
    analysis is reused between those events. (Reserving the full coupling of the
    whole contact zone instead made the default model's factorisation 1.6x
    slower: a dense 276 x 276 block.)
    """

    def __init__(
        self,
        reduced_index: IntArray,
        element_dofs: Sequence[IntArray],
        extra_blocks: Sequence[IntArray] = (),
        extra_dofs: IntArray | None = None,
    ) -> None:
        self.reduced_index = np.asarray(reduced_index, dtype=np.int64)
        self.n_free = int(self.reduced_index.max()) + 1
        self._local: IntArray | None = None
        if extra_dofs is not None:
            red = np.unique(self.reduced_index[np.asarray(extra_dofs)])
            self._local_reduced = red[red >= 0]
            self._local = np.full(self.n_free, -1, dtype=np.int64)
            self._local[self._local_reduced] = np.arange(len(self._local_reduced))
            # Global DOF -> local index; prescribed DOFs go to a dummy slot n (dropped),
            # DOFs outside the zone to -1 (an error if an entry reaches them).
            n_local = len(self._local_reduced)
            self._local_global = np.full(len(self.reduced_index), -1, dtype=np.int64)
            self._local_global[self.reduced_index < 0] = n_local
            free_zone = np.flatnonzero(self.reduced_index >= 0)
            in_zone = self._local[self.reduced_index[free_zone]]
            self._local_global[free_zone[in_zone >= 0]] = in_zone[in_zone >= 0]
        self._masks: list[NDArray[np.bool_]] = []
        keys = []
        for dofs in element_dofs:
            red = self.reduced_index[dofs]
            rows = np.repeat(red[:, :, None], red.shape[1], axis=2)
            cols = np.repeat(red[:, None, :], red.shape[1], axis=1)
            mask = (rows >= 0) & (cols >= 0)
            self._masks.append(mask)
            keys.append(rows[mask] * self.n_free + cols[mask])
        self._body_keys = np.concatenate(keys)
        for block in extra_blocks:
            red = self.reduced_index[np.unique(block)]
            red = red[red >= 0]
            keys.append((red[:, None] * self.n_free + red[None, :]).ravel())
        self.pattern_changes = 0
        self._local_table: IntArray | None = None  # see _local_positions
        self._block_table: IntArray | None = None  # see _compiled_table
        self._scatter: list[IntArray] | None = None
        all_keys = np.sort(np.concatenate(keys))  # sort + neighbour test: 5x faster than unique
        self._set_pattern(all_keys[np.concatenate([[True], all_keys[1:] != all_keys[:-1]])])
        self.pattern_changes = 0
        self._element_dofs = [np.asarray(d) for d in element_dofs]

    def _sum_on_local(self, r: IntArray, c: IntArray, v: Array) -> tuple[IntArray, Array]:
        """Sum entries (reduced rows/cols) sharing a position; returns (keys, values)."""
        if self._local is None:
            return r * self.n_free + c, v
        lr, lc = self._local[r], self._local[c]
        if np.any(lr < 0) or np.any(lc < 0):
            raise ValueError("extra matrix entries outside the declared extra_dofs")
        n = len(self._local_reduced)
        dense: Array = np.bincount(lr * n + lc, weights=v, minlength=n * n).astype(float)
        flat = np.flatnonzero(dense)
        rows = self._local_reduced[flat // n]
        cols = self._local_reduced[flat % n]
        return rows * self.n_free + cols, dense[flat]

    def _reduced_entries(
        self, rows: IntArray, cols: IntArray, vals: Array
    ) -> tuple[IntArray, Array]:
        """Global (row, col, value) entries as (keys, values) among the free DOFs.

        Prescribed rows and columns are dropped; entries are summed on the local
        index when there is one.
        """
        r, c = self.reduced_index[rows], self.reduced_index[cols]
        keep = (r >= 0) & (c >= 0)
        return self._sum_on_local(r[keep], c[keep], vals[keep])

    def _sum_blocks_on_local(
        self, blocks: Sequence[tuple[IntArray, Array]]
    ) -> tuple[IntArray, Array]:
        """Sum dense blocks (global DOFs (k, m), values (k, m, m)) on the local index.

        Returns the nonzero sums as (flat local index i * n + j, value).
        """
        assert self._local is not None
        n = len(self._local_reduced)
        total = np.zeros((n + 1) * (n + 1))
        for dofs, values in blocks:
            if len(dofs) == 0:
                continue
            local = self._local_global[dofs]
            if np.any(local < 0):
                raise ValueError("extra matrix entries outside the declared extra_dofs")
            flat = local[:, :, None] * (n + 1) + local[:, None, :]
            total += np.bincount(flat.ravel(), weights=values.ravel(), minlength=total.size)
        dense = total.reshape(n + 1, n + 1)[:n, :n].ravel()
        flat = np.flatnonzero(dense)
        return flat, dense[flat]

    def _local_keys(self, flat: IntArray) -> IntArray:
        """Pattern keys of flat local indices i * n + j."""
        n = len(self._local_reduced)
        return self._local_reduced[flat // n] * self.n_free + self._local_reduced[flat % n]

    def _local_positions(self, flat: IntArray) -> IntArray:
        """CSR positions of flat local indices (-1 where outside the pattern).

        A table of every local pair's position is kept per pattern: a gather
        instead of a search of the whole pattern per assembly.
        """
        n = len(self._local_reduced)
        if self._scatter is not None:  # compiled: the (n + 1)^2 table, one pass to build
            return self._compiled_table()[(flat // n) * (n + 1) + flat % n]
        if self._local_table is None:
            self._local_table = self._find(self._local_keys(np.arange(n * n)))
        return self._local_table[flat]

    def _compiled_table(self) -> IntArray:
        """The CSR position of every pair of local DOFs, flat (n + 1)^2 (-1: not in the
        pattern; -2: the prescribed DOFs' dummy slot), built per pattern in one compiled
        pass over the local rows: a gather instead of a search per assembly."""
        assert self._local is not None
        if self._block_table is None:
            self._block_table = local_position_table(
                self.indptr, self.indices, self._local_reduced, self._local
            )
        return self._block_table

    def _local_blocks(
        self, blocks: Sequence[tuple[IntArray, Array]]
    ) -> list[tuple[IntArray, Array]]:
        """The blocks with their DOFs on the local index (the dummy slot for prescribed)."""
        out = []
        for dofs, values in blocks:
            local = self._local_global[dofs]
            if np.any(local < 0):
                raise ValueError("extra matrix entries outside the declared extra_dofs")
            out.append((np.ascontiguousarray(local), values))
        return out

    def _find(self, key: IntArray) -> IntArray:
        """Positions of ``key`` in the pattern, -1 where absent."""
        pos = np.searchsorted(self._keys, key)
        inside = pos < self.nnz
        found = np.zeros(len(key), dtype=bool)
        found[inside] = self._keys[pos[inside]] == key[inside]
        return np.where(found, pos, -1)

    def _grow(self, missing: IntArray) -> None:
        """Add keys that are not in the pattern yet (renumbers every position)."""
        new = np.unique(missing)
        if len(new):
            at = np.searchsorted(self._keys, new)
            # Old position i moves up by the number of new keys inserted at or before it.
            old_to_new = (
                np.arange(self.nnz) + np.cumsum(np.bincount(at, minlength=self.nnz + 1))[:-1]
            )
            self._set_pattern(np.insert(self._keys, at, new), old_to_new)

    def _set_pattern(self, keys: IntArray, old_to_new: IntArray | None = None) -> None:
        """Adopt the sorted unique ``keys`` as the CSR pattern.

        ``old_to_new`` maps the positions of the previous pattern onto the new
        one when it only gained keys (then no search of the body entries).
        """
        self._keys = keys
        self._local_table = None
        self._block_table = None
        if old_to_new is None:
            self._inverse = np.searchsorted(keys, self._body_keys)
        else:
            self._inverse = old_to_new[self._inverse]
        if compiled_kernels_available():
            # Each body's element entries -> CSR position (-1: a prescribed row or column),
            # for one compiled pass over the element matrices instead of mask + bincount.
            self._scatter = []
            start = 0
            for mask in self._masks:
                pos = np.full(mask.size, -1, dtype=np.int64)
                count = int(mask.sum())
                pos[mask.ravel()] = self._inverse[start : start + count]
                start += count
                self._scatter.append(pos)
        else:
            self._scatter = None
        self.nnz = len(keys)
        rows_u = keys // self.n_free
        self.indices = (keys % self.n_free).astype(np.int32)
        self.indptr = np.zeros(self.n_free + 1, dtype=np.int32)
        np.cumsum(np.bincount(rows_u, minlength=self.n_free), out=self.indptr[1:])
        self.pattern_changes += 1

    def matrix(
        self,
        element_matrices: Sequence[Array],
        coo: tuple[IntArray, IntArray, Array] | None = None,
        blocks: Sequence[tuple[IntArray, Array]] = (),
    ) -> sp.csr_matrix:
        """Assemble the reduced matrix.

        Parameters
        ----------
        element_matrices : sequence of ndarray
            One (E_b, n_b, n_b) array per body.
        coo : (rows, cols, values), optional
            Further entries in global DOF numbering (contact); prescribed rows
            and columns are dropped, entries outside the pattern extend it.
        blocks : sequence of (dofs, values), optional
            Further dense blocks in global DOF numbering, ``dofs`` of shape (k, m)
            and ``values`` (k, m, m) (contact stencils). With ``extra_dofs`` they
            are summed on the local index straight from the blocks (no COO
            triplets of every block entry); otherwise they join ``coo``.
        """
        parts: list[tuple[IntArray, Array]] = []
        if coo is not None and len(coo[0]):
            parts.append(self._reduced_entries(*coo))
        blocks = [b for b in blocks if len(b[0])]
        local_sums: tuple[IntArray, Array] | None = None
        local_blocks: list[tuple[IntArray, Array]] = []
        grow_local: IntArray | None = None
        if blocks and self._local is not None and self._scatter is not None:
            # Compiled: the blocks go straight into the CSR data through the local
            # position table; new couplings are summed on the local index first (small
            # zones), or grow the pattern entry by entry (large ones).
            n1 = len(self._local_reduced) + 1
            local_blocks = self._local_blocks(blocks)
            table = self._compiled_table()
            new = [missing_block_entries(d, v, table, n1) for d, v in local_blocks]
            missing_local = np.concatenate(new) if new else np.zeros(0, np.int64)
            if len(missing_local) and n1 * n1 <= LOCAL_SUM_LIMIT:
                local_sums = self._sum_blocks_on_local(blocks)
                local_blocks = []
            elif len(missing_local):
                pairs = np.unique(missing_local)
                grow_local = (
                    self._local_reduced[pairs // n1] * self.n_free + self._local_reduced[pairs % n1]
                )
        elif blocks and self._local is not None:
            local_sums = self._sum_blocks_on_local(blocks)
        elif blocks:
            parts += [
                self._reduced_entries(
                    np.repeat(d, d.shape[1], axis=1).ravel(), np.tile(d, (1, d.shape[1])).ravel(),
                    v.ravel(),
                )
                for d, v in blocks
            ]  # fmt: skip
        coo_key = np.concatenate([k for k, _ in parts]) if parts else None
        # Entries outside the pattern grow it (renumbering every position) before any
        # position is taken.
        missing = []
        if coo_key is not None:
            missing.append(coo_key[self._find(coo_key) < 0])
        if local_sums is not None:
            flat = local_sums[0]
            missing.append(self._local_keys(flat[self._local_positions(flat) < 0]))
        if grow_local is not None:
            missing.append(grow_local)
        if missing:
            self._grow(np.concatenate(missing))
        extra: list[tuple[IntArray, Array]] = []
        if coo_key is not None:
            extra.append((self._find(coo_key), np.concatenate([v for _, v in parts])))
        if local_sums is not None:
            extra.append((self._local_positions(local_sums[0]), local_sums[1]))
        data: Array
        if self._scatter is not None:
            data = np.zeros(self.nnz)
            for k, pos in zip(element_matrices, self._scatter, strict=True):
                scatter_add(pos, np.ascontiguousarray(k).reshape(-1), data)
            if local_blocks:
                table = self._compiled_table()  # rebuilt if the pattern grew
                n1 = len(self._local_reduced) + 1
                for local, vals in local_blocks:
                    scatter_blocks(local, vals, table, n1, data)
        else:
            values = np.concatenate(
                [k[m] for k, m in zip(element_matrices, self._masks, strict=True)]
            )
            data = np.bincount(self._inverse, weights=values, minlength=self.nnz).astype(float)
        for positions, vals in extra:
            # A few thousand entries: an unbuffered add, not a pass over all nnz.
            np.add.at(data, positions, vals)
        return sp.csr_matrix((data, self.indices, self.indptr), shape=(self.n_free, self.n_free))

    def full_vector(self, element_vectors: Sequence[Array], n_dofs: int) -> Array:
        """Assemble a global (all-DOF) vector from one (E_b, n_b) array per body."""
        out = np.zeros(n_dofs)
        for vec, dofs in zip(element_vectors, self._element_dofs, strict=True):
            out += np.bincount(dofs.ravel(), weights=vec.ravel(), minlength=n_dofs)
        return out

    def reduce_vector(self, full: Array) -> Array:
        """Restrict a global vector to the free DOFs."""
        free = self.reduced_index >= 0
        out = np.zeros(self.n_free)
        out[self.reduced_index[free]] = full[free]
        return out
