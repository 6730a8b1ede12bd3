"""Lower bound by a local search over the parameters of a perturbation.

With real blocks the power iteration can stall (the eigenvalues of
``M Delta`` are rarely real when ``M`` is complex), and even when it does not,
its perturbation is only a start. mu is

    mu(M) = 1 / min { ||Delta|| : det(I - M Delta) = 0 },

and the minimum is searched directly: SLSQP (SciPy) over the block
parameters (a real ``delta_i`` per real block, a complex ``c_i`` per complex
scalar, a complex ``c_i`` times the fixed rank-one direction of the start on
full blocks) and ``t``, minimising ``t`` subject to ``|param_i| <= t`` and
``lambda(M Delta) = 1`` for the eigenvalue nearest 1. Optionally the
frequency is a variable too (``M`` a function of ``omega`` on an interval):
a peak of real mu can be a spike narrower than any grid. Each result is
verified by :func:`robustlv.mu.lower.verified_lower`.
"""

import warnings

import numpy as np
import scipy.linalg
import scipy.optimize

from robustlv.mu.blocks import ComplexFull, RealScalar
from robustlv.mu.lower import verified_lower


class _Parametrisation:
    """Block parameters <-> structured Delta, around a starting perturbation."""

    def __init__(self, structure, start):
        self.structure = structure
        self.slices, self.kinds, self.directions = [], [], []
        r0 = c0 = 0
        for block in structure.blocks:
            r, c = block.shape
            self.slices.append((slice(r0, r0 + r), slice(c0, c0 + c)))
            part = start[r0:r0 + r, c0:c0 + c]
            if isinstance(block, ComplexFull):
                norm = np.linalg.norm(part, 2)
                self.directions.append(part / norm if norm > 0 else np.eye(r, c))
            else:
                self.directions.append(np.eye(r))
            self.kinds.append("real" if isinstance(block, RealScalar) else "complex")
            r0, c0 = r0 + r, c0 + c
        self.size = sum(1 if k == "real" else 2 for k in self.kinds)

    def vector(self, delta):
        values = []
        for (rows, cols), kind, direction in zip(self.slices, self.kinds, self.directions):
            part = delta[rows, cols]
            value = np.vdot(direction, part) / np.vdot(direction, direction)
            values.extend([value.real] if kind == "real" else [value.real, value.imag])
        return np.array(values)

    def matrix(self, x):
        delta = np.zeros(self.structure.delta_shape, dtype=complex)
        k = 0
        for (rows, cols), kind, direction in zip(self.slices, self.kinds, self.directions):
            value = x[k] if kind == "real" else x[k] + 1j * x[k + 1]
            k += 1 if kind == "real" else 2
            delta[rows, cols] = value * direction
        return delta

    def eigen_derivatives(self, left_m, right):
        """``d lambda / d x_k = (y^H M) dDelta/dx_k x`` for each parameter (unnormalised)."""
        values = []
        for (rows, cols), kind, direction in zip(self.slices, self.kinds, self.directions):
            value = left_m[rows] @ direction @ right[cols]
            values.extend([value] if kind == "real" else [value, 1j * value])
        return np.array(values)

    def margin_jacobian(self, x, t):
        rows, k = [], 0
        for kind in self.kinds:
            if kind == "real":
                for sign in (-1.0, 1.0):
                    row = np.zeros(self.size + 1)
                    row[k], row[self.size] = sign, 1.0
                    rows.append(row)
                k += 1
            else:
                row = np.zeros(self.size + 1)
                row[k], row[k + 1], row[self.size] = -2 * x[k], -2 * x[k + 1], 2 * t
                rows.append(row)
                k += 2
        return np.array(rows)

    def norm_margins(self, x, t):
        """``t - |param|`` (real) and ``t^2 - |c|^2`` (complex), all >= 0 when feasible."""
        margins, k = [], 0
        for kind in self.kinds:
            if kind == "real":
                margins.extend([t - x[k], t + x[k]])
                k += 1
            else:
                margins.append(t * t - x[k] ** 2 - x[k + 1] ** 2)
                k += 2
        return np.array(margins)


def local_search(structure, matrix_at, starts, omega_bracket=None, omega_start=None):
    """Local search for the smallest destabilising structured perturbation.

    Parameters
    ----------
    structure : BlockStructure
    matrix_at : callable
        ``matrix_at(omega) -> ndarray (n, m)`` (original size); ``omega`` is
        None when ``omega_bracket`` is None.
    starts : sequence of ndarray (m, n)
        Starting structured perturbations (their full-block directions are kept).
    omega_bracket : tuple (lo, hi), optional
        Search the frequency on this interval as well.
    omega_start : float, optional
        Starting frequency (middle of the bracket by default).

    Returns
    -------
    lower : float
        Verified lower bound (0 when no start reached a singular ``I - M Delta``).
    delta : ndarray or None
        The perturbation attaining it.
    omega : float or None
        The frequency at which it is attained.
    """
    free_omega = omega_bracket is not None
    if free_omega:
        lo, hi = omega_bracket
        scale = max(hi - lo, 1e-300)
        omega0 = 0.5 * (lo + hi) if omega_start is None else omega_start
    best = (0.0, None, None)
    for start in starts:
        par = _Parametrisation(structure, start)
        p = par.size

        def unpack(x, par=par, p=p):
            return x[:p], x[p], (lo + x[p + 1] * scale) if free_omega else None

        last = {}

        def nearest_eigen(x, par=par, unpack=unpack, last=last):
            # SLSQP asks for the constraint and its Jacobian at the same point: one eigen-solve serves both.
            key = x.tobytes()
            if last.get("key") != key:
                params, _, omega = unpack(x)
                m = matrix_at(omega)
                ev, left, right = scipy.linalg.eig(m @ par.matrix(params), left=True, right=True)
                j = int(np.argmin(np.abs(ev - 1.0)))
                last.update(key=key, value=(ev[j], left[:, j], right[:, j], m, params, omega))
            return last["value"]

        def eigen_gap(x):
            value = nearest_eigen(x)[0]
            return np.array([value.real - 1.0, value.imag])

        def eigen_jacobian(x, p=p, par=par):
            # First-order perturbation of a simple eigenvalue: d lambda = y^H dM Delta x / (y^H x), with
            # dM = M dDelta for the parameters and dM = (dM / d omega) d omega (by a difference) for the frequency.
            value, left, right, m, params, omega = nearest_eigen(x)
            denominator = np.vdot(left, right)
            denominator = denominator if abs(denominator) > 1e-300 else 1e-300
            grad = np.zeros(x.size, dtype=complex)
            grad[:p] = par.eigen_derivatives(np.conj(left) @ m, right) / denominator
            if free_omega:
                h = 1e-7 if x[p + 1] + 1e-7 <= 1.0 else -1e-7
                dm = (matrix_at(omega + h * scale) - m) / h
                grad[p + 1] = np.conj(left) @ dm @ (par.matrix(params) @ right) / denominator
            return np.vstack([grad.real, grad.imag])

        def margins(x, par=par, p=p):
            return par.norm_margins(x[:p], x[p])

        def margins_jacobian(x, par=par, p=p):
            jac = par.margin_jacobian(x[:p], x[p])
            return np.hstack([jac, np.zeros((jac.shape[0], x.size - p - 1))])

        x0 = list(par.vector(start)) + [max(structure.block_norm(start), 1e-300)]
        if free_omega:
            x0.append((omega0 - lo) / scale)
        bounds = [(None, None)] * p + [(0, None)] + ([(0.0, 1.0)] if free_omega else [])
        constraints = [{"type": "eq", "fun": eigen_gap, "jac": eigen_jacobian},
                       {"type": "ineq", "fun": margins, "jac": margins_jacobian}]
        objective_grad = np.zeros(len(x0))
        objective_grad[p] = 1.0
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sol = scipy.optimize.minimize(lambda x, p=p: x[p], np.array(x0), method="SLSQP",
                                          jac=lambda x: objective_grad, bounds=bounds,
                                          constraints=constraints,
                                          options={"maxiter": 100, "ftol": 1e-12})
        params, _, omega = unpack(sol.x)
        m = matrix_at(omega)
        lower, attaining = verified_lower(structure, m[None], par.matrix(params)[None], real_tol=1e-7)
        residual = np.linalg.svd(np.eye(m.shape[0]) - m @ attaining[0], compute_uv=False)[-1]
        if lower[0] > best[0] and residual <= 1e-6:
            best = (float(lower[0]), attaining[0], omega)
    return best
