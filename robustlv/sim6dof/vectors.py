"""Cross products of 3-vectors and of rows of ``n x 3`` arrays, without numpy.cross's per-call overhead."""

import numpy as np


def cross(a, b):
    """``a x b`` for 3-vectors, or row by row for ``n x 3`` arrays (either may be a single 3-vector)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if a.ndim == 1 and b.ndim == 1:
        return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])
    a, b = np.broadcast_arrays(np.atleast_2d(a), np.atleast_2d(b))
    return np.column_stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]])
