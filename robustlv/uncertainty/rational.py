"""Exact rational dependence on one parameter: a fit from several perturbation levels, realised as an LFT.

A vehicle model whose matrices ``P = [A B; C D]`` are rational in one
parameter ``t`` (a mass or an inertia enters as ``1 / m``, a CG station or a
slosh frequency as a polynomial) is, with ``H(t) = P(t) - P(0)``,

    H(t) = N(t) / d(t),   N(t) = N_1 t + ... + N_q t^q,   d(t) = 1 + d_1 t + ... + d_q t^q,

one scalar denominator common to every entry (the least common multiple of
the entries' denominators). :func:`fit_rational` finds ``d`` and ``N`` from
``H`` at ``K >= q + 1`` levels ``t_i`` by the linearised (Levy) least squares
``d(t_i) H(t_i) = N(t_i)``: eliminating ``N`` through the Vandermonde matrix
``V = [t_i^k]`` leaves ``(I - V V^+) d(T) H = 0``, linear in ``d_1 .. d_q``
(each entry's samples scaled to unit size, entries below ``ENTRY_FLOOR`` of
the largest only as far as that floor: rounding-level changes carry no
information about the denominator). For data that is rational of
degree at most ``q`` the fit is exact.

The Taylor (Markov) coefficients ``H(t) = sum_k M_k t^k`` follow from
``d H = N``: ``M_k = N_k - sum_j d_j M_(k-j)``. :func:`realise` builds the
minimal LFT from them by the Ho-Kalman algorithm: the block Hankel matrix
``[M_(i+j-1)]`` (``q`` by ``q`` blocks) has the SVD ``U S V^T``; with its
``r`` singular values above the tolerance kept,

    L = first block row of U S^(1/2),   R = first block column of S^(1/2) V^T,
    Q = S^(-1/2) U^T [M_(i+j)] V S^(-1/2),

and ``H(t) = L t (I - Q t)^-1 R`` with ``t`` repeated ``r`` times: the
McMillan degree of ``H`` in ``1/t``, which is the order of a minimal LFR
(Magni, *Linear Fractional Representation Toolbox*, ONERA TR 2006; MATLAB's
``ureal``-based LFTs are exact in the same way for rational dependence). For
an affine parameter ``q = 1``, ``Q = 0`` and ``L R`` is the SVD of the one
change matrix: the reference document's IFL wires (section 4.2).
"""

import dataclasses

import numpy as np

ENTRY_FLOOR = 1e-6

@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class RationalFit:
    """``H(t) = N(t) / d(t)``: ``denominator`` ``(d_1 .. d_q)``, ``numerator`` ``(N_1 .. N_q)`` stacked on axis 0."""

    denominator: np.ndarray
    numerator: np.ndarray

    @property
    def order(self):
        return len(self.denominator)

    def __call__(self, t):
        powers = t ** np.arange(1, self.order + 1)
        return np.tensordot(powers, self.numerator, axes=1) / (1.0 + powers @ self.denominator)

    def markov(self, count):
        """Taylor coefficients ``M_1 .. M_count`` of ``H`` about ``t = 0``."""
        out = []
        for k in range(1, count + 1):
            m = self.numerator[k - 1].copy() if k <= self.order else np.zeros_like(self.numerator[0])
            for j in range(1, min(k - 1, self.order) + 1):
                m -= self.denominator[j - 1] * out[k - j - 1]
            out.append(m)
        return out


@dataclasses.dataclass(frozen=True, kw_only=True, eq=False)
class Realisation:
    """``H(t) = columns t (I - feedthrough t)^-1 rows``; ``singular_values`` of the Hankel matrix kept and dropped."""

    columns: np.ndarray
    rows: np.ndarray
    feedthrough: np.ndarray
    singular_values: tuple
    dropped: tuple


def fit_rational(levels, changes, order):
    """The rational fit of degree ``order`` to ``changes[i] = H(levels[i])`` (see the module docstring).

    Parameters
    ----------
    levels : array_like, shape (K,)
        Non-zero parameter levels ``t_i``, ``K >= order + 1``.
    changes : sequence of ndarray
        ``H(t_i)``, all of one shape.
    order : int
        Degree ``q`` of numerator and denominator.

    Returns
    -------
    RationalFit
    """
    t = np.asarray(levels, float)
    shape = changes[0].shape
    x = np.array([np.asarray(h, float).ravel() for h in changes])
    scale = np.abs(x).max(axis=0)
    live = scale > 0
    x = x[:, live] / np.maximum(scale[live], ENTRY_FLOOR * scale.max())
    v = t[:, None] ** np.arange(1, order + 1)
    complement = np.eye(len(t)) - v @ np.linalg.pinv(v)
    columns = np.stack([(complement @ (t[:, None] ** j * x)).ravel() for j in range(1, order + 1)], axis=1)
    d = np.linalg.lstsq(columns, -(complement @ x).ravel(), rcond=None)[0]
    weighted = (1.0 + v @ d)[:, None] * np.array([np.asarray(h, float).ravel() for h in changes])
    numerator = np.linalg.lstsq(v, weighted, rcond=None)[0].reshape((order,) + shape)
    return RationalFit(denominator=d, numerator=numerator)


def realise(markov, tolerance, rounding):
    """Minimal LFT of the Taylor coefficients ``markov`` (``M_1 .. M_2q``) by Ho-Kalman (module docstring).

    Hankel singular values below ``tolerance`` times the largest are dropped
    (those above ``rounding`` times the largest are listed in ``dropped``).
    """
    q = len(markov) // 2
    rows, cols = markov[0].shape
    top = max(np.linalg.norm(m, 2) for m in markov) if markov else 0.0
    empty = Realisation(columns=np.zeros((rows, 0)), rows=np.zeros((0, cols)), feedthrough=np.zeros((0, 0)),
                        singular_values=(), dropped=())
    if top == 0.0:
        return empty
    hankel = np.block([[markov[i + j] for j in range(q)] for i in range(q)])
    shifted = np.block([[markov[i + j + 1] for j in range(q)] for i in range(q)])
    u, s, vt = np.linalg.svd(hankel, full_matrices=False)
    keep = s > tolerance * s[0]
    dropped = tuple(float(x) for x in s[~keep] if x > rounding * s[0])
    if not keep.any():
        return dataclasses.replace(empty, dropped=dropped)
    root = np.sqrt(s[keep])
    observability = u[:, keep] * root
    controllability = root[:, None] * vt[keep]
    feedthrough = (u[:, keep].T @ shifted @ vt[keep].T) / np.outer(root, root)
    return Realisation(columns=observability[:rows], rows=controllability[:, :cols], feedthrough=feedthrough,
                       singular_values=tuple(float(x) for x in s[keep]), dropped=dropped)
