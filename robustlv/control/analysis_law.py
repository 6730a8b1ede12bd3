"""The analysis-phase control law of a slice from its design file (reference document sections 2.2 and 3.2).

The coupled lateral LQR gain of the design phase is replaced by a yaw law
equal to the pitch law (the vehicle is a cylinder) and a roll PD law: through
the TVC mixing in stage 1, through the RCS mixing (linearised, continuous
jet thrust) in stage 2.
"""

from __future__ import annotations

import control
import numpy as np

from robustlv.control.design_model import axis_design_of, integrand
from robustlv.control.errors import ControlError
from robustlv.control.estimators import IncidenceEstimator
from robustlv.control.fcs import AxisLaw, FlightControlLaw
from robustlv.control.lqr import design_axis
from robustlv.control.plant import demand_model, rigid_vehicle
from robustlv.control.signals import indices
from robustlv.data.design import ControlDesign
from robustlv.data.slice import SliceDataset

PITCH_TO_YAW = {"theta": "psi", "q": "r", "alpha": "beta"}


def yaw_mirror_sign(rigid):
    """+1 or -1: the sign that maps alpha in pitch onto beta in yaw.

    With ``alpha_dot = q + ...`` and ``beta_dot = -r + ...`` (body axes, z down)
    the yaw image of alpha is -beta. Read from the kinematic terms
    ``d alpha/dt`` per q and ``d beta/dt`` per r of the rigid model, so the
    sign follows the vehicle model's convention.
    """
    states = list(rigid.state_labels)
    a = np.asarray(rigid.A)
    alpha_q = a[states.index("alpha"), states.index("q")]
    beta_r = a[states.index("beta"), states.index("r")]
    return float(np.sign(alpha_q) * np.sign(beta_r))


def yaw_law(pitch_states, pitch_gains, sign):
    """The yaw loop equal to the pitch loop: theta, q, alpha -> psi, r, sign * beta (and their integrals)."""
    feedback, gains = [], []
    for name, gain in zip(pitch_states, pitch_gains):
        base = integrand(name) or name
        image = PITCH_TO_YAW[base] + ("_int" if integrand(name) else "")
        feedback.append(image)
        gains.append(sign * gain if base == "alpha" else gain)
    return AxisLaw("yaw", tuple(feedback), tuple(gains))


def incidence_estimators(rigid, fcs):
    """Estimators of alpha (from ``acc_z`` and the ``dy_<i>``) and beta (``acc_y``, ``dz_<i>``).

    The coefficients of the acceleration equation are the rigid model's output
    equation: ``acc_z = C[acc_z, alpha] alpha + sum D[acc_z, dy_i] dy_i + ...``.
    """
    estimators = []
    states, inputs = list(rigid.state_labels), list(rigid.input_labels)
    for incidence, accelerometer, plane in (("alpha", "acc_z", "dy_"), ("beta", "acc_y", "dz_")):
        row = indices(rigid.output_labels, [accelerometer], "rigid vehicle", "output")[0]
        coefficient = float(np.asarray(rigid.C)[row, states.index(incidence)])
        gimbals = [u for u in inputs if u.startswith(plane)]
        deflections = tuple((u, float(np.asarray(rigid.D)[row, inputs.index(u)])) for u in gimbals)
        if abs(coefficient) < 1e-9:
            continue
        estimators.append(IncidenceEstimator(
            incidence, accelerometer, coefficient, deflections, fcs.estimator_bandwidth_rad_s,
            fcs.notch_frequency_rad_s, fcs.notch_zero_damping, fcs.notch_damping))
    return tuple(estimators)


def analysis_law(dataset: SliceDataset, *, rigid: control.StateSpace | None = None,
                 design: ControlDesign | None = None) -> FlightControlLaw:
    """The :class:`FlightControlLaw` of a slice.

    Parameters
    ----------
    dataset : SliceDataset
        With its control design loaded. Pitch gains are the design file's,
        or the LQR solution of its weights when the file has none.
    rigid : control.StateSpace, optional
        The slice's rigid vehicle (:func:`robustlv.control.plant.rigid_vehicle`).
    design : ControlDesign, optional
        A design to use instead of the dataset's.
    """
    rigid = rigid_vehicle(dataset) if rigid is None else rigid
    design = design or dataset.control_design
    if design is None:
        axis_design_of(dataset, "pitch")
    pitch = design.pitch
    if not pitch.gains:
        pitch = design_axis(dataset, "pitch", axis_design=pitch, rigid=demand_model(dataset, rigid=rigid))
    gains = pitch.gains[0]
    unsupported = [s for s in pitch.states if (integrand(s) or s) not in PITCH_TO_YAW]
    if unsupported:
        raise ControlError(f"pitch design of {dataset.name}", f"the states {unsupported}",
                           "pitch states among theta, q, alpha and their integrals")
    loops = (AxisLaw("roll", ("phi", "p"), tuple(float(g) for g in design.fcs.roll_pd)),
             AxisLaw("pitch", tuple(pitch.states), tuple(gains)),
             yaw_law(pitch.states, gains, yaw_mirror_sign(rigid)))
    return FlightControlLaw(loops=loops, estimators=incidence_estimators(rigid, design.fcs),
                            lowpass_bandwidth_rad_s=design.fcs.lowpass_bandwidth_rad_s,
                            lowpass_damping=design.fcs.lowpass_damping)
