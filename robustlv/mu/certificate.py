"""The LMI certificate of a mu upper bound and its eigenvalue check.

All functions work on the square padded problem of a
:class:`~robustlv.mu.blocks.BlockStructure` and on stacks (k, N, N).
"""

import numpy as np
import scipy.linalg

from robustlv.mu.errors import MuError


def _herm(x):
    return 0.5 * (x + np.conj(np.swapaxes(x, -1, -2)))


def lmi_matrix(m, d, g, beta):
    """Left-hand side ``M^H D M + j (G M - M^H G) - beta^2 D`` (Hermitian)."""
    mh = np.conj(np.swapaxes(m, -1, -2))
    beta2 = np.asarray(beta, dtype=float)[..., None, None] ** 2
    return _herm(mh @ d @ m + 1j * (g @ m - mh @ g) - beta2 * d)


def lmi_scale(m, d, g, beta):
    """Size of the terms of the LMI, to which its eigenvalue check is relative."""
    beta2 = np.asarray(beta, dtype=float) ** 2
    mh = np.conj(np.swapaxes(m, -1, -2))
    return (np.linalg.norm(mh @ d @ m, axis=(-2, -1)) + 2 * np.linalg.norm(g @ m, axis=(-2, -1))
            + beta2 * np.linalg.norm(d, axis=(-2, -1)))


def scaling_cholesky(d):
    """``L`` lower triangular with ``D = L L^H`` (of the Hermitian part of ``D``).

    Raises
    ------
    MuError
        If ``D`` is not positive definite.
    """
    try:
        return np.linalg.cholesky(_herm(d))
    except np.linalg.LinAlgError as exc:
        raise MuError("D scaling: found a matrix that is not positive definite; expected D > 0.") from exc


def lmi_beta(m, d, g):
    """Smallest beta for which fixed ``D > 0``, ``G`` satisfy the LMI.

    Solves the generalised eigenvalue problem
    ``beta^2 = lambda_max(L^{-1} (M^H D M + j (G M - M^H G)) L^{-H})``,
    ``D = L L^H``, and returns ``sqrt(max(beta^2, 0))`` for one matrix.

    Raises
    ------
    MuError
        If ``D`` is not positive definite.
    """
    chol = scaling_cholesky(d)
    mh = m.conj().T
    a = _herm(mh @ d @ m + 1j * (g @ m - mh @ g))
    left = scipy.linalg.solve_triangular(chol, a, lower=True)
    pencil = scipy.linalg.solve_triangular(chol, left.conj().T, lower=True)
    return float(np.sqrt(max(np.linalg.eigvalsh(_herm(pencil))[-1], 0.0)))


def certify(m, d, g, beta, rtol):
    """A ``beta' >= beta (1 + rtol)`` (close to it) that passes the eigenvalue check.

    The check is ``lambda_max(M^H D M + j (G M - M^H G) - beta'^2 D) <=
    rtol * scale``, with ``scale`` the size of the terms (:func:`lmi_scale`).
    Where it fails, ``beta'^2`` is raised by ``(lambda_max + rtol * scale) /
    lambda_min(D)``, which makes the LMI hold in exact arithmetic, and the
    check is repeated.

    Parameters
    ----------
    m, d, g : ndarray (k, N, N)
        Padded matrices and scalings.
    beta : ndarray (k,)
        Candidate bounds.
    rtol : float
        Relative tolerance of the check.

    Returns
    -------
    ndarray (k,)
        Certified bounds.

    Raises
    ------
    MuError
        If the check cannot be passed (``D`` not positive definite).
    """
    # The relative margin keeps a bound that is tight in exact arithmetic above
    # a lower bound that rounding puts on the other side.
    beta = np.array(beta, dtype=float) * (1 + rtol)
    d_min = np.linalg.eigvalsh(_herm(d))[..., 0]
    if np.any(d_min <= 0):
        raise MuError("D scaling: found a matrix that is not positive definite; expected D > 0.")
    for _ in range(8):
        worst = np.linalg.eigvalsh(lmi_matrix(m, d, g, beta))[..., -1]
        tol = rtol * lmi_scale(m, d, g, beta)
        failed = worst > tol
        if not np.any(failed):
            return beta
        raise_by = (worst + 2 * tol) / d_min
        beta = np.where(failed, np.sqrt(beta**2 + np.where(failed, raise_by, 0.0)), beta)
    raise MuError("mu upper bound: the LMI certificate failed its eigenvalue check; "
                  "expected a scaling D, G satisfying it.")
