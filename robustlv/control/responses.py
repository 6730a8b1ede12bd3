"""Time responses of the linear closed loop: attitude steps and a wind-gust pulse (reference 2.1, 2.2)."""

from __future__ import annotations

import control
import numpy as np

from robustlv.control.signals import indices

STEP_RAD = np.radians(1.0)


def attitude_step_response(closed_loop: control.StateSpace, *, duration_s: float = 10.0, step_rad: float = STEP_RAD,
                           points: int = 1001) -> control.TimeResponseData:
    """Response to simultaneous attitude steps of ``step_rad`` on every command input (``*_cmd``).

    Returns
    -------
    control.TimeResponseData
        From :func:`control.forced_response`, signals named as the closed loop's outputs.
    """
    t = np.linspace(0.0, duration_s, points)
    u = np.zeros((closed_loop.ninputs, t.size))
    commands = [name for name in closed_loop.input_labels if name.endswith("_cmd")]
    u[indices(closed_loop.input_labels, commands, "closed loop", "input")] = step_rad
    return control.forced_response(closed_loop, t, u)


def gust_pulse(t, *, velocity_ft_s, start_s=1.0, length_s=2.0):
    """A (1 - cos) wind-gust pulse of peak ``velocity_ft_s`` (ft/s) from ``start_s`` for ``length_s``."""
    t = np.asarray(t, float)
    inside = (t >= start_s) & (t <= start_s + length_s)
    return np.where(inside, 0.5 * velocity_ft_s * (1.0 - np.cos(2.0 * np.pi * (t - start_s) / length_s)), 0.0)


def gust_response(closed_loop: control.StateSpace, *, velocity_ft_s: float = 30.0, duration_s: float = 10.0,
                  start_s: float = 1.0, length_s: float = 2.0, points: int = 1001) -> control.TimeResponseData:
    """Response to a (1 - cos) gust pulse on the ``gust`` input, commands at zero."""
    t = np.linspace(0.0, duration_s, points)
    u = np.zeros((closed_loop.ninputs, t.size))
    u[indices(closed_loop.input_labels, ["gust"], "closed loop", "input")[0]] = gust_pulse(
        t, velocity_ft_s=velocity_ft_s, start_s=start_s, length_s=length_s)
    return control.forced_response(closed_loop, t, u)
