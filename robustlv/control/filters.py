"""Linear filter blocks of the flight control system, as named single-input single-output StateSpace systems."""

import control
import numpy as np


def low_pass(bandwidth_rad_s, *, damping=0.7, input="u", output="y", name=None):
    """Second-order low-pass filter.

    ``y/u = w^2 / (s^2 + 2 zeta w s + w^2)`` with ``w = bandwidth_rad_s``: unit
    gain at low frequency, -40 dB/decade above ``w``.

    Parameters
    ----------
    bandwidth_rad_s : float
        Corner frequency w (rad/s), positive.
    damping : float
        Damping ratio zeta of the filter poles.
    input, output, name : str
        Signal names and system name.

    Returns
    -------
    control.StateSpace
        Two states, ``<name>_x1`` (filtered output) and ``<name>_x2`` (its rate).
    """
    w = float(bandwidth_rad_s)
    name = name or f"lowpass_{output}"
    return control.ss([[0.0, 1.0], [-w * w, -2.0 * damping * w]], [[0.0], [w * w]], [[1.0, 0.0]], [[0.0]],
                      inputs=[input], outputs=[output], states=[f"{name}_x1", f"{name}_x2"], name=name)


def notch(frequency_rad_s, *, zero_damping, pole_damping, input="u", output="y", name=None):
    """Notch filter centred on ``frequency_rad_s``.

    ``y/u = (s^2 + 2 zeta_z w s + w^2) / (s^2 + 2 zeta_p w s + w^2)``: unit gain
    far from ``w``, depth ``zeta_z / zeta_p`` at ``w``.

    Returns
    -------
    control.StateSpace
        Two states ``<name>_x1``, ``<name>_x2`` (controllable canonical form).
    """
    w = float(frequency_rad_s)
    name = name or f"notch_{output}"
    a1, a0 = 2.0 * pole_damping * w, w * w
    b1 = 2.0 * zero_damping * w
    # y = x1 + D u with D = 1; the numerator remainder (b1 - a1) s enters through C
    return control.ss([[0.0, 1.0], [-a0, -a1]], [[0.0], [1.0]], [[0.0, b1 - a1]], [[1.0]],
                      inputs=[input], outputs=[output], states=[f"{name}_x1", f"{name}_x2"], name=name)


def integrator(*, input="u", output="y", name=None):
    """Pure integrator ``y = integral(u) dt``; its state has the output's name."""
    return control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]], inputs=[input], outputs=[output], states=[output],
                      name=name or f"integrator_{output}")


def gain_block(matrix, inputs, outputs, name):
    """Static gain ``y = M u`` with named inputs and outputs."""
    matrix = np.atleast_2d(np.asarray(matrix, float))
    return control.ss(np.zeros((0, 0)), np.zeros((0, len(inputs))), np.zeros((len(outputs), 0)), matrix,
                      inputs=list(inputs), outputs=list(outputs), name=name)
