"""Frequency responses of a state-space system from a decomposition of its state matrix made once.

``H(j w) = C (j w I - A)^-1 B + D`` is evaluated from one decomposition of ``A`` for the whole grid (Laub, IEEE
TAC 26 (1981) 407, reduces ``A`` once to Hessenberg form; a diagonal or block-diagonal form goes further), in the
first of these forms that is well conditioned:

* the modal form ``A = V diag(lambda) V^-1`` (condition of ``V`` below ``MODAL_CONDITION_MAX``), summed as partial
  fractions (:class:`PartialFractions`): a real pole ``p`` with residue ``R = (C V)_k (V^-1 B)_k`` gives
  ``R / (s - p)``, a conjugate pair ``lambda, conj(lambda)`` with residue ``R`` at ``lambda`` (``conj(R)`` at its
  partner) the second-order section ``(alpha s + beta) / (s^2 + a1 s + a0)``, ``alpha = 2 Re R``,
  ``beta = -2 Re(R conj(lambda))``, ``a1 = -2 Re lambda``, ``a0 = |lambda|^2``: one real division per pair and
  frequency where the sum over single poles takes two complex ones, summed by a compiled loop
  (:mod:`robustlv.control.sections`);
* the block-modal form (:func:`block_modal_form`): when ``A`` has clusters of nearly equal eigenvalues (a double
  integrator or another nearly defective eigenvalue, whose eigenvectors are nearly parallel: eigenvalues of
  condition number at least ``CLUSTER_CONDITION`` and those near them) the real Schur form ``A = Q T Q^T`` is
  reordered with the clusters first (LAPACK ``dtrsen``), ``T = [T11 T12; 0 T22]`` decoupled by the Sylvester
  equation ``T11 X - X T22 = -T12`` (``dtrsyl``) into ``diag(T11, T22)`` (Bavely and Stewart, "An algorithm for
  computing reducing subspaces by block diagonalization", SIAM J. Numer. Anal. 16 (1979) 359; Golub and Van Loan,
  Matrix Computations, 4th ed., sec. 7.6.3), the small cluster block ``T11`` by a back-substitution over its
  complex Schur form (:func:`schur_response`) and ``T22``, without the clusters, in modal form: its eigenvectors
  are those of ``A`` for the other eigenvalues, ``x = Q [I X; 0 I] [0; y]``, so ``y`` is the bottom of
  ``Q^T x`` (no second eigen-decomposition). The similarity
  ``Q [I X; 0 I] diag(I, V2)`` must have a condition number below ``MODAL_CONDITION_MAX``
  (:func:`decoupling_condition` times that of ``V2``); a cluster takes every eigenvalue within
  ``CLUSTER_TOLERANCE`` of a centre, so that a nearby eigenvalue does not make ``X`` large;
* otherwise the complex Schur form ``A = Z T Z^H`` by one triangular back-substitution over the whole grid
  (:func:`schur_response`), backward stable whatever the eigenvectors.

The decompositions are kept for the last ``MODAL_CACHE_SIZE`` systems, keyed by the bytes of their matrices: a
loop's margins evaluate its response a dozen times on different grids.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import scipy.linalg
from scipy.linalg.lapack import dtrsen, dtrsyl, zgecon

from robustlv.control.sections import sections_response

MODAL_CONDITION_MAX = 1e8
"""Largest condition number of the similarity (eigenvectors, or block-diagonalising transform) for which
:func:`frequency_response` uses the modal or block-modal form."""
MODAL_CACHE_SIZE = 32
"""Decompositions kept (:func:`modal_form`, :func:`block_modal_form`, :func:`schur_form`)."""
CLUSTER_CONDITION = 1e4
"""Eigenvalues whose condition number (:func:`eigenvalue_conditions`) reaches this are the centres of the clusters of
the block-modal form (the square root of ``MODAL_CONDITION_MAX``)."""
CLUSTER_TOLERANCE = 0.1
"""The eigenvalues within this distance of a centre, relative to ``max(|centre|, 1)``, form its cluster."""


def _read_only(*arrays):
    for array in arrays:
        array.flags.writeable = False
    return arrays


def _keyed(*matrices):
    matrices = [np.ascontiguousarray(m, float) for m in matrices]
    return tuple(m.shape for m in matrices), *(m.tobytes() for m in matrices)


def _unkeyed(shapes, *data):
    return [np.frombuffer(m, float).reshape(s) for m, s in zip(data, shapes)]


@functools.lru_cache(maxsize=MODAL_CACHE_SIZE)
def _eigen(shape, a):
    return _read_only(*np.linalg.eig(np.frombuffer(a, float).reshape(shape)))


def eigen(a):
    """``(lambda, V)`` of ``numpy.linalg.eig(a)``, kept for the last ``MODAL_CACHE_SIZE`` matrices keyed by their
    bytes (read-only arrays): the modal form of a loop and the search for its modes share one decomposition."""
    a = np.ascontiguousarray(a, float)
    return _eigen(a.shape, a.tobytes())


@dataclasses.dataclass(frozen=True, kw_only=True)
class PartialFractions:
    """``H(s) - D = sum_k R_k / (s - p_k) + sum_k (alpha_k s + beta_k) / (s^2 + a1_k s + a0_k)`` (module text),
    the residues flattened to ``outputs * inputs`` columns.

    Attributes
    ----------
    poles, residues : numpy.ndarray
        The real poles ``p_k`` and their (real) residues, shape ``(poles, outputs * inputs)``.
    a0, a1, alpha, beta : numpy.ndarray
        One second-order section per conjugate pair (``a0, a1`` of shape ``(pairs,)``; ``alpha, beta`` of shape
        ``(pairs, outputs * inputs)``).
    """

    poles: np.ndarray
    residues: np.ndarray
    a0: np.ndarray
    a1: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray

    @classmethod
    def of_modes(cls, values, left, right):
        """The sections of ``(C V) diag(1 / (s - lambda)) (V^-1 B)`` from the eigenvalues ``values`` of a real
        matrix (conjugate pairs exact, as LAPACK ``dgeev`` returns them), ``left = C V`` and ``right = V^-1 B``."""
        weights = (left.T[:, :, None] * right[:, None, :]).reshape(values.size, -1)  # (C V)_on (V^-1 B)_ni
        real, upper = values.imag == 0, values.imag > 0
        pair, residue = values[upper], weights[upper]
        arrays = {"poles": values.real[real], "residues": weights[real].real, "a0": np.abs(pair) ** 2,
                  "a1": -2.0 * pair.real, "alpha": 2.0 * residue.real,
                  "beta": -2.0 * (residue * pair.conj()[:, None]).real}
        return cls(**{name: np.ascontiguousarray(array, float) for name, array in arrays.items()})

    def response(self, omega):
        """``H(j w) - D`` on ``omega``, shape ``(len(omega), outputs * inputs)``: with ``d = a0 - w^2 + j a1 w``,
        ``(beta + j alpha w) / d`` per section, and ``(-p - j w) R / (p^2 + w^2)`` per real pole
        (:func:`robustlv.control.sections.sections_response`, compiled)."""
        return sections_response(np.ascontiguousarray(omega, float), self.a0, self.a1, self.alpha, self.beta,
                                 self.poles, self.residues)


def solved_if_conditioned(vectors, b, factor=1.0):
    """``V^-1 B`` when ``factor`` times the condition number of ``V`` is below ``MODAL_CONDITION_MAX``, else None
    (``factor``: the condition of a similarity applied before ``V``). The condition is
    LAPACK's 1-norm estimate ``|V|_1 / rcond`` (``zgecon``, Higham's estimator; Golub and Van Loan, sec. 3.5.4)
    from the LU factors that also give the solve, where an SVD would cost more than the solve."""
    factors = scipy.linalg.lu_factor(vectors, check_finite=False)
    rcond, info = zgecon(factors[0], np.linalg.norm(vectors, 1), norm="1")
    if info != 0 or not rcond * MODAL_CONDITION_MAX > factor:
        return None
    return scipy.linalg.lu_solve(factors, b.astype(complex), check_finite=False)


@functools.lru_cache(maxsize=MODAL_CACHE_SIZE)
def _modal_form(shapes, a, b, c):
    a, b, c = _unkeyed(shapes, a, b, c)
    values, vectors = eigen(a)
    right = solved_if_conditioned(vectors, b)
    return None if right is None else _read_only(values, c @ vectors, right)


def modal_form(a, b, c):
    """``(lambda, C V, V^-1 B)`` of ``A = V diag(lambda) V^-1``, None when ``V``'s condition number
    (:func:`solved_if_conditioned`) is not below ``MODAL_CONDITION_MAX``. Kept for the last ``MODAL_CACHE_SIZE``
    systems, keyed by the bytes of ``A, B, C``: the same matrices give the same arrays (read-only), computed once."""
    return _modal_form(*_keyed(a, b, c))


@functools.lru_cache(maxsize=MODAL_CACHE_SIZE)
def _partial_fractions(shapes, a, b, c):
    modal = _modal_form(shapes, a, b, c)
    return None if modal is None else PartialFractions.of_modes(*modal)


@dataclasses.dataclass(frozen=True, kw_only=True)
class BlockModalForm:
    """``H(s) - D = C1 (s I - T11)^-1 B1 + (partial fractions of the rest)`` (module text).

    Attributes
    ----------
    cluster : numpy.ndarray
        ``R`` of the complex Schur form ``T11 = U R U^H`` of the clustered eigenvalues' block of the reordered real
        Schur form.
    cluster_b, cluster_c : numpy.ndarray
        ``U^H B1`` and ``C1 U``, ``B1``, ``C1`` the block's input and output matrices after the decoupling.
    rest : PartialFractions
        The other eigenvalues, in modal form.
    outputs, inputs : int
    """

    cluster: np.ndarray
    cluster_b: np.ndarray
    cluster_c: np.ndarray
    rest: PartialFractions
    outputs: int
    inputs: int

    def response(self, omega):
        """``H(j w) - D`` on ``omega``, shape ``(len(omega), outputs * inputs)``: the cluster block by
        :func:`schur_response` (a back-substitution over its few rows), the partial fractions for the rest."""
        cluster = schur_response(self.cluster, self.cluster_b, self.cluster_c, omega)
        return cluster.reshape(omega.size, -1) + self.rest.response(omega)


def eigenvalue_conditions(values, vectors):
    """The condition number of each eigenvalue, ``|x_i| |y_i|`` with ``x_i`` the column of ``V`` and ``y_i^H`` the
    row of ``V^-1`` (right and left eigenvectors with ``y_i^H x_i = 1``; Golub and Van Loan, sec. 7.2.2): large
    for the eigenvalues of a nearly defective cluster, whose eigenvectors are nearly parallel."""
    return np.linalg.norm(vectors, axis=0) * np.linalg.norm(np.linalg.inv(vectors), axis=1)


def clustered(values, centres, tolerance=CLUSTER_TOLERANCE):
    """Mask of the eigenvalues ``values`` that lie within ``tolerance * max(|c|, 1)`` of one of ``centres``."""
    distance = np.abs(values[:, None] - centres[None, :])
    return (distance <= tolerance * np.maximum(np.abs(centres), 1.0)[None, :]).any(axis=1)


def _schur_eigenvalues(t):
    """Eigenvalues of a real Schur form, one per diagonal position: the pair of each 2x2 block ``[a b; c d]`` on its
    two rows, ``(a + d) / 2 +- sqrt(((a - d) / 2)^2 + b c)``."""
    values = np.diag(t).astype(complex)
    i = np.flatnonzero(np.diag(t, -1))
    a, b, c, d = t[i, i], t[i, i + 1], t[i + 1, i], t[i + 1, i + 1]
    mean, root = (a + d) / 2.0, np.sqrt(((a - d) / 2.0) ** 2 + b * c + 0j)
    values[i], values[i + 1] = mean + root, mean - root
    return values


def decoupling_condition(x):
    """Condition number of ``S = [I X; 0 I]``, ``((sqrt(|X|^2 + 4) + |X|) / 2)^2`` with ``|X|`` the largest singular
    value (the singular values of ``S`` are ``(sqrt(s^2 + 4) +- s) / 2`` for each singular value ``s`` of ``X``)."""
    size = float(np.linalg.norm(x, 2)) if x.size else 0.0
    return ((np.hypot(size, 2.0) + size) / 2.0) ** 2


@functools.lru_cache(maxsize=MODAL_CACHE_SIZE)
def _block_modal_form(shapes, a, b, c):
    a, b, c = _unkeyed(shapes, a, b, c)
    values, vectors = eigen(a)
    centres = values[eigenvalue_conditions(values, vectors) >= CLUSTER_CONDITION]
    t, q = scipy.linalg.schur(a, output="real")
    select = clustered(_schur_eigenvalues(t), centres)
    if not select.any() or select.all():
        return None
    t, q, _, _, k, _, _, info = dtrsen(select.astype(np.int32), t, q, job="N")
    if info != 0:
        return None
    x, scale, info = dtrsyl(t[:k, :k], t[k:, k:], -t[:k, k:], isgn=-1)
    if info != 0 or scale == 0:
        return None
    x = x / scale
    qb, cq = q.T @ b, c @ q
    b1, b2 = qb[:k] - x @ qb[k:], qb[k:]
    c1, c2 = cq[:, :k], cq[:, :k] @ x + cq[:, k:]
    rest = ~clustered(values, centres)
    if np.count_nonzero(rest) != a.shape[0] - k:
        return None
    values, vectors = values[rest], (q.T @ vectors[:, rest])[k:]
    right = solved_if_conditioned(vectors, b2, decoupling_condition(x))
    if right is None:
        return None
    rest = PartialFractions.of_modes(values, c2 @ vectors, right)
    r, u = scipy.linalg.schur(t[:k, :k], output="complex")
    return BlockModalForm(cluster=r, cluster_b=u.conj().T @ b1, cluster_c=c1 @ u, rest=rest, outputs=c.shape[0],
                          inputs=b.shape[1])


def block_modal_form(a, b, c):
    """The :class:`BlockModalForm` of ``A, B, C`` (module text), None when ``A`` has no ill-conditioned eigenvalue,
    when its eigenvalues are all clustered, or when the decoupling transform times the eigenvectors of the rest has a
    condition number not below ``MODAL_CONDITION_MAX``. Kept as :func:`modal_form` keeps its forms."""
    return _block_modal_form(*_keyed(a, b, c))


@functools.lru_cache(maxsize=MODAL_CACHE_SIZE)
def _schur_form(shapes, a, b, c):
    a, b, c = _unkeyed(shapes, a, b, c)
    t, z = scipy.linalg.schur(a, output="complex")
    return _read_only(t, z.conj().T @ b, c @ z)


def schur_form(a, b, c):
    """``(T, Z^H B, C Z)`` of the complex Schur form ``A = Z T Z^H`` (``Z`` unitary, ``T`` upper triangular), kept
    as :func:`modal_form` keeps its forms."""
    return _schur_form(*_keyed(a, b, c))


def schur_response(t, zb, cz, omega):
    """``(C Z) (j w I - T)^-1 (Z^H B)`` on ``omega``, shape ``(len(omega), outputs, inputs)``: one back-substitution
    for the whole grid, row by row from the last, ``x_i = (r_i + T[i, i+1:] x[i+1:]) / (j w - T[i, i])``
    (Golub and Van Loan, Matrix Computations, 4th ed., sec. 3.1.2 and 7.6; Laub, IEEE TAC 26 (1981) 407, solves
    the same system from the Hessenberg form)."""
    n, s = t.shape[0], 1j * omega
    x = np.empty((n, omega.size, zb.shape[1]), complex)
    for i in range(n - 1, -1, -1):
        r = zb[i][None, :] + np.tensordot(t[i, i + 1:], x[i + 1:], axes=1) if i < n - 1 else \
            np.broadcast_to(zb[i], (omega.size, zb.shape[1]))
        x[i] = r / (s - t[i, i])[:, None]
    return np.einsum("oj,jki->koi", cz, x)


def frequency_response(system, omega):
    """Complex frequency response ``H(j w)`` of a StateSpace, shape ``(len(omega), outputs, inputs)``, from the
    modal form's partial fractions, else the block-modal form, else the complex Schur form (module text), where
    python-control solves the Hessenberg form once per frequency (slycot ``tb05ad``)."""
    omega = np.asarray(omega, float).reshape(-1)
    a, b, c, d = (np.asarray(m, float) for m in (system.A, system.B, system.C, system.D))
    if not a.shape[0]:
        return np.broadcast_to(d, (omega.size, *d.shape)).astype(complex)
    key = _keyed(a, b, c)
    form = _partial_fractions(*key)
    if form is None:
        form = _block_modal_form(*key)
    if form is None:
        return schur_response(*_schur_form(*key), omega) + d[None]
    return form.response(omega).reshape(omega.size, *d.shape) + d[None]
