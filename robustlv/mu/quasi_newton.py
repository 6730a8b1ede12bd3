"""Inverse-Hessian models of the BFGS in the fast mu upper bound, one per matrix of a stack.

Both start from ``H_0 = diag(free)`` (the identity on the free variables) and
take the BFGS update (Nocedal & Wright 2006, eq. 6.17)

    H+ = (I - rho s y^T) H (I - rho y s^T) + rho s s^T,    rho = 1 / (y^T s),

for a step ``s`` and gradient change ``y``. :class:`DenseInverse` stores
``H`` (k, p, p): O(p^2) per step, the better model for few variables.
:class:`LimitedInverse` stores the last ``memory`` pairs ``(s, y)`` and
applies ``H`` in the compact form of Byrd, Nocedal & Schnabel (1994), equal
to the two-loop recursion (Nocedal & Wright, algorithm 7.4, with ``H_0`` as
above): O(memory p) per step, for the many variables of full block scalings.
"""

import numpy as np

DENSE_MAX_VARIABLES = 64
"""Up to this many variables the full inverse Hessian is kept; above it the last pairs only."""

MEMORY = 30
"""Pairs kept by :class:`LimitedInverse`."""


def inverse_hessian(count, free):
    """The model for ``count`` matrices and the free-variable mask ``free`` (p,)."""
    if free.size <= DENSE_MAX_VARIABLES:
        return DenseInverse(count, free)
    return LimitedInverse(count, free, MEMORY)


class DenseInverse:
    """``H`` (k, p, p) for each matrix."""

    def __init__(self, count, free):
        self.identity = np.diag(free)
        self.h = np.tile(self.identity, (count, 1, 1))

    def direction(self, idx, grad):
        """``-H grad`` for the matrices ``idx``."""
        return -np.einsum("kij,kj->ki", self.h[idx], grad)

    def reset(self, idx):
        self.h[idx] = self.identity

    def update(self, idx, s_vec, y_vec, take):
        """The BFGS update where ``take`` (y^T s checked positive by the caller)."""
        h = self.h[idx]
        rho = 1.0 / np.where(take, np.einsum("ki,ki->k", s_vec, y_vec), 1.0)
        hy = np.einsum("kij,kj->ki", h, y_vec)
        yhy = np.einsum("ki,ki->k", y_vec, hy)
        new_h = (h - rho[:, None, None] * (hy[:, :, None] * s_vec[:, None, :] + s_vec[:, :, None] * hy[:, None, :])
                 + (rho**2 * yhy + rho)[:, None, None] * s_vec[:, :, None] * s_vec[:, None, :])
        self.h[idx] = np.where(take[:, None, None], new_h, h)


class LimitedInverse:
    """The last ``memory`` pairs ``(s, y)`` of each matrix in a ring, newest at ``head``.

    ``H grad`` is applied in the compact form of Byrd, Nocedal & Schnabel
    (1994, eq. 2.6), equal to the two-loop recursion in exact arithmetic:

        H = H_0 + [S  H_0 Y] [[R^-T (D + Y^T H_0 Y) R^-1, -R^-T], [-R^-1, 0]] [S^T; Y^T H_0],

    ``S``, ``Y`` (p, m) the pairs, ``R`` the upper triangle of ``S^T Y`` in
    the order they were stored and ``D`` its diagonal; a handful of batched
    products in place of a loop over the pairs. ``S^T Y`` and ``Y^T H_0 Y``
    are kept up to date by :meth:`update`, one row and column per new pair.
    """

    def __init__(self, count, free, memory):
        p = free.size
        self.free = free
        self.s = np.zeros((count, memory, p))
        self.y = np.zeros((count, memory, p))
        self.sy = np.zeros((count, memory, memory))
        self.yhy = np.zeros((count, memory, memory))
        self.stored = np.zeros(count, dtype=int)
        self.head = np.zeros(count, dtype=int)

    def direction(self, idx, grad):
        """``-H grad`` in the compact form."""
        memory = self.s.shape[1]
        s, y = self.s[idx], self.y[idx]
        hg = grad * self.free
        # age 0 is the newest pair; ``R`` keeps s_i^T y_j for pair i stored no later than j.
        age = (self.head[idx, None] - np.arange(memory)) % memory
        valid = age < self.stored[idx, None]
        older = (age[:, :, None] >= age[:, None, :]) & valid[:, :, None] & valid[:, None, :]
        r = np.where(older, self.sy[idx], 0.0) + np.eye(memory) * ~valid[:, None, :]
        a = np.where(valid, (s @ grad[:, :, None])[..., 0], 0.0)
        b = np.where(valid, (y @ hg[:, :, None])[..., 0], 0.0)
        c = np.linalg.solve(r, a[:, :, None])
        middle = (np.where(valid, np.diagonal(self.sy[idx], axis1=1, axis2=2), 0.0)[:, :, None] * c
                  + np.where(valid[:, :, None] & valid[:, None, :], self.yhy[idx], 0.0) @ c - b[:, :, None])
        top = np.linalg.solve(np.swapaxes(r, 1, 2), middle)
        return -(hg + (np.swapaxes(s, 1, 2) @ top)[..., 0] - self.free * (np.swapaxes(y, 1, 2) @ c)[..., 0])

    def reset(self, idx):
        self.stored[idx] = 0

    def update(self, idx, s_vec, y_vec, take):
        """Store ``(s, y)`` where ``take``, dropping the oldest pair when full."""
        chosen = idx[take]
        if chosen.size == 0:
            return
        memory = self.s.shape[1]
        head = (self.head[chosen] + (self.stored[chosen] > 0)) % memory
        s_new, y_new = s_vec[take], y_vec[take]
        self.s[chosen, head] = s_new
        self.y[chosen, head] = y_new
        hy_new = y_new * self.free
        self.sy[chosen, head, :] = (self.y[chosen] @ s_new[:, :, None])[..., 0]
        self.sy[chosen, :, head] = (self.s[chosen] @ y_new[:, :, None])[..., 0]
        self.yhy[chosen, head, :] = (self.y[chosen] @ hy_new[:, :, None])[..., 0]
        self.yhy[chosen, :, head] = self.yhy[chosen, head, :]
        self.head[chosen] = head
        self.stored[chosen] = np.minimum(self.stored[chosen] + 1, memory)
