"""Disk margins of a broken loop: each loop alone and all loops of an axis at once.

The disk margin alpha of a loop transfer L (negative feedback) with skew
sigma is ``1 / sup_w mu(S + (sigma - 1) / 2 I)``, ``S = (I + L)^-1`` (mu over
one complex scalar per loop; for one loop the magnitude itself). Every
multiplicative gain and phase change ``f`` of each loop inside the disk::

    D(alpha, sigma) = { (1 + (1 - sigma) delta / 2) / (1 - (1 + sigma) delta / 2) : |delta| < alpha }

keeps the closed loop stable; the disk meets the real axis at
``gamma_min = (1 - alpha (1 - sigma) / 2) / (1 + alpha (1 + sigma) / 2)`` and
``gamma_max = (1 + alpha (1 - sigma) / 2) / (1 - alpha (1 + sigma) / 2)``
(the gain range guaranteed) and guarantees the phase
``arccos((1 + gamma_min gamma_max) / (gamma_min + gamma_max))``. Seiler,
Packard and Gahinet, "An introduction to disk margins", IEEE Control
Systems Magazine 40(5), 2020. The sweep is python-control's ``disk_margins``
computed on the modal frequency response of the loop
(:func:`robustlv.control.modal.frequency_response`: one eigen-decomposition
for the whole grid instead of python-control's solve per frequency), the
mu of two loops in closed form (:func:`two_scalar_mu`), of more loops
bounded by slycot's ab13md as python-control does; the tests check it
against ``control.disk_margins`` itself and against ab13md.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import control
import numpy as np
from numpy.typing import ArrayLike
from slycot import ab13md

from robustlv.control.modal import frequency_response

MARGIN_REFINE_POINTS = 81


@dataclasses.dataclass(frozen=True, kw_only=True)
class DiskMargin:
    """The disk margin of one loop or of several loops at once.

    Attributes
    ----------
    loop : str
        The demand of a single loop, or the demands joined by ``+`` (multi-loop).
    alpha : float
        Disk size (+inf: no frequency limits it).
    skew : float
    freq_rad_s : float
        Where the smallest disk is.
    gain_db : tuple of float
        ``(low, high)``: the guaranteed gain range, 20 log10 of ``gamma_min`` and ``gamma_max``.
    phase_deg : float
        The guaranteed phase change, either way.
    """

    loop: str
    alpha: float
    skew: float
    freq_rad_s: float
    gain_db: tuple
    phase_deg: float


def disk_range(alpha, skew=0.0):
    """``(gain_low_db, gain_high_db, phase_deg)`` that a disk of size ``alpha`` and skew ``skew`` guarantees.

    When ``alpha (1 + skew) / 2 >= 1`` the disk is the half-plane ``Re f > gamma_min`` (or beyond): no upper gain
    limit, and the phase ``arccos(gamma_min)``; ``alpha`` 0 (no disk) guarantees no gain and no phase.
    """
    low = (1 - alpha * (1 - skew) / 2) / (1 + alpha * (1 + skew) / 2)
    low_db = float(20 * np.log10(low)) if low > 0 else -np.inf
    denominator = 1 - alpha * (1 + skew) / 2
    if denominator <= 0:
        return low_db, np.inf, float(np.degrees(np.arccos(np.clip(low, -1.0, 1.0))))
    high = (1 + alpha * (1 - skew) / 2) / denominator
    cosine = (1 + low * high) / (low + high)
    phase = 0.0 if cosine >= 1 else (float(np.degrees(np.arccos(cosine))) if cosine > -1 else np.inf)
    return low_db, float(20 * np.log10(high)), phase


def disk_alphas(loop, omega, skew=0.0):
    """alpha(w) = 1 / mu(S(j w) + (skew - 1) / 2 I) on ``omega`` (one complex scalar per loop)."""
    return response_alphas(frequency_response(loop, omega), skew)


def response_alphas(response, skew=0.0):
    """:func:`disk_alphas` of a loop's frequency response ``L(j w)``, shape ``(len(omega), loops, loops)``."""
    n = response.shape[1]
    if response.shape[2] != n:
        raise ValueError(f"disk margin: found a {n}x{response.shape[2]} loop; expected a square loop transfer")
    eye = np.eye(n)
    shift = 0.5 * (skew - 1.0)
    if n == 1:
        return 1.0 / np.abs(1.0 / (1.0 + response[:, 0, 0]) + shift)
    if n == 2:
        return 1.0 / two_scalar_mu(_inverse_2x2(eye[None] + response) + shift * eye[None])
    return 1.0 / _largest_mu(np.linalg.inv(eye[None] + response) + shift * eye[None])


def _inverse_2x2(m):
    """``[[d, -b], [-c, a]] / (a d - b c)`` of each 2x2 matrix ``[[a, b], [c, d]]`` of ``m`` (shape ``(..., 2, 2)``)."""
    a, b, c, d = m[..., 0, 0], m[..., 0, 1], m[..., 1, 0], m[..., 1, 1]
    determinant = a * d - b * c
    return np.stack([np.stack([d, -b], axis=-1), np.stack([-c, a], axis=-1)], axis=-2) / determinant[..., None, None]


def two_scalar_mu(matrices):
    """mu of 2x2 matrices ``M`` (shape ``(..., 2, 2)``) over two complex scalars, in closed form.

    With two complex scalar blocks mu equals its upper bound ``inf_D sigma_max(D M D^-1)``, ``D = diag(d, 1)``
    (Doyle, "Analysis of feedback systems with structured uncertainties", IEE Proc. D 129 (1982) 242: equality
    for ``2 S + F <= 3`` blocks; Packard and Doyle, Automatica 29 (1993) 71, sec. 9). For a 2x2 matrix
    ``sigma_max^2 = (|N|_F^2 + sqrt(|N|_F^4 - 4 |det N|^2)) / 2``, increasing in ``|N|_F`` at fixed ``det N``;
    ``det`` does not depend on ``d`` and ``|D M D^-1|_F^2 = |m11|^2 + |m22|^2 + d^2 |m12|^2 + |m21|^2 / d^2`` is
    least at ``d^2 = |m21| / |m12|``, so::

        mu(M) = sqrt((F + sqrt(F^2 - 4 |det M|^2)) / 2),   F = |m11|^2 + |m22|^2 + 2 |m12| |m21|.
    """
    m11, m12, m21, m22 = (matrices[..., i, j] for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)))
    frobenius = np.abs(m11) ** 2 + np.abs(m22) ** 2 + 2.0 * np.abs(m12) * np.abs(m21)
    determinant = np.abs(m11 * m22 - m12 * m21)
    return np.sqrt(0.5 * (frobenius + np.sqrt(np.maximum(frobenius ** 2 - 4.0 * determinant ** 2, 0.0))))


def _largest_mu(matrices):
    """mu upper bounds (ab13md, one complex scalar per loop) where they can set the largest over the grid.

    ``mu <= sigma_max``: the frequencies are visited by decreasing ``sigma_max`` and ab13md stops once
    ``sigma_max`` falls below the largest mu found; elsewhere the value returned is ``sigma_max`` capped at that
    largest mu, an upper bound that does not change the maximum.
    """
    n = matrices.shape[1]
    blocks, kinds = np.ones(n, dtype=int), np.full(n, 2, dtype=int)
    sigma = np.linalg.norm(matrices, ord=2, axis=(1, 2))
    mu = sigma.copy()
    best = 0.0
    for i in np.argsort(-sigma):
        if sigma[i] <= best:
            break
        mu[i] = ab13md(matrices[i], blocks, kinds)[0]
        best = max(best, mu[i])
    return np.minimum(mu, max(best, np.finfo(float).tiny))


def disk_margin(loop: control.StateSpace, omega: ArrayLike, *, skew: float = 0.0,
                name: str | None = None) -> DiskMargin:
    """The :class:`DiskMargin` of a square loop transfer matrix on ``omega``, refined around its minimum.

    Parameters
    ----------
    loop : control.StateSpace
        L, negative-feedback convention (e.g. :func:`robustlv.analysis.broken_loop`); SISO for a
        loop-at-a-time margin, MIMO for the simultaneous one.
    omega : array_like
        Frequencies (rad/s) that resolve the loop's lightly damped modes.
    skew : float
    name : str, optional
        Default: the loop's inputs joined by ``+``.
    """
    return response_disk_margin(lambda w: frequency_response(loop, w), omega, skew=skew,
                                name=name or "+".join(loop.input_labels))


def response_disk_margin(response: Callable[[np.ndarray], np.ndarray], omega: ArrayLike, *, skew: float = 0.0,
                         name: str) -> DiskMargin:
    """:func:`disk_margin` of the loop whose frequency response ``response(omega)`` gives, shape
    ``(len(omega), loops, loops)``, refined around its minimum the same way."""
    omega = np.unique(np.asarray(omega, float))
    alpha = response_alphas(response(omega), skew)
    i = int(np.argmin(alpha))
    near = np.linspace(omega[max(i - 1, 0)], omega[min(i + 1, omega.size - 1)], MARGIN_REFINE_POINTS)
    fine = response_alphas(response(near), skew)
    if fine.min() < alpha[i]:
        w, a = float(near[np.argmin(fine)]), float(fine.min())
    else:
        w, a = float(omega[i]), float(alpha[i])
    low, high, phase = disk_range(a, skew)
    return DiskMargin(loop=name, alpha=a, skew=float(skew), freq_rad_s=w, gain_db=(low, high), phase_deg=phase)
