"""Lower bound for purely real structures by a local search over the parameters.

For real blocks ``delta_i I`` and a complex ``M`` the eigenvalues of
``M Delta`` are rarely real, so the power iteration stalls. Real mu is

    mu(M) = 1 / min { max_i |delta_i| : det(I - M Delta(delta)) = 0 },

and the minimum is searched directly: SLSQP (SciPy) over ``(delta, t)``
minimising ``t`` subject to ``|delta_i| <= t`` and ``Re, Im det(I - M
Delta) = 0``, from several starts. Optionally the frequency is a variable
too (``M`` a function of ``omega`` on an interval): a peak of real mu can be
a spike narrower than any grid. Each result is verified by
:func:`robustlv.mu.lower.verified_lower`.
"""

import warnings

import numpy as np
import scipy.optimize

from robustlv.mu.lower import verified_lower


def _delta_matrix(structure, params):
    sizes = [b.size for b in structure.blocks]
    return np.diag(np.repeat(params, sizes)).astype(complex)


def real_search(structure, matrix_at, start_params, omega_bracket=None, omega_start=None):
    """Local search for a destabilising real perturbation.

    Parameters
    ----------
    structure : BlockStructure
        Purely real structure.
    matrix_at : callable
        ``matrix_at(omega) -> ndarray (n, n)``; ``omega`` is ignored when
        ``omega_bracket`` is None.
    start_params : sequence of ndarray (n_blocks,)
        Starting perturbations ``delta``.
    omega_bracket : tuple (lo, hi), optional
        Search the frequency on this interval as well.
    omega_start : float, optional
        Starting frequency (middle of the bracket by default).

    Returns
    -------
    lower : float
        Verified lower bound (0 when no start reached a singular ``I - M Delta``).
    delta : ndarray
        The perturbation attaining it.
    omega : float or None
        The frequency of ``M`` at which it is attained.
    """
    n_par = len(structure.blocks)
    free_omega = omega_bracket is not None
    if free_omega:
        lo, hi = omega_bracket
        omega0 = 0.5 * (lo + hi) if omega_start is None else omega_start
        scale = max(hi - lo, 1e-300)

    def unpack(x):
        omega = (lo + x[n_par + 1] * scale) if free_omega else None
        return x[:n_par], x[n_par], omega

    def det_parts(x):
        params, _, omega = unpack(x)
        m = matrix_at(omega)
        value = np.linalg.det(np.eye(m.shape[0]) - m @ _delta_matrix(structure, params))
        return np.array([value.real, value.imag])

    constraints = [
        {"type": "eq", "fun": det_parts},
        {"type": "ineq", "fun": lambda x: np.concatenate([x[n_par] - x[:n_par], x[n_par] + x[:n_par]])},
    ]
    bounds = [(None, None)] * n_par + [(0, None)] + ([(0.0, 1.0)] if free_omega else [])
    best = (0.0, None, None)
    for start in start_params:
        x0 = list(start) + [np.max(np.abs(start))]
        if free_omega:
            x0.append((omega0 - lo) / scale)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sol = scipy.optimize.minimize(lambda x: x[n_par], np.array(x0), method="SLSQP",
                                          bounds=bounds, constraints=constraints,
                                          options={"maxiter": 200, "ftol": 1e-12})
        params, _, omega = unpack(sol.x)
        m = matrix_at(omega)
        delta = _delta_matrix(structure, params)
        lower, attaining = verified_lower(structure, m[None], delta[None], real_tol=1e-7)
        if lower[0] > best[0] and np.linalg.svd(np.eye(m.shape[0]) - m @ attaining[0],
                                                 compute_uv=False)[-1] <= 1e-6:
            best = (float(lower[0]), attaining[0], omega)
    return best
