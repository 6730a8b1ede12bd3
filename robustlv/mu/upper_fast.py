"""Fast mixed-mu upper bound, vectorised over a stack of matrices.

The bound is the D,G-scaling bound of Fan, Tits & Doyle (1991) in the form of
Young, Newlin & Doyle (1995): ``mu(M) <= beta`` if some ``D > 0`` commuting
with Delta and Hermitian ``G`` (non-zero on the real blocks only) satisfy

    M^H D M + j (G M - M^H G) - beta^2 D <= 0.

With ``D = T^H T``, ``Mt = T M T^-1`` and ``Gt = T^-H G T^-1`` the smallest
such beta is ``sqrt(lambda_max(H))``, ``H = Mt^H Mt + j (Gt Mt - Mt^H Gt)``.
The optimisation minimises a smoothed ``lambda_max(H)`` (log-sum-exp of the
eigenvalues at a temperature lowered in stages from 1e-3 to 1e-6 of
``lambda_max``), started from Osborne balancing of the block norms of ``M``
or from a neighbouring frequency's solution. With diagonal scalings (no
repeated scalars) each matrix of the stack runs its own BFGS over
``(log t, Gt)``, ``T = diag(t)``, vectorised across the stack; with
repeated scalars the update is a gradient step ``T <- expm(K) T`` (``K``
Hermitian, block-structured) and ``Gt <- Gt - alpha dGt``. Any ``D``, ``G``
gives a valid bound, so the result is an upper bound whatever the
optimisation reached; it is tight to the extent it converged.
"""

import numpy as np

from robustlv.mu.certificate import _herm


def _ct(x):
    return np.conj(np.swapaxes(x, -1, -2))


def _block_norms(structure, matrix_abs2, axis):
    """Sum of |M_ij|^2 over rows (axis=-2) or columns (axis=-1), per padded block."""
    sums = matrix_abs2.sum(axis=axis)
    return np.stack([sums[..., o:o + s].sum(axis=-1) for o, s in
                     zip(structure.padded_offsets, structure.padded_sizes)], axis=-1)


def osborne_scaling(structure, m, iterations=12):
    """Per-block diagonal scaling ``t`` (k, N) from Osborne balancing of ``|M|``.

    Balances the Frobenius norms of each block's rows and columns of
    ``diag(t) M diag(t)^-1`` (Osborne 1960), the classical cheap start for
    the D-scaling bound.
    """
    sizes = structure.padded_sizes
    log_t = np.zeros(m.shape[:-2] + (len(sizes),))
    abs2 = np.abs(m) ** 2
    expand = np.repeat(np.arange(len(sizes)), sizes)
    tiny = 1e-300
    for _ in range(iterations):
        t = np.exp(log_t)[..., expand]
        scaled = abs2 * (t[..., :, None] / t[..., None, :]) ** 2
        rows = _block_norms(structure, scaled, -1)
        cols = _block_norms(structure, scaled, -2)
        log_t += 0.25 * (np.log(cols + tiny) - np.log(rows + tiny))
        log_t -= log_t.mean(axis=-1, keepdims=True)
        log_t = np.clip(log_t, -30, 30)
    return np.exp(log_t)[..., expand]


class _Projector:
    """Projections of a gradient onto the scalings that commute with Delta."""

    def __init__(self, structure):
        self.scalar_mask = structure.scalar_mask
        self.real_mask = structure.real_mask
        self.member = structure.full_membership
        self.full_sizes = np.maximum(self.member.sum(axis=0), 1)

    def k_step(self, gamma):
        """Hermitian block part on repeated scalars, ``mean(Re diag) I`` on full blocks."""
        diag = np.real(np.diagonal(gamma, axis1=-2, axis2=-1))
        full = (diag @ self.member) / self.full_sizes @ self.member.T
        k = _herm(gamma) * self.scalar_mask
        idx = np.arange(k.shape[-1])
        k[..., idx, idx] += full
        return k

    def g_step(self, gamma):
        return _herm(gamma) * self.real_mask


def _exp_pair(step):
    """``expm(K)`` and ``expm(-K)`` for Hermitian ``K`` (steps clipped to e^±5)."""
    w, v = np.linalg.eigh(step)
    w = np.clip(w, -5, 5)
    vh = _ct(v)
    return (v * np.exp(w)[..., None, :]) @ vh, (v * np.exp(-w)[..., None, :]) @ vh


def _hamiltonian(mt, gt, diagonal):
    mth = _ct(mt)
    if diagonal:
        gm = gt[..., :, None] * mt
        return _herm(mth @ mt + 1j * (gm - _ct(gm)))
    return _herm(mth @ mt + 1j * (gt @ mt - mth @ gt))


def _smoothed(lam, temperature):
    top = lam[..., -1:]
    return top[..., 0] + temperature * np.log(np.exp((lam - top) / temperature[..., None]).sum(-1))


def _descent_diagonal(structure, m, t0, g0, iterations, warm_started=False):
    """BFGS on ``(log t, Gt / beta_0)`` for diagonal scalings; returns ``beta, t, Gt``.

    Each matrix of the stack runs its own BFGS with a backtracking (Armijo)
    line search; matrices whose smoothed objective stops decreasing leave the
    active set until the next temperature stage.
    """
    k, n = m.shape[0], m.shape[-1]
    real = np.diag(structure.real_mask).astype(float)
    member = structure.full_membership
    full_sizes = np.maximum(member.sum(axis=0), 1)
    scalar = np.diag(structure.scalar_mask).astype(float)
    free = np.concatenate([np.ones(n), real])
    has_g = bool(real.any())

    def evaluate(idx, x, temperature):
        t = t0[idx] * np.exp(x[:, :n])
        mt = t[:, :, None] * m[idx] / t[:, None, :]
        gt = x[:, n:] * beta0[idx, None]
        lam, vec = np.linalg.eigh(_hamiltonian(mt, gt, True))
        f = _smoothed(lam, temperature)
        weights = np.exp((lam - lam[:, -1:]) / temperature[:, None])
        weights /= weights.sum(-1, keepdims=True)
        vw = vec * weights[:, None, :]
        u = mt @ vec
        uw = mt @ vw
        # d lambda / d log t_i = 2 Re(|u_i|^2 - conj(y_i) v_i) summed over the weighted pairs.
        grad_t = (uw * np.conj(u)).sum(-1) - ((_ct(mt) @ uw) * np.conj(vec)).sum(-1)
        if has_g:
            z = gt[:, :, None] * vw
            grad_t -= 1j * ((z * np.conj(u)).sum(-1) - ((_ct(mt) @ z) * np.conj(vec)).sum(-1))
            grad_g = np.real(-2j * (vw * np.conj(u)).sum(-1)) * real * beta0[idx, None]
        else:
            grad_g = np.zeros_like(gt)
        grad_t = 2 * np.real(grad_t)
        grad_t = grad_t * scalar + (grad_t @ member) / full_sizes @ member.T
        scale = ref0[idx]
        return f / scale, np.concatenate([grad_t, grad_g], axis=1) / scale[:, None], lam

    lam0 = np.linalg.eigvalsh(_hamiltonian(t0[:, :, None] * m / t0[:, None, :], np.zeros((k, n)), True))
    ref0 = np.maximum(np.abs(lam0[:, -1]), 1e-300)
    beta0 = np.sqrt(ref0)
    x = np.zeros((k, 2 * n))
    x[:, n:] = g0 / beta0[:, None] * real
    identity = np.diag(free)
    h_inv = np.tile(identity, (k, 1, 1))
    # A warm start near the optimum skips the smoothest stages; one from a far
    # neighbour (coarse grid) keeps them, as a nonsmooth kink can stop BFGS.
    stages = np.geomspace(1e-4 if warm_started else 1e-3, 1e-6, 3 if warm_started else 4)
    per_stage = max(iterations // len(stages), 1)
    everyone = np.arange(k)
    lam = lam0
    for tau in stages:
        temperature = tau * ref0
        f, grad, lam = evaluate(everyone, x, temperature)
        active = lam[:, -1] >= 0
        for _ in range(per_stage):
            idx = np.flatnonzero(active)
            if idx.size == 0:
                break
            direction = -np.einsum("kij,kj->ki", h_inv[idx], grad[idx])
            slope = np.einsum("ki,ki->k", direction, grad[idx])
            restart = slope >= 0
            direction[restart] = -grad[idx][restart] * free
            h_inv[idx[restart]] = identity
            slope = np.einsum("ki,ki->k", direction, grad[idx])
            step = np.minimum(1.0, 2.0 / np.maximum(np.abs(direction).max(axis=1), 1e-300))
            pending = np.arange(idx.size)
            accepted = np.zeros(idx.size, dtype=bool)
            x_new = x[idx].copy()
            f_new, grad_new, lam_new = f[idx].copy(), grad[idx].copy(), lam[idx].copy()
            for _ in range(8):
                trial = x[idx[pending]] + step[pending, None] * direction[pending]
                f_t, g_t, l_t = evaluate(idx[pending], trial, temperature[idx[pending]])
                ok = f_t <= f[idx[pending]] + 1e-4 * step[pending] * slope[pending]
                good = pending[ok]
                x_new[good], f_new[good], grad_new[good], lam_new[good] = trial[ok], f_t[ok], g_t[ok], l_t[ok]
                accepted[good] = True
                pending = pending[~ok]
                if pending.size == 0:
                    break
                step[pending] *= 0.25
            s_vec = x_new - x[idx]
            y_vec = grad_new - grad[idx]
            sy = np.einsum("ki,ki->k", s_vec, y_vec)
            update = accepted & (sy > 1e-12 * np.einsum("ki,ki->k", s_vec, s_vec))
            h = h_inv[idx]
            rho = 1.0 / np.where(update, sy, 1.0)
            hy = np.einsum("kij,kj->ki", h, y_vec)
            yhy = np.einsum("ki,ki->k", y_vec, hy)
            new_h = (h - rho[:, None, None] * (hy[:, :, None] * s_vec[:, None, :] + s_vec[:, :, None] * hy[:, None, :])
                     + (rho**2 * yhy + rho)[:, None, None] * s_vec[:, :, None] * s_vec[:, None, :])
            h_inv[idx] = np.where(update[:, None, None], new_h, h)
            # lambda_max < 0 certifies beta = 0 (real mu of a matrix with no real eigen-direction).
            stalled = (~accepted) | (f[idx] - f_new <= 1e-9 * np.abs(f[idx])) | (lam_new[:, -1] < 0)
            active[idx[stalled]] = False
            x[idx], f[idx], grad[idx], lam[idx] = x_new, f_new, grad_new, lam_new
    t = t0 * np.exp(x[:, :n])
    return np.sqrt(np.maximum(lam[:, -1], 0.0)), t, x[:, n:] * beta0[:, None]


def _descent_dense(structure, m, t0, iterations):
    """Gradient descent for repeated scalar blocks (full Hermitian D, G blocks)."""
    proj = _Projector(structure)
    k, n = m.shape[0], m.shape[-1]
    mt = t0[..., :, None] * m / t0[..., None, :]
    t_mat = np.einsum("ki,ij->kij", t0, np.eye(n)).astype(complex)
    gt = np.zeros((k, n, n), dtype=complex)
    has_g = bool(structure.real_mask.any())
    lam, vec = np.linalg.eigh(_hamiltonian(mt, gt, False))
    ref = np.maximum(np.abs(lam[:, -1]), 1e-300)
    alpha = np.full(k, 0.3)
    for tau in np.geomspace(3e-2, 1e-6, max(iterations, 1)):
        temperature = tau * ref
        f = _smoothed(lam, temperature)
        weights = np.exp((lam - lam[:, -1:]) / temperature[:, None])
        weights /= weights.sum(-1, keepdims=True)
        vw = vec * weights[:, None, :]
        u = mt @ vec
        uw = mt @ vw
        mth = _ct(mt)
        gamma_k = 2 * (uw @ _ct(u) - (mth @ uw) @ _ct(vec))
        g_new = gt
        if has_g:
            z = gt @ vw
            gamma_k -= 2j * (z @ _ct(u) - (mth @ z) @ _ct(vec))
            g_new = gt - alpha[:, None, None] * proj.g_step(-2j * vw @ _ct(u))
        # Gt is held fixed while T moves (a chart of the scalings), so only Mt changes.
        step = -alpha[:, None, None] * proj.k_step(gamma_k) / ref[:, None, None]
        e, e_inv = _exp_pair(step)
        mt_new = e @ mt @ e_inv
        lam_new, vec_new = np.linalg.eigh(_hamiltonian(mt_new, g_new, False))
        better = _smoothed(lam_new, temperature) < f
        alpha = np.where(better, np.minimum(alpha * 1.5, 5.0), alpha * 0.3)
        mt[better] = mt_new[better]
        t_mat[better] = e[better] @ t_mat[better]
        gt[better] = g_new[better]
        lam[better], vec[better] = lam_new[better], vec_new[better]
        ref = np.where(better, np.maximum(np.abs(lam[:, -1]), 1e-300), ref)
    return np.sqrt(np.maximum(lam[:, -1], 0.0)), _ct(t_mat) @ t_mat, _ct(t_mat) @ gt @ t_mat


def upper_bound_fast(structure, m, iterations, warm=None):
    """Fast D,G-scaling upper bound for a stack of padded matrices.

    Parameters
    ----------
    structure : BlockStructure
    m : ndarray (k, N, N)
        Padded matrices (see :meth:`BlockStructure.pad`).
    iterations : int
        Descent iterations.
    warm : tuple (t, gt) of ndarray (k, N), optional
        Diagonal scaling ``T = diag(t)`` and ``Gt`` to start from (the
        solution at a neighbouring frequency), instead of Osborne balancing.
        Used for diagonal scalings only.

    Returns
    -------
    beta : ndarray (k,)
        ``sqrt(max(lambda_max(H), 0))`` at the scalings returned (not yet
        checked; see :func:`robustlv.mu.certificate.certify`).
    d, g : ndarray (k, N, N)
        ``D = T^H T`` and ``G = T^H Gt T``.
    start : tuple (t, gt) or None
        The diagonal ``T`` and ``Gt`` reached, to warm-start neighbours.
    """
    n = m.shape[-1]
    if not structure.diagonal_scalings:
        beta, d, g = _descent_dense(structure, m, osborne_scaling(structure, m), iterations)
        return beta, d, g, None
    if warm is None:
        t0, g0 = osborne_scaling(structure, m), np.zeros(m.shape[:-1])
    else:
        t0, g0 = warm
    beta, t, gt = _descent_diagonal(structure, m, t0, g0, iterations, warm is not None)
    eye = np.eye(n)
    d = np.einsum("ki,ij->kij", t**2, eye).astype(complex)
    g = np.einsum("ki,ij->kij", gt * t**2, eye).astype(complex)
    return beta, d, g, (t, gt)
