"""Frequency intervals on which fixed D,G scalings certify a mu upper bound (KYP lemma).

With constant ``D > 0`` and Hermitian ``G``, the mu certificate of
:mod:`robustlv.mu.certificate` at level ``beta`` is the frequency-domain inequality

    Phi(w) = [M(jw); I]^H Pi [M(jw); I] <= 0,    Pi = [[D, -jG], [jG, -beta^2 D]],

for ``M(s) = C (sI - A)^-1 B + E`` (the padded problem). Writing ``Phi`` over
``x = (jw I - A)^-1 B u`` gives ``Phi = [x; u]^H [[Q, S], [S^H, R]] [x; u]`` with

    Q = C^H D C,   S = C^H (D E - jG),   R = E^H D E + j (G E - E^H G) - beta^2 D = Phi(inf),

and ``det Phi(jw) = 0`` exactly when ``jw`` is an eigenvalue of the Hamiltonian matrix

    H = [[A - B R^-1 S^H,         -B R^-1 B^H        ],
         [-Q + S R^-1 S^H,  -(A - B R^-1 S^H)^H      ]]

(or, when ``R`` is singular, a finite generalised eigenvalue of the extended pencil
``[[A, 0, B], [-Q, -A^H, -S], [S^H, B^H, R]] - s diag(I, I, 0)``). An eigenvalue of
``Phi`` can change sign only where ``det Phi = 0``, so a certificate that holds
strictly at ``w0`` holds on the closed interval between the imaginary-axis
eigenvalues next to ``w0`` (Ferreres & Biannic 1998, "A mu analysis technique
without frequency gridding"; Lawrence, Tits & Van Dooren 2000; Roos & Biannic 2010).
Eigenvalues within ``IMAGINARY_RTOL`` of the axis count as crossings, so rounding
can only shorten an interval.
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from robustlv.mu.certificate import _herm, lmi_matrix, lmi_scale

IMAGINARY_RTOL = 1e-8
"""An eigenvalue ``lambda`` of ``H`` counts as on the imaginary axis when ``|Re lambda| <= IMAGINARY_RTOL
(|lambda| + 1e-3 ||H||_1)`` (rounding moves it by about ``eps ||H||``, ten thousand times less): a near-axis
pair is taken as a crossing (the interval is cut there), never missed."""


@dataclass(frozen=True)
class Realisation:
    """State-space realisation ``M(s) = C (sI - A)^-1 B + E`` of the padded problem (square ``N x N``)."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    e: np.ndarray

    @classmethod
    def padded(cls, structure, a, b, c, d):
        """The padded realisation of ``C (sI - A)^-1 B + D`` (outputs ``sum cols``, inputs ``sum rows`` of Delta):
        zero rows and columns where :meth:`robustlv.mu.blocks.BlockStructure.pad` adds them."""
        a, b, c, d = (np.asarray(x) for x in (a, b, c, d))
        n, size = a.shape[0], structure.padded_size
        bp = np.zeros((n, size), dtype=b.dtype)
        cp = np.zeros((size, n), dtype=c.dtype)
        bp[:, structure.matrix_col_index] = b
        cp[structure.matrix_row_index, :] = c
        ep = structure.pad(d)
        return cls(a, bp, cp, ep.real if not np.iscomplexobj(d) else ep)

    def response(self, omega):
        """``M(j w)`` (N, N) at one frequency (``M(inf) = E``)."""
        if not np.isfinite(omega) or self.a.shape[0] == 0:
            return self.e.copy()
        return self.c @ np.linalg.solve(1j * omega * np.eye(self.a.shape[0]) - self.a, self.b) + self.e

    def feedback(self, centre, half):
        """The realisation of ``(I - M C)^-1 M R`` (``C``, ``R`` real diagonal (N,)) and the eigenvalues of its
        state matrix, where ``I - M(j w) C`` is singular.

        With ``F = (I - E C)^-1`` (the loop ``u = v + C y`` closed around ``M``):
        ``A' = A + B C F C_M``, ``B' = B (I + C F E) R``, ``C' = F C_M``, ``E' = F E R``.
        """
        f = np.linalg.inv(np.eye(self.e.shape[0]) - self.e * centre[None, :])
        a = self.a + (self.b * centre[None, :]) @ f @ self.c
        b = (self.b + (self.b * centre[None, :]) @ f @ self.e) * half[None, :]
        closed = Realisation(a, b, f @ self.c, (f @ self.e) * half[None, :])
        return closed, (np.linalg.eigvals(a) if a.shape[0] else np.array([]))


def crossings(realisation, d, g, beta):
    """Frequencies ``w >= 0`` where ``Phi(w)`` (module docstring) is singular, sorted; ``inf`` is not one.

    Parameters
    ----------
    realisation : Realisation
    d, g : ndarray (N, N)
        Scalings of the padded problem.
    beta : float
        Level of the certificate.

    Returns
    -------
    ndarray
        The non-negative imaginary parts of the eigenvalues of ``H`` (or of the
        pencil) within ``IMAGINARY_RTOL`` of the imaginary axis.
    """
    a, b, c, e = realisation.a, realisation.b, realisation.c, realisation.e
    n = a.shape[0]
    if n == 0:
        return np.array([])
    # Phi is homogeneous in (D, G): scaled to ||D|| = 1 the Hamiltonian's entries are of the size of the
    # realisation's (first-order scalings can drift to 1e9).
    size_d = np.linalg.norm(d, 2)
    d, g = d / size_d, g / size_d
    q = _herm(c.conj().T @ d @ c)
    s = c.conj().T @ (d @ e - 1j * g)
    r = lmi_matrix(e, d, g, beta)
    r_eigs = np.linalg.eigvalsh(r)
    if r_eigs[-1] < -1e-8 * lmi_scale(e, d, g, beta):
        r_inv_sh = np.linalg.solve(r, s.conj().T)
        r_inv_bh = np.linalg.solve(r, b.conj().T)
        top_left = a - b @ r_inv_sh
        h = np.block([[top_left, -b @ r_inv_bh], [-q + s @ r_inv_sh, -top_left.conj().T]])
        eigenvalues = np.linalg.eigvals(h)
        size = np.linalg.norm(h, 1)
    else:
        m = b.shape[1]
        zero = np.zeros((n, n))
        left = np.block([[a, zero, b], [-q, -a.conj().T, -s], [s.conj().T, b.conj().T, r]])
        right = np.block([[np.eye(n), zero, np.zeros((n, m))], [zero, np.eye(n), np.zeros((n, m))],
                          [np.zeros((m, 2 * n + m))]])
        alpha, gamma = scipy.linalg.eig(left, right, right=False, homogeneous_eigvals=True)
        finite = np.abs(gamma) > 1e-12 * np.abs(alpha)
        eigenvalues = alpha[finite] / gamma[finite]
        size = np.linalg.norm(left, 1)
    on_axis = np.abs(eigenvalues.real) <= IMAGINARY_RTOL * (np.abs(eigenvalues) + 1e-3 * size)
    return np.sort(eigenvalues.imag[on_axis & (eigenvalues.imag >= 0)])


def imaginary_frequencies(eigenvalues):
    """The non-negative frequencies ``w`` of the eigenvalues within ``IMAGINARY_RTOL`` of ``j w``."""
    eigenvalues = np.asarray(eigenvalues)
    on_axis = np.abs(eigenvalues.real) <= IMAGINARY_RTOL * (1.0 + np.abs(eigenvalues)) * 1e3
    return np.sort(np.abs(eigenvalues.imag[on_axis]))


def holds(m, d, g, beta, rtol):
    """Whether the certificate holds at each matrix of the stack ``m``: the eigenvalue check of
    :func:`robustlv.mu.certificate.certify` (``lambda_max <= rtol * scale``), without raising ``beta``; a
    negative ``rtol`` asks for a margin."""
    m = np.asarray(m)
    stack_d = np.broadcast_to(d, m.shape)
    stack_g = np.broadcast_to(g, m.shape)
    levels = np.full(m.shape[0], float(beta))
    worst = np.linalg.eigvalsh(lmi_matrix(m, stack_d, stack_g, levels))[..., -1]
    return worst <= rtol * lmi_scale(m, stack_d, stack_g, levels)


def interval_around(realisation, omega0, d, g, beta, cuts=()):
    """The closed interval ``[low, high]`` (``high`` may be inf) around ``omega0`` between the crossings next to it.

    The certificate must hold strictly at ``omega0`` (checked by the caller); then
    ``Phi <= 0`` on the whole interval, its ends included (by continuity). ``cuts`` are
    further frequencies the interval may not cross (where ``M`` itself is singular).
    """
    points = np.sort(np.concatenate([crossings(realisation, d, g, beta), np.asarray(cuts, dtype=float)]))
    below = points[points <= omega0]
    above = points[points > omega0]
    low = float(below[-1]) if below.size else 0.0
    high = float(above[0]) if above.size else np.inf
    return low, high
