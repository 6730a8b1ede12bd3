"""Mixed real/complex mu lower bound: power iteration and its verification.

A lower bound is a perturbation: if ``Delta`` has the block structure and
``det(I - M Delta) = 0`` then ``mu(M) >= 1 / ||Delta||`` (``||Delta||`` the
largest ``sigma_max`` over the blocks). The power iteration (Packard & Doyle
1993 for complex blocks, Young & Doyle 1990 for mixed ones) looks for the
fixed point of

    M b = beta a,          M^H z = beta w,
    b_i = Q_i a_i,         z_i = Q_i^H w_i / beta,

with ``Q_i = q_i I`` (``q_i`` in [-1, 1]) on real blocks, ``Q_i = phi_i I``
(``phi_i = a_i^H w_i / |a_i^H w_i|``) on repeated complex scalars and
``Q_i = w_i a_i^H / (|w_i| |a_i|)`` on full blocks: there ``beta`` is a real
eigenvalue of ``M Q``. The real ``q_i`` follow the gradient
``Re(w_i^H a_i)`` of that eigenvalue and saturate at +-1.

The direction ``Q`` found is turned into a perturbation that makes
``I - M Delta`` exactly singular: ``Delta = s (Q_real + z Q_complex)``,
with the smallest ``s`` for which the pencil ``(I - s M Q_real, s M Q_complex)``
has a generalised eigenvalue ``z`` with ``|z| <= 1``. Every candidate is
verified by :func:`verified_lower` before it is returned.
"""

import numpy as np

from robustlv.mu.blocks import ComplexFull, ComplexScalar, RealScalar


def _ct(x):
    return np.conj(np.swapaxes(x, -1, -2))


class _Blocks:
    """Index helpers of the padded problem for per-block vector operations."""

    def __init__(self, structure):
        sizes = structure.padded_sizes
        self.member = np.zeros((structure.padded_size, len(sizes)))
        for j, (o, s) in enumerate(zip(structure.padded_offsets, sizes)):
            self.member[o:o + s, j] = 1.0
        self.expand = np.repeat(np.arange(len(sizes)), sizes)
        kinds = structure.blocks
        self.real = np.array([isinstance(b, RealScalar) for b in kinds])
        self.scalar = np.array([isinstance(b, ComplexScalar) for b in kinds])
        self.full = np.array([isinstance(b, ComplexFull) for b in kinds])
        self.real_index = self.real[self.expand]

    def dot(self, x, y):
        """Per-block ``x_i^H y_i``."""
        return (np.conj(x) * y) @ self.member

    def norm(self, x):
        return np.sqrt((np.abs(x) ** 2) @ self.member)

    def spread(self, per_block):
        return per_block[..., self.expand]


def _unit(x):
    return x / np.maximum(np.linalg.norm(x, axis=-1, keepdims=True), 1e-300)


def _phase(x):
    mag = np.abs(x)
    return np.where(mag > 0, x / np.where(mag > 0, mag, 1.0), 1.0)


def power_iteration(structure, m, b, w, q, iterations):
    """Run the mixed power iteration on a stack.

    Parameters
    ----------
    structure : BlockStructure
    m : ndarray (B, N, N)
        Padded matrices.
    b, w : ndarray (B, N)
        Starting vectors.
    q : ndarray (B, n_blocks)
        Starting real parameters (used on real blocks only).
    iterations : int

    Returns
    -------
    q_matrix : ndarray (B, N, N)
        The block-structured direction ``Q`` (``||Q_i|| <= 1``).
    estimate : ndarray (B,)
        ``|a^H M Q a|``, the eigenvalue of ``M Q`` the iteration converged to.
    """
    blk = _Blocks(structure)
    mh = _ct(m)
    w = _unit(w)
    tiny = 1e-300
    for _ in range(iterations):
        a = _unit((m @ b[..., None])[..., 0])
        na, nw = blk.norm(a), blk.norm(w)
        phi = _phase(blk.dot(a, w))
        coef_w = np.where(blk.real, q, np.where(blk.scalar, np.conj(phi), 0.0))
        coef_a = np.where(blk.full, nw / np.maximum(na, tiny), 0.0)
        z = blk.spread(coef_w) * w + blk.spread(coef_a) * a
        w = _unit((mh @ z[..., None])[..., 0])
        na, nw = blk.norm(a), blk.norm(w)
        wa = blk.dot(w, a)
        c = np.sum(np.conj(z) * a, axis=-1, keepdims=True)
        gradient = np.real(wa * _phase(np.conj(c))) / np.maximum(na * nw, tiny)
        q = np.where(blk.real, np.clip(q + gradient, -1.0, 1.0), q)
        phi = _phase(blk.dot(a, w))
        coef_a = np.where(blk.real, q, np.where(blk.scalar, phi, 0.0))
        coef_w = np.where(blk.full, na / np.maximum(nw, tiny), 0.0)
        b = blk.spread(coef_a) * a + blk.spread(coef_w) * w
        b = np.where(np.linalg.norm(b, axis=-1, keepdims=True) > 0, b, a)
    na, nw = blk.norm(a), blk.norm(w)
    phi = _phase(blk.dot(a, w))
    diag = np.where(blk.real, q, np.where(blk.scalar, phi, 0.0))
    q_matrix = np.zeros(m.shape, dtype=complex)
    idx = np.arange(m.shape[-1])
    q_matrix[..., idx, idx] = blk.spread(diag)
    w_hat = w / np.maximum(blk.spread(nw), tiny)
    a_hat = a / np.maximum(blk.spread(na), tiny)
    full_index = blk.full[blk.expand]
    same_block = blk.expand[:, None] == blk.expand[None, :]
    rank_one = w_hat[..., :, None] * np.conj(a_hat)[..., None, :]
    q_matrix = np.where(same_block & full_index[:, None], rank_one, q_matrix)
    estimate = np.abs(np.sum(np.conj(a) * (m @ (q_matrix @ a[..., None]))[..., 0], axis=-1))
    return q_matrix, estimate


def realise(structure, m, q_matrix, grid, bisections=18):
    """Perturbations ``s (Q_real + z Q_complex)`` making ``I - M Delta`` singular.

    For each matrix, finds the smallest ``s`` of an increasing ``grid`` (B, P)
    (refined by bisection) with
    ``rho((I - s M Q_real)^-1 s M Q_complex) >= 1``, and ``z`` the inverse of
    the eigenvalue of largest modulus, so that ``|z| <= 1`` and
    ``det(I - s M Q_real - z s M Q_complex) = 0``.

    Returns
    -------
    delta : ndarray (B, N, N)
        Padded perturbations; zero where no ``s`` in the range works.
    """
    blk = _Blocks(structure)
    real_cols = blk.real_index
    q_real = q_matrix * real_cols[None, :]
    q_cplx = q_matrix * (~real_cols)[None, :]
    a_mat, b_mat = m @ q_real, m @ q_cplx
    n = m.shape[-1]
    eye = np.eye(n)

    def spectral(s):
        lhs = eye - s[:, None, None] * a_mat
        rhs = s[:, None, None] * b_mat
        with np.errstate(all="ignore"):
            try:
                c = np.linalg.solve(lhs, rhs)
            except np.linalg.LinAlgError:
                c = np.stack([np.linalg.lstsq(x, y, rcond=None)[0] for x, y in zip(lhs, rhs)])
            return np.linalg.eigvals(np.where(np.isfinite(c), c, 0.0))

    s_low = grid[:, 0]
    points = grid.shape[1]
    above = np.zeros(grid.shape, dtype=bool)
    for j in range(points):
        above[:, j] = np.abs(spectral(grid[:, j])).max(axis=-1) >= 1.0
    found = above.any(axis=1)
    first = np.argmax(above, axis=1)
    high = grid[np.arange(len(grid)), first]
    low = np.where(first > 0, grid[np.arange(len(grid)), np.maximum(first - 1, 0)], 0.5 * s_low)
    for _ in range(bisections):
        mid = 0.5 * (low + high)
        hit = np.abs(spectral(mid)).max(axis=-1) >= 1.0
        high, low = np.where(hit, mid, high), np.where(hit, low, mid)
    ev = spectral(high)
    top = ev[np.arange(len(ev)), np.argmax(np.abs(ev), axis=-1)]
    z = np.where(np.abs(top) >= 1.0, 1.0 / np.where(top == 0, 1.0, top), 0.0)
    delta = high[:, None, None] * (q_real + z[:, None, None] * q_cplx)
    return np.where(found[:, None, None], delta, 0.0)


def verified_lower(structure, m, delta, real_tol=1e-9):
    """Lower bound certified by a perturbation, for original-size matrices.

    With ``lambda`` an eigenvalue of ``M Delta``, ``Delta / lambda`` makes
    ``I - M Delta / lambda`` singular; it is in the structure when
    ``lambda`` is real (or when all blocks are complex), so
    ``mu(M) >= |lambda| / ||Delta||``. The largest such value is returned
    with the perturbation ``Delta / lambda`` that attains it.

    Parameters
    ----------
    m : ndarray (B, n, m)
    delta : ndarray (B, m, n)
        Structured perturbations (original size).
    real_tol : float
        ``|Im lambda| <= real_tol |lambda|`` counts as real.

    Returns
    -------
    lower : ndarray (B,)
    attaining : ndarray (B, m, n)
        ``Delta / lambda``, zero where ``lower`` is 0.
    """
    norm = structure.block_norm(delta)
    ev = np.linalg.eigvals(m @ delta)
    mag = np.abs(ev)
    usable = (mag > 0) if structure.is_complex else (np.abs(ev.imag) <= real_tol * mag) & (mag > 0)
    score = np.where(usable, mag, 0.0)
    pick = np.argmax(score, axis=-1)
    lam = ev[np.arange(len(ev)), pick]
    ok = (score.max(axis=-1) > 0) & (norm > 0)
    if not structure.is_complex:
        lam = np.real(lam)
    safe = np.where(ok, lam, 1.0)
    lower = np.where(ok, np.abs(safe) / np.where(norm > 0, norm, 1.0), 0.0)
    attaining = np.where(ok[:, None, None], delta / safe[:, None, None], 0.0)
    return lower, attaining


def lower_bound(structure, m_orig, upper, options):
    """Mixed-mu lower bound and its perturbation for a stack of matrices.

    Parameters
    ----------
    structure : BlockStructure
    m_orig : ndarray (k, n, m)
        Matrices (original size).
    upper : ndarray (k,)
        Certified upper bounds (bracket the search: no ``||Delta|| < 1/upper``
        can make ``I - M Delta`` singular).
    options : MuOptions

    Returns
    -------
    lower : ndarray (k,)
    delta : ndarray (k, m, n)
        Verified perturbations: ``det(I - M delta) = 0`` (to rounding) and
        ``||delta|| = 1 / lower`` (zero where ``lower`` is 0).
    """
    k = m_orig.shape[0]
    m = structure.pad(m_orig)
    n = m.shape[-1]
    rng = np.random.default_rng(options.seed)
    starts = 1 + options.lower_restarts
    # Deterministic start: the top singular pair of M (exact for one full block).
    u, _, vh = np.linalg.svd(m)
    b0, u0 = np.conj(vh[:, 0, :]), u[:, :, 0]
    b = np.concatenate([b0] + [rng.standard_normal((k, n)) + 1j * rng.standard_normal((k, n))
                               for _ in range(starts - 1)])
    w = np.concatenate([u0] + [rng.standard_normal((k, n)) + 1j * rng.standard_normal((k, n))
                               for _ in range(starts - 1)])
    nb = len(structure.blocks)
    q = np.concatenate([np.ones((k, nb))] + [rng.uniform(-1, 1, (k, nb)) for _ in range(starts - 1)])
    stack = np.concatenate([m] * starts)
    q_matrix, estimate = power_iteration(structure, stack, b, w, q, options.lower_iterations)
    delta_p = q_matrix
    if not structure.is_complex and not structure.is_real:
        safe_upper = np.maximum(np.concatenate([upper] * starts), 1e-300)
        # No ||Delta|| < 1 / upper can be destabilising; search up to 1000 / upper,
        # densely up to 1.5 / estimate where the power iteration points.
        s_low = 1.0 / safe_upper
        s_mid = np.clip(1.5 / np.maximum(estimate, 1e-300), s_low * 1.01, s_low * 500)
        grid = np.concatenate([np.geomspace(s_low, s_mid, 10, axis=-1),
                               np.geomspace(s_mid * 1.2, 1e3 * s_low, 6, axis=-1)], axis=1)
        delta_p = realise(structure, stack, q_matrix, grid)
    delta = structure.unpad_delta(delta_p)
    values, attaining = verified_lower(structure, np.concatenate([m_orig] * starts), delta)
    values = values.reshape(starts, k)
    best = np.argmax(values, axis=0)
    lower = values[best, np.arange(k)]
    delta_best = attaining.reshape((starts, k) + attaining.shape[1:])[best, np.arange(k)]
    return lower, delta_best
