"""Frequency response of a state-space system at many frequencies at once.

``G(j w) = C (j w I - A)^-1 B + D``. When ``A`` has a well-conditioned
eigenvector basis, ``A = V Lambda V^-1`` (computed once) gives

    G(j w) = (C V) diag(1 / (j w - lambda_i)) (V^-1 B) + D,

which for all frequencies together is one matrix product of the
resolvents ``1 / (j w - lambda_i)`` (k, n) with the residues (n, p*m). The rounding error
of this modal form grows with ``cond(V)``; beyond ``MODAL_CONDITION_MAX``
the response is python-control's (a Hessenberg solve per frequency, slycot's
``tb05ad``).
"""

from __future__ import annotations

import control
import numpy as np
from numpy.typing import ArrayLike

from robustlv.mu.errors import MuError

MODAL_CONDITION_MAX = 1e5
"""Largest ``cond(V)`` for which the modal form is used (error ~ eps cond(V))."""


def response_function(system):
    """A function ``omega -> G(j omega)`` (k, outputs, inputs) for a continuous StateSpace.

    The eigen-decomposition (or the fallback decision) is made once, so that
    repeated calls at a few frequencies (a peak search) cost only the product.

    Raises
    ------
    MuError
        If the system is not a continuous ``control.StateSpace``.
    """
    if not isinstance(system, control.StateSpace):
        raise MuError(f"system: found {type(system).__name__}; expected a control.StateSpace.")
    if system.dt not in (0, None):
        raise MuError(f"system: found a discrete-time system (dt = {system.dt}); "
                      "expected a continuous-time one (dt = 0).")
    a, b, c, d = (np.asarray(x) for x in (system.A, system.B, system.C, system.D))
    if a.shape[0] == 0:
        return lambda omega: np.broadcast_to(d.astype(complex), (omega.size,) + d.shape).copy()
    eigenvalues, vectors = np.linalg.eig(a)
    if np.linalg.cond(vectors) > MODAL_CONDITION_MAX:
        def evaluate(omega):
            response = np.asarray(system.frequency_response(omega, squeeze=False).complex)
            return np.moveaxis(response, -1, 0).reshape((omega.size,) + d.shape)
        return evaluate
    right = np.linalg.solve(vectors, b)
    # Residue of each mode: (C v_i)(w_i^H B), so G is one (k, n) @ (n, p*m) product.
    residues = ((c @ vectors).T[:, :, None] * right[:, None, :]).reshape(a.shape[0], -1)

    def evaluate(omega):
        with np.errstate(divide="ignore", invalid="ignore"):
            resolvent = 1.0 / (1j * omega[:, None] - eigenvalues[None, :])
        return (resolvent @ residues).reshape((omega.size,) + d.shape) + d
    return evaluate


def frequency_response(system: control.StateSpace, omega: ArrayLike) -> np.ndarray:
    """Frequency response ``G(j w)`` of a continuous ``control.StateSpace``.

    Parameters
    ----------
    system : control.StateSpace
        Continuous-time system (``dt`` 0 or None).
    omega : array_like (k,)
        Frequencies, rad/s.

    Returns
    -------
    ndarray (k, outputs, inputs)
        ``C (j w I - A)^-1 B + D`` at each frequency.

    Raises
    ------
    MuError
        If the system is not a continuous StateSpace, the frequencies are not
        finite, or ``j w`` is an eigenvalue of ``A``.

    Examples
    --------
    >>> import control, numpy as np
    >>> sys = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])
    >>> frequency_response(sys, [0.0, 1.0])[:, 0, 0]
    array([1. +0.j , 0.5-0.5j])
    """
    evaluate = response_function(system)
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    if omega.ndim != 1 or not np.all(np.isfinite(omega)):
        raise MuError(f"omega: found {omega.shape} values with non-finite entries or extra axes; "
                      "expected a 1-D array of finite frequencies in rad/s.")
    response = evaluate(omega)
    if not np.all(np.isfinite(response)):
        raise MuError("system: found j*omega on an eigenvalue of A (a pole on the imaginary "
                      "axis at a requested frequency); expected no poles at those frequencies.")
    return response
