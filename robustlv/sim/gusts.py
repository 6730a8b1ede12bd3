"""Wind-gust inputs: the (1 - cos) pulse and seeded random gusts with the Dryden spectrum.

The Dryden lateral turbulence of intensity ``sigma`` and scale length ``L``
seen at airspeed ``V`` has the spectrum
``Phi(w) = sigma^2 (L / (pi V)) (1 + 3 (L w / V)^2) / (1 + (L w / V)^2)^2``
(MIL-F-8785C), that is the output of ``G(s) = (1 + sqrt(3) tau s) / (1 + tau s)^2``,
``tau = L / V``, driven by white noise and scaled to the variance ``sigma^2``;
its autocorrelation is ``R(xi) = sigma^2 exp(-xi / tau) (1 - xi / (2 tau))``.
The samples are the exact discretisation of that process at the time step:
``x_{k+1} = Phi x_k + v_k`` with ``Phi = exp(A dt)`` and
``cov(v_k) = P - Phi P Phi^T``, ``P`` the stationary covariance
(``A P + P A^T + B B^T = 0``), started from the stationary distribution.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import expm, solve_continuous_lyapunov
from scipy.signal import tf2ss

from robustlv.control.responses import gust_pulse
from robustlv.sim.errors import SimulationError

__all__ = ["dryden_gust", "dryden_filter", "gust_pulse"]


def dryden_filter(length_ft, velocity_ft_s):
    """``(A, B, C)`` of ``G(s) = (1 + sqrt(3) tau s) / (1 + tau s)^2``, ``tau = length_ft / velocity_ft_s``."""
    tau = length_ft / velocity_ft_s
    a, b, c, _ = tf2ss([np.sqrt(3.0) * tau, 1.0], [tau * tau, 2.0 * tau, 1.0])
    return a, b, c


def dryden_gust(time_s: ArrayLike, *, sigma_ft_s: float, length_ft: float, velocity_ft_s: float,
                seed: int = 0) -> np.ndarray:
    """Samples of a Dryden lateral gust (ft/s) at evenly spaced ``time_s`` (module docstring).

    Parameters
    ----------
    time_s : array_like
        Evenly spaced times (s).
    sigma_ft_s : float
        RMS gust velocity.
    length_ft : float
        Turbulence scale length L.
    velocity_ft_s : float
        Airspeed V.
    seed : int
        Seed of :func:`numpy.random.default_rng`; the same seed gives the same gust.

    Returns
    -------
    numpy.ndarray
    """
    t = np.asarray(time_s, float)
    steps = np.diff(t)
    if t.size < 2 or np.ptp(steps) > 1e-9 * max(steps.max(), 1.0) or steps.min() <= 0:
        raise SimulationError("Dryden gust times", f"{t.size} times with steps from {steps.min(initial=0):g} to "
                              f"{steps.max(initial=0):g} s", "at least two evenly spaced increasing times")
    if sigma_ft_s < 0 or length_ft <= 0 or velocity_ft_s <= 0:
        raise SimulationError("Dryden gust", f"sigma {sigma_ft_s:g} ft/s, L {length_ft:g} ft, V {velocity_ft_s:g} "
                              "ft/s", "sigma >= 0 and positive scale length and airspeed")
    a, b, c = dryden_filter(length_ft, velocity_ft_s)
    p = solve_continuous_lyapunov(a, -b @ b.T)
    scale = sigma_ft_s / np.sqrt((c @ p @ c.T).item())
    phi = expm(a * steps[0])
    q = p - phi @ p @ phi.T
    rng = np.random.default_rng(seed)
    root_p, root_q = np.linalg.cholesky(p), np.linalg.cholesky(q + 1e-15 * np.trace(q) * np.eye(len(q)))
    x = root_p @ rng.standard_normal(len(p))
    noise = rng.standard_normal((t.size, len(p))) @ root_q.T
    out = np.empty(t.size)
    for k in range(t.size):
        out[k] = (c @ x).item()
        x = phi @ x + noise[k]
    return scale * out
