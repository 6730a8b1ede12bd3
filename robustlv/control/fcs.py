"""The analysis-phase flight control system (reference document sections 2.2 and 6.5-6.7) as one named StateSpace.

Each loop (roll, pitch, yaw) computes its acceleration demand as a state
feedback ``demand = -sum_j K_j s_j`` over measured signals ``s_j`` and passes
it through a second-order low-pass filter. The feedback signals are named as
the design states:

* ``theta``, ``psi``, ``phi``: attitude errors ``<x>_imu - <x>_cmd``;
* ``q``, ``r``, ``p``: rates ``<x>_imu``;
* ``alpha``, ``beta``: the accelerometer estimates (:mod:`robustlv.control.estimators`);
* ``<x>_int``: integrals of the signal of ``<x>``.

Inputs of the system: the commands ``phi_cmd``, ``theta_cmd``, ``psi_cmd`` (rad),
the IMU signals, and for the estimators the accelerometers ``acc_y``, ``acc_z``
and the gimbal angles. Outputs: ``roll``, ``pitch``, ``yaw`` (rad/s^2).
"""

from __future__ import annotations

import dataclasses

import control

from robustlv.control.design_model import integrand
from robustlv.control.errors import ControlError
from robustlv.control.estimators import estimator_system
from robustlv.control.filters import gain_block, integrator, low_pass
from robustlv.control.signals import connect

ATTITUDES = ("phi", "theta", "psi")
RATES = {"p": "p_imu", "q": "q_imu", "r": "r_imu"}
INCIDENCES = ("alpha", "beta")
DEMANDS = ("roll", "pitch", "yaw")


@dataclasses.dataclass(frozen=True)
class AxisLaw:
    """One loop: ``demand = -sum_j gains[j] * signal(feedback[j])``, then the low-pass filter."""

    demand: str
    feedback: tuple
    gains: tuple


@dataclasses.dataclass(frozen=True)
class FlightControlLaw:
    """The whole analysis-phase FCS of one slice.

    Attributes
    ----------
    loops : tuple of AxisLaw
        The roll, pitch and yaw loops.
    estimators : tuple of IncidenceEstimator
        One per incidence that a loop feeds back.
    lowpass_bandwidth_rad_s, lowpass_damping : float
        The low-pass filter of every loop.
    """

    loops: tuple
    estimators: tuple = ()
    lowpass_bandwidth_rad_s: float = 30.0
    lowpass_damping: float = 0.7

    def loop(self, demand: str) -> AxisLaw:
        """The :class:`AxisLaw` of ``demand``."""
        for law in self.loops:
            if law.demand == demand:
                return law
        raise ControlError("flight control law", f"no {demand} loop", f"one of {[loop.demand for loop in self.loops]}")


def _signal(name):
    """Signal carrying feedback state ``name``."""
    if name in ATTITUDES:
        return f"{name}_err"
    if name in RATES:
        return RATES[name]
    if name in INCIDENCES:
        return f"{name}_est"
    if integrand(name) is not None:
        return name
    raise ControlError("flight control law", f'the feedback state "{name}"',
                       f"an attitude {ATTITUDES}, a rate {tuple(RATES)}, an incidence {INCIDENCES} or <x>_int")


def flight_control_system(law: FlightControlLaw) -> control.StateSpace:
    """The FCS of ``law`` as a named StateSpace (inputs and outputs: module docstring).

    Returns
    -------
    control.StateSpace
        States named after the blocks: ``<x>_int`` integrators, estimator and
        filter states.
    """
    used = {name for loop in law.loops for name in loop.feedback}
    used |= {integrand(name) for name in used if integrand(name)}
    blocks, inputs = [], []
    for attitude in ATTITUDES:
        if attitude in used:
            blocks.append(gain_block([[1.0, -1.0]], [f"{attitude}_imu", f"{attitude}_cmd"], [f"{attitude}_err"],
                                     f"{attitude}_error"))
            inputs += [f"{attitude}_imu", f"{attitude}_cmd"]
    inputs += [RATES[r] for r in RATES if r in used]
    for estimator in law.estimators:
        if estimator.incidence in used:
            blocks.append(estimator_system(estimator))
            inputs += [estimator.accelerometer] + [name for name, _ in estimator.deflection_coefficients]
    missing = [x for x in INCIDENCES if x in used and x not in {e.incidence for e in law.estimators}]
    if missing:
        raise ControlError("flight control law", f"feedback of {missing} without an estimator",
                           "an IncidenceEstimator for every fed-back incidence")
    for name in sorted(n for n in used if integrand(n)):
        blocks.append(integrator(input=_signal(integrand(name)), output=name, name=f"{name}_integrator"))
    for loop in law.loops:
        signals = [_signal(n) for n in loop.feedback]
        blocks.append(gain_block([[-g for g in loop.gains]], signals, [f"{loop.demand}_raw"], f"{loop.demand}_gain"))
        blocks.append(low_pass(law.lowpass_bandwidth_rad_s, damping=law.lowpass_damping,
                               input=f"{loop.demand}_raw", output=loop.demand, name=f"{loop.demand}_lowpass"))
    inputs = list(dict.fromkeys(inputs))
    return connect(blocks, inputs, [loop.demand for loop in law.loops], name="fcs")
