"""Inverse-Hessian models of the BFGS in the fast mu upper bound, one per matrix of a stack.

Both start from ``H_0 = diag(free)`` (the identity on the free variables) and
take the BFGS update (Nocedal & Wright 2006, eq. 6.17)

    H+ = (I - rho s y^T) H (I - rho y s^T) + rho s s^T,    rho = 1 / (y^T s),

for a step ``s`` and gradient change ``y``. :class:`DenseInverse` stores
``H`` (k, p, p): O(p^2) per step, the better model for few variables.
:class:`LimitedInverse` stores the last ``memory`` pairs ``(s, y)`` and
applies ``H`` by the two-loop recursion (Nocedal & Wright, algorithm 7.4,
with ``H_0`` as above): O(memory p) per step, for the many variables of
full block scalings.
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
    """The last ``memory`` pairs ``(s, y)`` of each matrix, newest at ``head``."""

    def __init__(self, count, free, memory):
        p = free.size
        self.free = free
        self.s = np.zeros((count, memory, p))
        self.y = np.zeros((count, memory, p))
        self.rho = np.zeros((count, memory))
        self.stored = np.zeros(count, dtype=int)
        self.head = np.zeros(count, dtype=int)

    def direction(self, idx, grad):
        """``-H grad`` by the two-loop recursion."""
        memory = self.s.shape[1]
        q = np.array(grad, dtype=float)
        alphas, slots = [], []
        for j in range(memory):
            slot = (self.head[idx] - j) % memory
            valid = j < self.stored[idx]
            s, y, rho = self.s[idx, slot], self.y[idx, slot], self.rho[idx, slot]
            alpha = np.where(valid, rho * np.einsum("ki,ki->k", s, q), 0.0)
            q -= alpha[:, None] * y
            alphas.append(alpha)
            slots.append((slot, valid))
        r = q * self.free
        for j in reversed(range(memory)):
            slot, valid = slots[j]
            s, y, rho = self.s[idx, slot], self.y[idx, slot], self.rho[idx, slot]
            beta = rho * np.einsum("ki,ki->k", y, r)
            r += np.where(valid, alphas[j] - beta, 0.0)[:, None] * s
        return -r

    def reset(self, idx):
        self.stored[idx] = 0

    def update(self, idx, s_vec, y_vec, take):
        """Store ``(s, y)`` where ``take``, dropping the oldest pair when full."""
        chosen = idx[take]
        if chosen.size == 0:
            return
        memory = self.s.shape[1]
        head = (self.head[chosen] + (self.stored[chosen] > 0)) % memory
        self.s[chosen, head] = s_vec[take]
        self.y[chosen, head] = y_vec[take]
        self.rho[chosen, head] = 1.0 / np.einsum("ki,ki->k", s_vec[take], y_vec[take])
        self.head[chosen] = head
        self.stored[chosen] = np.minimum(self.stored[chosen] + 1, memory)
