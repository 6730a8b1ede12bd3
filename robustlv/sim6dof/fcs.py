"""The scheduled flight control system of the 6-DOF flight (reference sections 6.2, 6.5, 6.6).

Per stage, the control law of each design slice is the analysis-phase law of
:func:`robustlv.control.analysis_law.analysis_law` (the LQR pitch gains of the slice's design
file, the yaw law mirrored from it, the roll PD, the alpha and beta estimators with their slosh
notch, the low-pass filter). Every number of those laws is interpolated linearly over the
relative velocity ``V0`` between the slices of the stage (held beyond the first and last).

The demands go through one fixed TVC matrix per stage (``Kmix1``: the weighted pseudo-inverse
of :func:`robustlv.vehicle.mixing.mixing_matrix` at the stage's max-Q slice, ``Kmix2``: its
pitch and yaw columns at the stage-2 slice) scaled by loop gains scheduled from the mass
properties: :func:`robustlv.vehicle.mixing.mixing_loop_gains` at each slice, interpolated over
``V0`` as the reference does (section 6.5).

The law runs as a digital controller at the integration step ``dt``: integrators by the
rectangle rule, the notch and low-pass filters by the bilinear (Tustin) transform of their
scheduled continuous forms.
"""

import dataclasses
import functools

import numpy as np

from robustlv.control.analysis_law import analysis_law
from robustlv.vehicle.mixing import mixing_loop_gains, mixing_matrix

DEMANDS = ("roll", "pitch", "yaw")


@dataclasses.dataclass(frozen=True)
class Schedule:
    """The laws of one stage, the numbers as columns over the slices' relative velocity.

    Attributes
    ----------
    velocity_ft_s : numpy.ndarray
        ``V0`` of the slices, increasing.
    feedback : dict
        Demand (``roll``, ``pitch``, ``yaw``) to the tuple of fed-back signal names.
    gains : dict
        Demand to an array ``n_slices x n_feedback``.
    lowpass_bandwidth_rad_s, lowpass_damping : numpy.ndarray
    estimators : dict
        Incidence (``alpha``, ``beta``) to a dict of columns: ``coefficient`` (N_i), ``bandwidth``,
        ``notch_frequency``, ``zero_damping``, ``pole_damping`` and ``deflections``
        (``n_slices x n_planes``, N_k per actuator plane, zero for the other plane).
    mixing : numpy.ndarray
        ``n_planes x 3`` fixed TVC matrix (columns roll, pitch, yaw), rows in the actuator block's order.
    loop_gains : numpy.ndarray
        ``n_slices x 3``.
    """

    velocity_ft_s: np.ndarray
    feedback: dict
    gains: dict
    lowpass_bandwidth_rad_s: np.ndarray
    lowpass_damping: np.ndarray
    estimators: dict
    mixing: np.ndarray
    loop_gains: np.ndarray

    @functools.cached_property
    def _packed(self):
        """Every scheduled column side by side, and where each quantity sits (one interpolation per sample)."""
        columns, layout = [], {}

        def add(key, c):
            c = c.reshape(len(self.velocity_ft_s), -1)
            start = sum(x.shape[1] for x in columns)
            layout[key] = (start, start + c.shape[1], c.shape[1] == 1 and key[-1] != "gains_vector")
            columns.append(c)

        for d, g in self.gains.items():
            add(("gains", d), g)
        add(("lowpass_bandwidth_rad_s",), self.lowpass_bandwidth_rad_s)
        add(("lowpass_damping",), self.lowpass_damping)
        for i, e in self.estimators.items():
            for k, c in e.items():
                add(("estimators", i, k), c)
        add(("loop_gains",), self.loop_gains)
        return np.hstack(columns), layout

    def at(self, velocity_ft_s):
        """Every column interpolated at ``V0`` (a dict of the same keys, one row each), held beyond the ends."""
        v = self.velocity_ft_s
        table, layout = self._packed
        if len(v) == 1:
            row = table[0]
        else:
            k = int(min(max(np.searchsorted(v, velocity_ft_s) - 1, 0), len(v) - 2))
            w = min(max((velocity_ft_s - v[k]) / (v[k + 1] - v[k]), 0.0), 1.0)
            row = table[k] + w * (table[k + 1] - table[k])
        out = {"gains": {}, "estimators": {i: {} for i in self.estimators}}
        for key, (a, b, scalar) in layout.items():
            value = float(row[a]) if scalar and key[0] != "gains" else row[a:b]
            if key[0] == "gains":
                out["gains"][key[1]] = value
            elif key[0] == "estimators":
                out["estimators"][key[1]][key[2]] = value
            else:
                out[key[0]] = value
        return out


def stage_schedule(slices, fixed_slice, planes, *, pitch_yaw_only):
    """The :class:`Schedule` of a stage's design slices.

    Parameters
    ----------
    slices : sequence of SliceDataset
        The stage's slices with their designs.
    fixed_slice : SliceDataset
        The slice whose mixing matrix is the stage's fixed TVC matrix.
    planes : tuple of str
        Actuator plane names (``dy_1``, ``dz_1``, ...) in the actuator block's order.
    pitch_yaw_only : bool
        Stage 2: the gimbals take the pitch and yaw demands, the RCS the roll (the roll column is zero).
    """
    slices = sorted(slices, key=lambda s: s.flight.velocity_ft_s)
    fixed = mixing_matrix(fixed_slice, rcs=pitch_yaw_only)
    rows = [fixed.commands.index(p) for p in planes]
    matrix = fixed.matrix[rows][:, [fixed.demands.index(d) for d in DEMANDS]]
    if pitch_yaw_only:
        matrix[:, 0] = 0.0
    laws = [analysis_law(s) for s in slices]
    feedback = {loop.demand: loop.feedback for loop in laws[0].loops}
    gains = {d: np.array([law.loop(d).gains for law in laws]) for d in feedback}
    estimators = {}
    for incidence in ("alpha", "beta"):
        found = [next((e for e in law.estimators if e.incidence == incidence), None) for law in laws]
        if any(e is None for e in found):
            continue
        deflections = np.zeros((len(laws), len(planes)))
        for i, e in enumerate(found):
            for name, value in e.deflection_coefficients:
                deflections[i, planes.index(name)] = value
        estimators[incidence] = {
            "coefficient": np.array([e.incidence_coefficient for e in found]),
            "bandwidth": np.array([e.bandwidth_rad_s for e in found]),
            "notch_frequency": np.array([e.notch_frequency_rad_s for e in found]),
            "zero_damping": np.array([e.notch_zero_damping for e in found]),
            "pole_damping": np.array([e.notch_pole_damping for e in found]),
            "deflections": deflections}
    loop = []
    for s in slices:
        g = mixing_loop_gains(fixed, s)
        loop.append([0.0 if pitch_yaw_only and d == "roll" else g[d] for d in DEMANDS])
    return Schedule(np.array([s.flight.velocity_ft_s for s in slices]), feedback, gains,
                    np.array([law.lowpass_bandwidth_rad_s for law in laws]),
                    np.array([law.lowpass_damping for law in laws]), estimators, matrix, np.array(loop))


def tustin(numerator, denominator, dt):
    """Discrete biquad ``(b0, b1, b2, a1, a2)`` (``a0 = 1``) of ``(n2 s^2 + n1 s + n0) / (s^2 + d1 s + d0)``
    by the bilinear transform ``s = (2/dt)(z - 1)/(z + 1)``."""
    n2, n1, n0 = numerator
    d1, d0 = denominator
    k = 2.0 / dt
    a0 = k * k + d1 * k + d0
    return ((n2 * k * k + n1 * k + n0) / a0, 2.0 * (n0 - n2 * k * k) / a0, (n2 * k * k - n1 * k + n0) / a0,
            2.0 * (d0 - k * k) / a0, (k * k - d1 * k + d0) / a0)


def biquad_step(state, coefficients, u):
    """One step of the transposed direct form II; returns ``(y, new_state)``."""
    b0, b1, b2, a1, a2 = coefficients
    y = b0 * u + state[0]
    return y, (b1 * u - a1 * y + state[1], b2 * u - a2 * y)


@dataclasses.dataclass
class FcsState:
    """The controller's memory: integrators, estimates, filter states (mutable, one per flight)."""

    integrals: dict = dataclasses.field(default_factory=dict)
    estimates: dict = dataclasses.field(default_factory=dict)
    notches: dict = dataclasses.field(default_factory=dict)
    lowpass: dict = dataclasses.field(default_factory=dict)


def fcs_step(schedule, memory, dt, velocity_ft_s, signals, deflections, accelerations):
    """One sample of the FCS: gimbal commands (rad, per plane) and the filtered demands.

    Parameters
    ----------
    schedule : Schedule
    memory : FcsState
        Updated in place.
    dt : float
    velocity_ft_s : float
        ``V0``.
    signals : dict
        ``phi``, ``theta``, ``psi`` (attitude errors, rad) and ``p``, ``q``, ``r`` (rad/s).
    deflections : numpy.ndarray
        Measured gimbal angles per plane (rad), for the estimators.
    accelerations : dict
        ``acc_y``, ``acc_z`` (ft/s^2) at the accelerometer.
    """
    now = schedule.at(velocity_ft_s)
    values = dict(signals)
    for incidence, columns in now["estimators"].items():
        e = columns
        accelerometer = accelerations["acc_z" if incidence == "alpha" else "acc_y"]
        estimate = memory.estimates.get(incidence, 0.0)
        residual = accelerometer - e["coefficient"] * estimate - float(e["deflections"] @ deflections)
        if e["notch_frequency"] > 0:
            w = e["notch_frequency"]
            coefficients = tustin((1.0, 2.0 * e["zero_damping"] * w, w * w), (2.0 * e["pole_damping"] * w, w * w),
                                  dt)
            residual, memory.notches[incidence] = biquad_step(memory.notches.get(incidence, (0.0, 0.0)),
                                                              coefficients, residual)
        memory.estimates[incidence] = estimate + dt * e["bandwidth"] / e["coefficient"] * residual
        values[incidence] = memory.estimates[incidence]
    for names in schedule.feedback.values():
        for name in names:
            if name.endswith("_int"):
                values[name] = memory.integrals.get(name, 0.0)
    w, zeta = now["lowpass_bandwidth_rad_s"], now["lowpass_damping"]
    lowpass = tustin((0.0, 0.0, w * w), (2.0 * zeta * w, w * w), dt)
    demands = np.zeros(3)
    for k, demand in enumerate(DEMANDS):
        raw = -sum(g * values.get(n, 0.0) for g, n in zip(now["gains"][demand].tolist(), schedule.feedback[demand]))
        demands[k], memory.lowpass[demand] = biquad_step(memory.lowpass.get(demand, (0.0, 0.0)), lowpass, raw)
    for name in {n for names in schedule.feedback.values() for n in names if n.endswith("_int")}:
        memory.integrals[name] = values[name] + dt * values.get(name[:-4], 0.0)
    commands = schedule.mixing @ (now["loop_gains"] * demands)
    return commands, demands
