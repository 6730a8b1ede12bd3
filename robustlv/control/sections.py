"""The compiled sum of a partial-fraction expansion over a frequency grid (numba), for
:class:`robustlv.control.modal.PartialFractions`.

At each ``w`` of the grid, with ``d = a0 - w^2 + j a1 w`` and ``1 / d = u - j v`` (``u = (a0 - w^2) / |d|^2``,
``v = a1 w / |d|^2``), a second-order section ``(alpha s + beta) / (s^2 + a1 s + a0)`` at ``s = j w`` is
``(beta u + alpha w v) + j (alpha w u - beta v)``, and a real pole ``p`` with residue ``R`` gives
``R / (j w - p) = (-p R - j w R) / (p^2 + w^2)``. The loops accumulate every section and pole into each output and
input pair in IEEE arithmetic (no fast-math), one grid point after the other in a fixed order: the same sum,
to rounding, as the matrix products of the same expansion, without their ``(frequencies x sections)`` temporaries.
"""

import numpy as np
from numba import njit


@njit(cache=True)
def sections_response(omega, a0, a1, alpha, beta, poles, residues):
    """``H(j w) - D`` on ``omega`` of the sections ``(a0, a1, alpha, beta)`` and real ``poles`` with their
    ``residues`` (module text), shape ``(len(omega), columns)``."""
    columns = alpha.shape[1]
    real = np.zeros((omega.size, columns))
    imag = np.zeros((omega.size, columns))
    for i in range(omega.size):
        w = omega[i]
        w2 = w * w
        for k in range(a0.size):
            dr = a0[k] - w2
            di = a1[k] * w
            inverse = 1.0 / (dr * dr + di * di)
            u = dr * inverse
            v = di * inverse
            for c in range(columns):
                real[i, c] += u * beta[k, c] + w * v * alpha[k, c]
                imag[i, c] += w * u * alpha[k, c] - v * beta[k, c]
        for k in range(poles.size):
            inverse = 1.0 / (poles[k] * poles[k] + w2)
            for c in range(columns):
                real[i, c] -= poles[k] * inverse * residues[k, c]
                imag[i, c] -= w * inverse * residues[k, c]
    return real + 1j * imag
