"""Block structures of the uncertainty Delta for mu-analysis.

A structure is a tuple of blocks along the diagonal of Delta:

- ``RealScalar(n)``: ``delta * I_n`` with ``delta`` real (a repeated real
  parameter),
- ``ComplexScalar(n)``: ``delta * I_n`` with ``delta`` complex,
- ``ComplexFull(rows, cols)``: a full complex ``rows x cols`` block.

Delta is ``(sum rows) x (sum cols)`` and ``M`` is ``(sum cols) x (sum rows)``,
so that ``I - M Delta`` is square; this is the convention of MATLAB's
``mussv`` (``BlockStructure`` rows ``[-n 0]``, ``[n 0]``, ``[r c]``).

Internally every full block is padded with zero rows/columns of ``M`` to the
square size ``max(rows, cols)``: ``det(I - M Delta)`` and both bounds are
unchanged by the padding, and every block of the padded problem is square,
so the scalings ``D``, ``G`` of the padded problem are square block-diagonal
matrices.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from robustlv.mu.errors import MuError


@dataclass(frozen=True)
class RealScalar:
    """Repeated real scalar block ``delta * I_size``, ``delta`` real."""

    size: int = 1

    @property
    def shape(self) -> tuple[int, int]:
        return (self.size, self.size)


@dataclass(frozen=True)
class ComplexScalar:
    """Repeated complex scalar block ``delta * I_size``, ``delta`` complex."""

    size: int = 1

    @property
    def shape(self) -> tuple[int, int]:
        return (self.size, self.size)


@dataclass(frozen=True)
class ComplexFull:
    """Full complex block of Delta, ``rows x cols`` (square when ``cols`` is None)."""

    rows: int
    cols: int | None = None

    def __post_init__(self):
        if self.cols is None:
            object.__setattr__(self, "cols", self.rows)

    @property
    def shape(self) -> tuple[int, int]:
        return (self.rows, self.cols)


def _positive_int(value, what):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise MuError(f"{what}: found {value!r}; expected a positive integer.")
    return int(value)


@dataclass(frozen=True)
class BlockStructure:
    """The block-diagonal structure of Delta.

    Build it with :meth:`from_blocks` (readable) or :meth:`from_mussv`
    (MATLAB ``mussv`` convention).

    Attributes
    ----------
    blocks : tuple of RealScalar, ComplexScalar, ComplexFull
        The diagonal blocks of Delta, in order.
    """

    blocks: tuple

    def __post_init__(self):
        if len(self.blocks) == 0:
            raise MuError("block structure: found no blocks; expected at least one block.")
        for k, block in enumerate(self.blocks):
            if not isinstance(block, (RealScalar, ComplexScalar, ComplexFull)):
                raise MuError(
                    f"block structure, block {k}: found {block!r}; expected "
                    "RealScalar, ComplexScalar or ComplexFull."
                )
            for size in block.shape:
                _positive_int(size, f"block structure, block {k} size")

    @classmethod
    def from_blocks(cls, blocks: Iterable[RealScalar | ComplexScalar | ComplexFull]) -> BlockStructure:
        """Structure from a sequence of blocks, e.g.
        ``BlockStructure.from_blocks([RealScalar(3), ComplexScalar(2), ComplexFull(2, 1)])``."""
        return cls(tuple(blocks))

    @classmethod
    def from_mussv(cls, blk: ArrayLike) -> BlockStructure:
        """Structure from MATLAB ``mussv``'s ``BlockStructure`` matrix.

        Each row ``[-n, 0]`` is a repeated real scalar of size n, ``[n, 0]`` a
        repeated complex scalar, ``[r, c]`` (c > 0) a full complex r x c block.
        The row ``[1, 1]`` is a 1x1 full block, i.e. a complex scalar.
        """
        rows = np.atleast_2d(np.asarray(blk))
        if rows.ndim != 2 or rows.shape[1] != 2 or not np.all(rows == np.round(rows)):
            raise MuError(
                f"mussv block structure: found {np.asarray(blk).tolist()!r}; expected an "
                "integer array of rows [-n, 0], [n, 0] or [r, c]."
            )
        blocks = []
        for r, c in rows.astype(int):
            if r < 0 and c == 0:
                blocks.append(RealScalar(-r))
            elif r > 0 and c == 0:
                blocks.append(ComplexScalar(r))
            elif r > 0 and c > 0:
                blocks.append(ComplexFull(r, c))
            else:
                raise MuError(
                    f"mussv block structure row: found [{r}, {c}]; expected [-n, 0] (real), "
                    "[n, 0] (complex scalar) or [r, c] with r, c > 0 (full block)."
                )
        return cls(tuple(blocks))

    def to_mussv(self) -> np.ndarray:
        """The MATLAB ``mussv`` ``BlockStructure`` matrix of this structure."""
        rows = []
        for block in self.blocks:
            if isinstance(block, RealScalar):
                rows.append([-block.size, 0])
            elif isinstance(block, ComplexScalar):
                rows.append([block.size, 0])
            else:
                rows.append(list(block.shape))
        return np.array(rows, dtype=int)

    @property
    def delta_shape(self) -> tuple[int, int]:
        """Shape of Delta: ``(sum rows, sum cols)``."""
        return (sum(b.shape[0] for b in self.blocks), sum(b.shape[1] for b in self.blocks))

    @property
    def matrix_shape(self) -> tuple[int, int]:
        """Shape ``M`` must have: ``(sum cols, sum rows)`` of Delta."""
        rows, cols = self.delta_shape
        return (cols, rows)

    @property
    def is_real(self) -> bool:
        """True when every block is a real scalar."""
        return all(isinstance(b, RealScalar) for b in self.blocks)

    @property
    def is_complex(self) -> bool:
        """True when no block is real."""
        return not any(isinstance(b, RealScalar) for b in self.blocks)

    @cached_property
    def padded_sizes(self) -> np.ndarray:
        """Size of each block once full blocks are padded square."""
        return np.array([max(b.shape) for b in self.blocks], dtype=int)

    @cached_property
    def padded_offsets(self) -> np.ndarray:
        return np.concatenate([[0], np.cumsum(self.padded_sizes)[:-1]]).astype(int)

    @property
    def padded_size(self) -> int:
        return int(self.padded_sizes.sum())

    @cached_property
    def _index_maps(self):
        row_index, col_index = [], []
        for block, offset in zip(self.blocks, self.padded_offsets):
            delta_rows, delta_cols = block.shape
            row_index.extend(range(offset, offset + delta_cols))
            col_index.extend(range(offset, offset + delta_rows))
        return np.array(row_index, dtype=int), np.array(col_index, dtype=int)

    @property
    def matrix_row_index(self) -> np.ndarray:
        """Padded index of each row of ``M`` (each column of Delta)."""
        return self._index_maps[0]

    @property
    def matrix_col_index(self) -> np.ndarray:
        """Padded index of each column of ``M`` (each row of Delta)."""
        return self._index_maps[1]

    def kind_mask(self, kind: type) -> np.ndarray:
        """Boolean (N, N) mask of the diagonal blocks of the padded problem of a kind."""
        n = self.padded_size
        mask = np.zeros((n, n), dtype=bool)
        for block, offset, size in zip(self.blocks, self.padded_offsets, self.padded_sizes):
            if isinstance(block, kind):
                mask[offset:offset + size, offset:offset + size] = True
        return mask

    @cached_property
    def scalar_mask(self) -> np.ndarray:
        """Mask of the repeated-scalar blocks, where ``D`` is a full Hermitian block."""
        return self.kind_mask(RealScalar) | self.kind_mask(ComplexScalar)

    @cached_property
    def real_mask(self) -> np.ndarray:
        """Mask of the real blocks, where ``G`` may be non-zero."""
        return self.kind_mask(RealScalar)

    @cached_property
    def full_membership(self) -> np.ndarray:
        """(N, n_full) 0/1 matrix: padded index -> full block, where ``D = d I``."""
        full = [k for k, b in enumerate(self.blocks) if isinstance(b, ComplexFull)]
        member = np.zeros((self.padded_size, len(full)))
        for j, k in enumerate(full):
            offset, size = self.padded_offsets[k], self.padded_sizes[k]
            member[offset:offset + size, j] = 1.0
        return member

    @property
    def diagonal_scalings(self) -> bool:
        """True when ``D`` and ``G`` of the padded problem are diagonal (no repeated scalars)."""
        return all(isinstance(b, ComplexFull) or b.size == 1 for b in self.blocks)

    def check_matrix(self, matrix: ArrayLike, what: str = "M") -> np.ndarray:
        """Return ``matrix`` as a complex array (n, m) or (k, n, m) of the right shape.

        Raises
        ------
        MuError
            If the trailing shape is not :attr:`matrix_shape` or values are not finite.
        """
        array = np.asarray(matrix)
        if array.ndim not in (2, 3) or array.shape[-2:] != self.matrix_shape:
            raise MuError(
                f"{what}: found an array of shape {array.shape}; expected "
                f"{self.matrix_shape} or (k, {self.matrix_shape[0]}, {self.matrix_shape[1]}) "
                f"for the block structure {self.to_mussv().tolist()} (M is (sum cols) x "
                "(sum rows) of Delta)."
            )
        if not np.all(np.isfinite(array)):
            raise MuError(f"{what}: found non-finite entries (inf or nan); expected finite numbers.")
        return array.astype(complex)

    def pad(self, matrix: np.ndarray) -> np.ndarray:
        """Zero-pad ``M`` (..., sum cols, sum rows) to the square padded problem (..., N, N)."""
        n = self.padded_size
        padded = np.zeros(matrix.shape[:-2] + (n, n), dtype=complex)
        padded[..., self.matrix_row_index[:, None], self.matrix_col_index[None, :]] = matrix
        return padded

    def unpad_delta(self, padded_delta: np.ndarray) -> np.ndarray:
        """Delta (..., sum rows, sum cols) from a padded (..., N, N) perturbation."""
        return padded_delta[..., self.matrix_col_index[:, None], self.matrix_row_index[None, :]]

    def unpad_scalings(self, padded_d: np.ndarray, padded_g: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Original-size scalings ``(D_left, D_right, G)`` from padded ``D``, ``G``.

        ``D_left`` acts on the rows of ``M`` (sum cols of Delta), ``D_right`` on
        its columns (sum rows of Delta), ``G`` is (sum rows) x (sum cols).
        """
        rows, cols = self.matrix_row_index, self.matrix_col_index
        d_left = padded_d[..., rows[:, None], rows[None, :]]
        d_right = padded_d[..., cols[:, None], cols[None, :]]
        g = padded_g[..., cols[:, None], rows[None, :]]
        return d_left, d_right, g

    def block_norm(self, delta: np.ndarray) -> np.ndarray:
        """``max_i sigma_max(Delta_i)`` over the blocks of an original-size Delta."""
        norms, r0, c0 = [], 0, 0
        for block in self.blocks:
            r, c = block.shape
            norms.append(np.linalg.norm(delta[..., r0:r0 + r, c0:c0 + c], ord=2, axis=(-2, -1)))
            r0, c0 = r0 + r, c0 + c
        return np.max(np.stack(norms, axis=-1), axis=-1)
