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

The converse does not hold: every ``jw`` where ``Phi`` is singular is an
eigenvalue of ``H``, but a mode of ``A`` that ``B`` or ``C`` barely reaches is
one too, whatever ``Phi`` does there. A loop with a near-integrator (the bundled
case's poles at -1.9e-11 rad/s) puts such candidates at 1e-22 ... 1e-11 rad/s,
and no interval would reach 0. So the candidates are crossings only where the
sign changes: between two consecutive candidates ``det Phi`` has no zero, the
inertia of ``Phi`` is constant (Sylvester), and ``Phi < 0`` at one frequency of
that open segment gives ``Phi < 0`` on all of it; an interval extends from
``w0`` over each next segment whose test frequency (its geometric middle) is
negative definite, and ends at the first candidate past which it is not.

The tests are on the congruent problem ``D = I``: with ``D = L L^H``,
``L^-1 Phi L^-H = M_s^H M_s + j (G_s M_s - M_s^H G_s) - beta^2 I`` for
``M_s = L^H M L^-H`` (realisation ``(A, B L^-H, L^H C, L^H E L^-H)``) and
``G_s = L^-1 G L^-H``, which has the inertia of ``Phi`` and entries of the size
of ``beta^2``. At the near-integrator the optimal ``D`` has a condition number of
1e19, and ``Phi`` itself cannot be told from 0 in floating point there.
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from robustlv.mu.certificate import _herm, lmi_matrix, lmi_scale, scaling_cholesky

IMAGINARY_RTOL = 1e-8
"""An eigenvalue ``lambda`` of ``H`` counts as on the imaginary axis when ``|Re lambda| <= IMAGINARY_RTOL
(|lambda| + 1e-3 ||H||_1)`` (rounding moves it by about ``eps ||H||``, ten thousand times less): a near-axis
pair is taken as a crossing (the interval is cut there), never missed."""
STRICT_RTOL = 1e-10
"""A test frequency counts as negative definite when ``lambda_max`` of the congruent ``Phi`` is below
``-STRICT_RTOL`` times the size of its terms (rounding is about ``1e-15`` of it)."""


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
    if realisation.a.shape[0] == 0:
        return np.array([])
    # Phi is homogeneous in (D, G): scaled to ||D|| = 1 the Hamiltonian's entries are of the size of the
    # realisation's (first-order scalings can drift to 1e9).
    size_d = np.linalg.norm(d, 2)
    return _hamiltonian_crossings(realisation, d / size_d, g / size_d, beta)


def candidates(realisation, d, g, beta):
    """:func:`crossings` of the problem as it is and of the congruent one (``D = I``, module docstring), both
    kept, sorted.

    The two are one problem in exact arithmetic, but rounding moves a near-axis pair of one of them off the
    axis where the other keeps it: the congruent one is the accurate one where ``D`` is ill-conditioned (1e19
    at the bundled T350's near-integrator), the original one where ``G`` dominates ``D`` (a jump of real mu: on
    a repeated real scalar with ``||G|| = 7 ||D||`` the congruent one alone missed a crossing pair 1e-5 rad/s
    wide that a dense grid of the certificate's eigenvalues shows). A candidate that is not a crossing costs
    only a test in :func:`interval_around`.
    """
    if realisation.a.shape[0] == 0:
        return np.array([])
    scaled, g_s = congruent(realisation, d, g)
    return np.sort(np.concatenate([crossings(realisation, d, g, beta),
                                   _hamiltonian_crossings(scaled, np.eye(d.shape[0]), g_s, beta)]))


def _hamiltonian_crossings(realisation, d, g, beta):
    """:func:`crossings` of one realisation and scalings as they are."""
    a, b, c, e = realisation.a, realisation.b, realisation.c, realisation.e
    n = a.shape[0]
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


def congruent(realisation, d, g):
    """The realisation of ``M_s = L^H M L^-H`` and ``G_s = L^-1 G L^-H`` (``D = L L^H``): the problem with
    ``D = I`` whose ``Phi`` is ``L^-1 Phi L^-H`` (module docstring).

    Raises
    ------
    MuError
        If ``D`` is not positive definite.
    """
    chol = scaling_cholesky(d)

    def right(x):
        """``x L^-H``."""
        return scipy.linalg.solve_triangular(chol, x.conj().T, lower=True).conj().T

    lh = chol.conj().T
    g_s = right(scipy.linalg.solve_triangular(chol, g, lower=True))
    return Realisation(realisation.a, right(realisation.b), lh @ realisation.c, right(lh @ realisation.e)), _herm(g_s)


def negative(m_s, g_s, beta):
    """Whether ``M_s^H M_s + j (G_s M_s - M_s^H G_s) - beta^2 I`` (the congruent ``Phi``) is negative definite
    by ``STRICT_RTOL`` of the size of its terms."""
    eye = np.eye(m_s.shape[-1])
    worst = np.linalg.eigvalsh(lmi_matrix(m_s, eye, g_s, beta))[-1]
    return bool(worst < -STRICT_RTOL * lmi_scale(m_s, eye, g_s, beta))


def _middle(low, high):
    """A frequency inside the open segment ``(low, high)`` (``high`` may be inf)."""
    if not np.isfinite(high):
        return 2.0 * low + 1.0
    return float(np.sqrt(low * high)) if low > 0 else 0.5 * high


def interval_around(realisation, omega0, d, g, beta, cuts=()):
    """The closed interval ``[low, high]`` (``high`` may be inf) around ``omega0`` on which ``Phi <= 0``, or None
    where ``Phi(omega0)`` is not negative definite.

    From ``omega0`` the interval extends over each next segment between candidate crossings that tests
    negative definite (module docstring), and ends at the first candidate past which it does not; its ends
    hold by continuity. ``cuts`` are further frequencies the interval may not cross (where the recentred
    ``M`` of a sub-box has a pole), not tested; the nearest on each side of ``omega0`` bounds it (in any order).
    """
    scaled, g_s = congruent(realisation, d, g)
    if not negative(scaled.response(omega0), g_s, beta):
        return None
    found = candidates(realisation, d, g, beta)
    cuts = np.asarray(cuts, dtype=float)
    floor = float(cuts[cuts <= omega0].max(initial=0.0))
    ceiling = float(cuts[cuts > omega0].min(initial=np.inf))
    above = [c for c in found if omega0 < c < ceiling] + [ceiling]
    high = above[0]
    for c, following in zip(above[:-1], above[1:]):
        if not negative(scaled.response(_middle(c, following)), g_s, beta):
            break
        high = following
    below = [floor] + [c for c in found if floor < c <= omega0]
    low = below[-1]
    for c, preceding in zip(below[:0:-1], below[-2::-1]):
        if not negative(scaled.response(_middle(preceding, c)), g_s, beta):
            break
        low = preceding
    return float(low), float(high)
