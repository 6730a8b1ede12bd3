"""The 6-DOF flight from the pad to orbit insertion: forces, moments, slosh and actuators in one
right-hand side, integrated by fixed-step RK4, with the digital FCS, the RCS and the flight events
between steps (reference section 6.1, Figure 6.1).

Right-hand side, per phase (stage 1; the coast; stage 2), with the state
``(r, v, q, w, m)`` (:mod:`robustlv.sim6dof.rigid_body`), the slosh masses' ``(y, z, y', z')``
per tank and the actuators' ``(x, delta, delta')`` per gimbal plane:

1. Air data (:mod:`~robustlv.sim6dof.air_data`) from the velocity relative to the shear wind
   and the held gust, the 1976 atmosphere of ``robustlv.casegen.atmosphere.standard_atmosphere``
   at the geodetic height.
2. Engines (:mod:`~robustlv.sim6dof.propulsion`) at the actuators' gimbal angles, aerodynamics
   (:mod:`~robustlv.sim6dof.aerodynamics`), RCS jets.
3. Slosh: each tank's spherical pendulum (:func:`robustlv.sim.pendulum.pendulum_dynamics`) hangs
   from its pivot (the hinge station of the mass schedule) and feels the specific force at the
   pivot, ``a + w' x d + w x (w x d)``, plus the body frame's accelerations at the mass ``r``,
   ``w' x r + w x (w x r) + 2 w x r'`` (:func:`robustlv.sim.pendulum.mass_specific_force`), with the
   rigid body's acceleration ``a`` and ``w'`` including
   the slosh loads themselves (the coupling that raises the coupled slosh frequencies above the
   tanks' own): ``kernel.SLOSH_PASSES`` passes from the quasi-static estimate ``F / m``;
   its force ``m_s (-(A + r''))`` acts at the mass. The rigid body's translational mass is the
   vehicle's minus the slosh masses (the linear model's convention). Below an axial specific force of
   ``SLOSH_MIN_ACCEL_FT_S2`` (coasting: the liquid floats, which a pendulum cannot represent) the
   masses are held where they are, moving with the tank (force ``-m_s A``).
4. Actuators: :class:`robustlv.sim.gimbal.GimbalActuators` driven by the held commands and the
   held load torques ``T = -I_e e . w' + m_e l_e e . (d x f_g)`` (the linear model's tail-wags-dog
   torque: ``e`` the gimbal axis, ``d`` the thrust axis, ``f_g`` the specific force at the gimbal).

Between steps (sample period = step; the attitude command every ``GUIDANCE_PERIOD_S``, the stage-2 closed-loop
guidance's major cycle every ``upfg.CYCLE_S`` from its engagement until ``upfg.TERMINAL_S`` before its cut-off):
guidance and FCS from the IMU
(attitude and rates of the state, accelerometer of the last step), the RCS phase plane, the friction logic, then events:
fairing jettison at its time, stage-1 cut-off and separation when its usable propellant is out,
stage-2 ignition after the coast, and cut-off when the osculating orbit's semi-major axis reaches
the target's (or the propellant is out). At separation and jettison the state keeps ``r, v, q, w``
of the vehicle's CG, shifted to the new CG.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Sequence

import numpy as np

from robustlv.casegen.atmosphere import standard_atmosphere
from robustlv.sim.history import TimeHistory
from robustlv.sim.pendulum import mass_specific_force, pendulum_dynamics
from robustlv.sim6dof import kernel, quaternion, upfg
from robustlv.sim6dof.aerodynamics import aero_loads
from robustlv.sim6dof.air_data import AirData, air_data
from robustlv.sim6dof.earth import (
    ecef_to_eci,
    ecef_to_geodetic,
    geodetic_to_ecef,
    local_frame,
)
from robustlv.sim6dof.fcs import FcsState, fcs_step
from robustlv.sim6dof.guidance import attitude_command, inclination_error
from robustlv.sim6dof.orbit import NMI_FT, orbit_elements
from robustlv.sim6dof.propulsion import engine_loads, gimbal_angles, jet_loads
from robustlv.sim6dof.rigid_body import (
    ATTITUDE,
    MASS,
    POSITION,
    RATE,
    SIZE,
    VELOCITY,
    body_derivative,
)
from robustlv.sim6dof.vectors import cross
from robustlv.sim6dof.vehicle import FlightVehicle
from robustlv.sim6dof.winds import gust_samples, wind_east_north

EVENTS = ("lift_off", "fairing_jettison", "separation", "ignition", "cut_off")
PLANES_PER_VECTOR = 9
RECORD_PERIOD_S = 0.1
GUIDANCE_PERIOD_S = 0.1
SLOSH_MIN_ACCEL_FT_S2 = 1.0
_ATMOSPHERE = kernel.atmosphere_table()


@dataclasses.dataclass
class Phase:
    """What flies now: the stage, whether its engines burn, the fairing, the RCS block in use."""

    stage: object
    burning: bool
    fairing_on: bool
    rcs: object

    @property
    def mass(self):
        return self.stage.mass[self.fairing_on] if self.stage.number == 2 else self.stage.mass[True]

    @property
    def n_tanks(self):
        return len(self.mass.tanks)

    @property
    def n_planes(self):
        return len(self.stage.actuators.gimbals)


@dataclasses.dataclass
class Held:
    """Inputs held over one step: gimbal commands, load torques, RCS forces, the gust, slosh damping."""

    commands: np.ndarray
    torques: np.ndarray
    jets: np.ndarray
    gust_ft_s: float
    damping: np.ndarray
    mode: object


@dataclasses.dataclass(frozen=True)
class Flight:
    """A flown trajectory: the histories, the event times, the run's wall-clock time and the final state."""

    history: TimeHistory
    events: dict
    wall_s: float
    state: np.ndarray
    snapshots: dict = dataclasses.field(default_factory=dict)

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall-clock second."""
        return float(self.history.time_s[-1] - self.history.time_s[0]) / max(self.wall_s, 1e-9)


def rates(vehicle, phase, held, t, x, record=False):
    """The state derivative; with ``record`` also the signals of the step (a dict)."""
    earth = vehicle.earth
    stage = phase.stage
    n_t = phase.n_tanks
    r, v, q, w, m = x[POSITION], x[VELOCITY], x[ATTITUDE], x[RATE], x[MASS]
    slosh = x[SIZE:SIZE + 4 * n_t]
    act = x[SIZE + 4 * n_t:]
    c = quaternion.to_matrix(q)
    lat, lon, height = ecef_to_geodetic(earth, r)
    air = standard_atmosphere(max(height, -4000.0))
    frame = local_frame(lat, lon)
    east_wind, north_wind = wind_east_north(vehicle.parameters.wind, height)
    wind = east_wind * frame[0] + north_wind * frame[1]
    v_body = c.T @ (v - wind) - held.gust_ft_s * stage.gust_direction
    ad = air_data(v_body, air.density_slug_ft3, air.speed_of_sound_ft_s)
    cg_x, ixx, iyy, diyy, dixx = phase.mass.at(m)
    cg = np.array([cg_x, 0.0, 0.0])
    thrust = stage.engines.thrust_lbf(air.pressure_psf) if phase.burning else 0.0
    mass_rate = -stage.engines.mass_flow_slug_s if phase.burning else 0.0
    deflections = act[1::3]
    dy, dz = gimbal_angles(stage.engines, deflections)
    force, moment, axes = engine_loads(stage.engines, thrust, dy, dz, cg)
    if ad.qbar_psf > 1e-6:
        w_air = w - c.T @ earth.omega
        f_aero, m_aero = aero_loads(stage.aero, ad.mach, ad.alpha_rad, ad.beta_rad, ad.qbar_psf, ad.airspeed_ft_s,
                                    w_air, cg)
        force, moment = force + f_aero, moment + m_aero
    if held.jets.any():
        f_jet, m_jet = jet_loads(stage.jet_positions_ft, stage.jet_directions, held.jets, cg)
        force, moment = force + f_jet, moment + m_jet
    inertia = np.diag([ixx, iyy, iyy])
    inertia_rate = np.diag([dixx, diyy, diyy]) * mass_rate
    gyroscopic = cross(w, inertia @ w) + inertia_rate @ w
    wdot0 = (moment - gyroscopic) / np.array([ixx, iyy, iyy])
    specific = force / m
    out = np.empty_like(x)
    masses, _, lengths, hinges = phase.mass.slosh_at(m)
    rigid_mass = m - masses.sum()
    acc_body, wdot_est = specific, wdot0
    for _ in range(kernel.SLOSH_PASSES):
        slosh_force, slosh_moment = np.zeros(3), np.zeros(3)
        for k in range(n_t):
            d = np.array([hinges[k] - cg_x, 0.0, 0.0])
            a_pivot = acc_body + cross(wdot_est, d) + cross(w, cross(w, d))
            length = lengths[k]
            friction = 2.0 * held.damping[k] * math.sqrt(max(a_pivot[0], 0.0) / length)
            lateral = slosh[4 * k:4 * k + 4]
            if a_pivot[0] < SLOSH_MIN_ACCEL_FT_S2:
                y, z = lateral[0], lateral[1]
                position = np.array([-math.sqrt(max(length * length - y * y - z * z, 0.0)), y, z])
                acceleration, reaction = np.zeros(3), -a_pivot
                lateral = np.array([y, z, 0.0, 0.0])
            else:
                position, acceleration, reaction = pendulum_dynamics(
                    length, friction, lateral, mass_specific_force(a_pivot, w, wdot_est, length, lateral))
            f = masses[k] * reaction
            slosh_force += f
            slosh_moment += cross(d + position, f)
            out[SIZE + 4 * k:SIZE + 4 * k + 4] = (lateral[2], lateral[3], acceleration[1], acceleration[2])
        acc_body = (force + slosh_force) / rigid_mass
        wdot_est = (moment + slosh_moment - gyroscopic) / np.array([ixx, iyy, iyy])
    rigid = x[:SIZE].copy()
    rigid[MASS] = m - masses.sum()
    out[:SIZE] = body_derivative(earth, rigid, force + slosh_force, moment + slosh_moment, inertia, inertia_rate,
                                 mass_rate)
    u = np.concatenate([held.commands, held.torques])
    out[SIZE + 4 * n_t:] = stage.actuators.derivative(t, act, u, held.mode)
    if not record:
        return out
    wdot = out[RATE]
    total_specific = (force + slosh_force) / m
    acc = total_specific + cross(wdot, stage.accelerometer_ft - cg) \
        + cross(w, cross(w, stage.accelerometer_ft - cg))
    signals = {"lat": lat, "lon": lon, "height": height, "frame": frame, "air": ad, "thrust": thrust,
               "specific": total_specific, "wdot": wdot, "acc_y": acc[1], "acc_z": acc[2], "axes": axes,
               "cg": cg, "deflections": deflections, "mass_rate": mass_rate, "slosh": slosh, "act": act,
               "act_rates": out[SIZE + 4 * n_t:], "c": c}
    return out, signals


def load_torques(phase, signals):
    """Load torque per gimbal plane (module docstring, item 4)."""
    stage = phase.stage
    cg = signals["cg"]
    wdot, specific = signals["wdot"], signals["specific"]
    torques = np.empty(phase.n_planes)
    for k in range(phase.n_planes):
        engine = stage.plane_engine[k]
        arm = stage.engines.positions_ft[engine] - cg
        f_gimbal = specific + cross(wdot, arm)
        e = np.zeros(3)
        e[stage.plane_axis[k]] = 1.0
        torques[k] = (-stage.nozzle_inertia_slug_ft2[k] * wdot[stage.plane_axis[k]]
                      + stage.nozzle_mass_slug[k] * stage.nozzle_arm_ft[k]
                      * float(e @ cross(signals["axes"][engine], f_gimbal)))
    return torques


def _rk4(vehicle, phase, held, t, x, dt, k1):
    k2 = rates(vehicle, phase, held, t + 0.5 * dt, x + 0.5 * dt * k1)
    k3 = rates(vehicle, phase, held, t + 0.5 * dt, x + 0.5 * dt * k2)
    k4 = rates(vehicle, phase, held, t + dt, x + dt * k3)
    out = x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    out[ATTITUDE] /= np.linalg.norm(out[ATTITUDE])
    return out


def initial_state(vehicle, phase):
    """On the pad: at rest on the rotating Earth, vertical, body ``+z`` toward the pad heading."""
    from robustlv.sim6dof.guidance import PAD_HEADING_DEG, command_frame

    site, earth = vehicle.site, vehicle.earth
    lat, lon = math.radians(site.latitude_deg), math.radians(site.longitude_deg)
    mass = phase.mass.full_mass_slug
    cg_height = phase.mass.at(mass)[0] - float(phase.stage.engines.positions_ft[:, 0].min())
    r = geodetic_to_ecef(earth, lat, lon, site.altitude_ft + cg_height)
    c = command_frame(local_frame(lat, lon), math.radians(PAD_HEADING_DEG), math.pi / 2)
    x = np.zeros(SIZE + 4 * phase.n_tanks + 3 * phase.n_planes)
    x[POSITION] = r
    x[ATTITUDE] = quaternion.from_matrix(c)
    x[RATE] = c.T @ earth.omega
    x[MASS] = mass
    return x


def _restage(x, phase_old, phase_new, mass):
    """The state of ``phase_new`` from ``x`` of ``phase_old``: CG shifted, slosh and actuators carried or reset."""
    c = quaternion.to_matrix(x[ATTITUDE])
    cg_old = phase_old.mass.at(x[MASS])[0]
    cg_new = phase_new.mass.at(mass)[0]
    out = np.zeros(SIZE + 4 * phase_new.n_tanks + 3 * phase_new.n_planes)
    out[:SIZE] = x[:SIZE]
    out[POSITION] = x[POSITION] + c @ np.array([cg_new - cg_old, 0.0, 0.0])
    out[MASS] = mass
    if phase_new.stage is phase_old.stage:
        out[SIZE:] = x[SIZE:]
    return out


def _damping(stage, t):
    return np.array([np.interp(t, stage.damping_time_s, row) for row in stage.damping])


def _target_axis_ft(vehicle):
    if vehicle.orbit is None:
        return math.inf
    re = vehicle.earth.equatorial_radius_ft
    return re + 0.5 * (vehicle.orbit.perigee_nmi + vehicle.orbit.apogee_nmi) * NMI_FT


def kernel_inputs(vehicle, phase):
    """The static inputs of :func:`robustlv.sim6dof.kernel.derivative` for a phase (a dict of packed tuples)."""
    stage, earth, mass = phase.stage, vehicle.earth, phase.mass
    wind = vehicle.parameters.wind
    engines = stage.engines
    aero = stage.aero
    block = stage.actuators
    return {
        "earth": (earth.equatorial_radius_ft, earth.flattening, earth.gm_ft3_s2, earth.rotation_rad_s, earth.j2),
        "atmosphere": _ATMOSPHERE,
        "wind": (wind.peak_speed_ft_s, wind.peak_altitude_ft, wind.shear_band_ft,
                 math.radians(wind.toward_azimuth_deg)),
        "mass": (mass.mass_slug, mass.cg_x_ft, mass.ixx_slug_ft2, mass.iyy_slug_ft2,
                 np.ascontiguousarray(mass.slosh_mass_slug), np.ascontiguousarray(mass.pendulum_length_ft),
                 np.ascontiguousarray(mass.hinge_x_ft)),
        "engines": (engines.positions_ft, engines.pitch_plane, engines.yaw_plane,
                    engines.vacuum_thrust_lbf * (1.0 if phase.burning else 0.0), engines.exit_area_ft2,
                    engines.mass_flow_slug_s, phase.burning),
        "aero": (aero.mach, aero.alpha_rad, aero.beta_rad, aero.table, aero.cmq_per_rad, aero.ref_area_ft2,
                 aero.ref_length_ft, aero.mrc_ft),
        "actuators": (block.loop_gain_per_s, block.moment_arm_ft, block.stiffness_ft_lbf_rad, block.inertia_slug_ft2,
                      block.damping_ft_lbf_s_rad, block.max_deflection_rad, block.rate_limit_rad_s,
                      block.dynamic_friction_ft_lbf),
    }


def _kernel_args(static, phase, held):
    stuck, direction, noise = held.mode
    return (static["earth"], static["atmosphere"], static["wind"], held.gust_ft_s * phase.stage.gust_direction,
            static["mass"], static["engines"], static["aero"],
            (phase.stage.jet_positions_ft, phase.stage.jet_directions, _jets(phase, held)),
            static["actuators"] + (np.asarray(stuck, bool), np.asarray(direction, float), np.asarray(noise, float),
                                   held.commands, held.torques),
            held.damping, phase.stage.accelerometer_ft, SLOSH_MIN_ACCEL_FT_S2)


def _jets(phase, held):
    n = len(phase.stage.jet_positions_ft)
    return held.jets if len(held.jets) == n else np.zeros(n)


def kernel_rates(vehicle, phase, held, t, x, static=None):
    """The compiled derivative and its AUX signals (:mod:`robustlv.sim6dof.kernel`) at ``(t, x)``."""
    static = static or kernel_inputs(vehicle, phase)
    return kernel.derivative(t, x.copy(), *_kernel_args(static, phase, held))


def _signals(vehicle, phase, held, x, aux):
    """The recorded and fed-back signals of a step from the kernel's AUX (as ``rates(record=True)`` gives them)."""
    aux = dict(zip(kernel.AUX, aux))
    n_t = phase.n_tanks
    act = x[SIZE + 4 * n_t:]
    lat, lon = aux["latitude"], aux["longitude"]
    dy, dz = gimbal_angles(phase.stage.engines, act[1::3])
    cy = np.cos(dy)
    return {"lat": lat, "lon": lon, "height": aux["height"], "frame": local_frame(lat, lon),
            "air": AirData(aux["airspeed"], aux["alpha"], aux["beta"], aux["qbar"], aux["mach"]),
            "thrust": aux["thrust"], "specific": np.array([aux["f_x"], aux["f_y"], aux["f_z"]]),
            "wdot": np.array([aux["wdot_x"], aux["wdot_y"], aux["wdot_z"]]), "acc_y": aux["acc_y"],
            "acc_z": aux["acc_z"], "axes": np.column_stack([cy * np.cos(dz), cy * np.sin(dz), -np.sin(dy)]),
            "cg": np.array([phase.mass.at(x[MASS])[0], 0.0, 0.0]), "slosh": x[SIZE:SIZE + 4 * n_t], "act": act,
            "act_rates": phase.stage.actuators.derivative(0.0, act, np.concatenate([held.commands, held.torques]),
                                                          held.mode),
            "c": quaternion.to_matrix(x[ATTITUDE])}


def fly(vehicle: FlightVehicle, *, until_s: float | None = None, seed: int = 0, max_time_s: float = 900.0,
        record_period_s: float = RECORD_PERIOD_S, snapshot_times_s: Sequence[float] = ()) -> Flight:
    """Fly ``vehicle`` from lift-off to insertion (or ``until_s``).

    Parameters
    ----------
    vehicle : robustlv.sim6dof.vehicle.FlightVehicle
    until_s : float, optional
        Stop at this flight time.
    seed : int
        Seed of the gusts.
    max_time_s : float
        Stop here if no cut-off came.
    record_period_s : float
        Record the signals every this many seconds (a multiple of the step), at every event and at the end.
    snapshot_times_s : sequence of float
        Keep ``(state, phase, held inputs)`` at the first step at or after each of these times, in
        ``Flight.snapshots`` (for :mod:`robustlv.sim6dof.linearisation`).

    Returns
    -------
    Flight
    """
    start = time.perf_counter()
    p = vehicle.parameters
    snapshots, pending = {}, sorted(snapshot_times_s)
    dt = p.step_s
    stage1, stage2 = vehicle.stages
    end = min(until_s if until_s is not None else max_time_s, max_time_s)
    gusts = gust_samples(p.wind, end, dt, seed)
    phase = Phase(stage1, True, True, None)
    static = kernel_inputs(vehicle, phase)
    x = initial_state(vehicle, phase)
    held = Held(np.zeros(phase.n_planes), np.zeros(phase.n_planes), np.zeros(0), 0.0, _damping(stage1, 0.0),
                stage1.actuators.initial_mode())
    memory = FcsState()
    events = {"lift_off": 0.0}
    rows, names = [], None
    target_a = _target_axis_ft(vehicle)
    ignition_time = None
    rcs_mode = None
    accelerations = {"acc_y": 0.0, "acc_z": 0.0}
    peg = None
    record_every = max(1, round(record_period_s / dt))
    guidance_every = max(1, round(GUIDANCE_PERIOD_S / dt))
    sampled = {s.number: s.actuators.sample_s is not None for s in vehicle.stages}
    k = 0
    while True:
        t = k * dt
        events_before = len(events)
        if phase.fairing_on and t >= vehicle.fairing_time_s and phase.stage.number == 2:
            new = Phase(stage2, phase.burning, False, phase.rcs)
            x = _restage(x, phase, new, x[MASS] - vehicle.fairing_mass_slug)
            phase = new
            events["fairing_jettison"] = t
        if phase.stage.number == 1 and x[MASS] <= phase.mass.dry_mass_slug:
            events["separation"] = t
            fairing = t < vehicle.fairing_time_s
            new = Phase(stage2, False, fairing, stage2.hold_rcs)
            x = _restage(x, phase, new, stage2.mass[fairing].full_mass_slug)
            phase = new
            held = Held(np.zeros(phase.n_planes), np.zeros(phase.n_planes), np.zeros(len(stage2.jet_positions_ft)),
                        0.0, _damping(stage2, t), stage2.actuators.initial_mode())
            memory = FcsState()
            rcs_mode = stage2.hold_rcs.initial_mode() if stage2.hold_rcs else None
            ignition_time = t + p.coast_s
        if phase.stage.number == 2 and not phase.burning and ignition_time is not None and t >= ignition_time - 1e-9:
            phase = Phase(stage2, True, phase.fairing_on, stage2.roll_rcs)
            rcs_mode = stage2.roll_rcs.initial_mode() if stage2.roll_rcs else None
            events["ignition"] = t
            ignition_time = None
        elements = None
        if phase.stage.number == 2 and phase.burning:
            r_eci, v_eci = ecef_to_eci(vehicle.earth, t, x[POSITION], x[VELOCITY])
            elements = orbit_elements(vehicle.earth, r_eci, v_eci)
            if x[MASS] <= phase.mass.dry_mass_slug or elements.semi_major_axis_ft >= target_a:
                events["cut_off"] = t
                phase = Phase(stage2, False, phase.fairing_on, None)
        if len(events) > events_before:
            static = kernel_inputs(vehicle, phase)
        stage = phase.stage
        table_time = t if stage.number == 1 else stage.trajectory_start_s + (t - events.get("ignition", t))
        if elements is not None and phase.burning:
            peg = _peg_update(vehicle, peg, t, r_eci, v_eci, x[MASS])
        if k % guidance_every == 0 or len(events) > events_before:
            thrust = peg.direction(t) if peg is not None else None
            q_cmd = attitude_command(vehicle.guidance, vehicle.earth, stage.number, table_time, t, x[POSITION],
                                     x[VELOCITY], thrust)
        errors = quaternion.error_angles(q_cmd, x[ATTITUDE])
        w = x[RATE]
        if phase.burning:
            deflections = x[SIZE + 4 * phase.n_tanks + 1::3]
            airspeed = float(np.linalg.norm(x[VELOCITY]))
            commands, demands = fcs_step(stage.schedule, memory, dt, airspeed,
                                         {"phi": errors[0], "theta": errors[1], "psi": errors[2], "p": w[0],
                                          "q": w[1], "r": w[2]}, deflections, accelerations)
        else:
            commands, demands = np.zeros(phase.n_planes), np.zeros(3)
        held.commands = commands
        held.damping = _damping(stage, t)
        held.gust_ft_s = float(gusts[min(k, len(gusts) - 1)]) if stage.number == 1 else 0.0
        if phase.rcs is not None:
            u = []
            for axis in phase.rcs.axes:
                i = ("roll", "pitch", "yaw").index(axis)
                u += [errors[i], 0.0, w[i]]
            _, rcs_mode = phase.rcs.update(k, t, np.zeros(0), np.array(u), rcs_mode)
            held.jets = rcs_mode[1]
        elif len(held.jets):
            held.jets = np.zeros_like(held.jets)
        if sampled[stage.number]:
            act = x[SIZE + 4 * phase.n_tanks:]
            act, held.mode = stage.actuators.update(k, t, act, np.concatenate([held.commands, held.torques]),
                                                    held.mode)
            x[SIZE + 4 * phase.n_tanks:] = act
        last = "cut_off" in events or t >= end - 1e-9
        while pending and t >= pending[0] - 1e-9:
            snapshots[pending.pop(0)] = (x.copy(), dataclasses.replace(phase), dataclasses.replace(held), t)
        x_new, aux = kernel.rk4_step(t, x, dt, *_kernel_args(static, phase, held))
        accelerations = {"acc_y": aux[0], "acc_z": aux[1]}
        signals = None
        if k % record_every == 0 or len(events) > events_before or last:
            signals = _signals(vehicle, phase, held, x, aux)
            if elements is None:
                r_eci, v_eci = ecef_to_eci(vehicle.earth, t, x[POSITION], x[VELOCITY])
                elements = orbit_elements(vehicle.earth, r_eci, v_eci)
            row = _row(vehicle, phase, t, x, signals, elements, errors, demands, held, table_time, q_cmd)
            names = names or tuple(row)
            rows.append([row[n] for n in names])
        if last:
            break
        held.torques = _load_torques(phase, x, aux)
        x = x_new
        k += 1
    history = TimeHistory(np.array([r[0] for r in rows]), names[1:], np.array(rows).T[1:].copy())
    return Flight(history, events, time.perf_counter() - start, x.copy(), snapshots)


def _peg_update(vehicle, peg, t, r_eci, v_eci, mass):
    """The stage-2 closed-loop guidance's solution at ``t`` while stage 2 burns: engaged at ``peg_start_s``,
    cycled every ``upfg.CYCLE_S`` until ``upfg.TERMINAL_S`` before its cut-off, then held (module docstring)."""
    g = vehicle.guidance
    mu = vehicle.earth.gm_ft3_s2
    if g.peg_target is None or t < g.peg_start_s - 1e-9:
        return peg
    if peg is None:
        return upfg.engage(mu, g.peg_target, g.peg_stage, t, r_eci, v_eci, mass)
    since = t - peg.time_s
    if since >= upfg.CYCLE_S - 1e-9 and peg.tgo_s - since > upfg.TERMINAL_S:
        return upfg.cycle(mu, g.peg_target, g.peg_stage, peg, t, r_eci, v_eci, mass)
    return peg


def _load_torques(phase, x, aux):
    """:func:`load_torques` from the kernel's AUX (compiled)."""
    stage = phase.stage
    return kernel.load_torques(x, aux, phase.n_tanks, stage.engines.positions_ft, stage.engines.pitch_plane,
                               stage.engines.yaw_plane, stage.plane_engine, stage.plane_axis,
                               phase.mass.at(x[MASS])[0], stage.nozzle_mass_slug, stage.nozzle_arm_ft,
                               stage.nozzle_inertia_slug_ft2)


def _row(vehicle, phase, t, x, signals, elements, errors, demands, held, table_time, q_cmd):
    """The recorded signals of one step (units in the names)."""
    stage = phase.stage
    frame = signals["frame"]
    v = x[VELOCITY]
    speed = float(np.linalg.norm(v))
    up = frame[2]
    gamma = math.degrees(math.asin(float(v @ up) / speed)) if speed > 1e-6 else 90.0
    body_x = signals["c"][:, 0]
    theta = math.degrees(math.asin(max(-1.0, min(1.0, float(body_x @ up)))))
    command_x = quaternion.to_matrix(q_cmd)[:, 0]
    ref = vehicle.guidance
    trajectory_stage = stage.number
    gamma_ref = math.degrees(ref.pitch_rad(trajectory_stage, table_time))
    air = signals["air"]
    r_eci, v_eci = ecef_to_eci(vehicle.earth, t, x[POSITION], v)
    row = {"time_s": t, "stage": float(stage.number), "altitude_ft": signals["height"],
           "latitude_deg": math.degrees(signals["lat"]), "longitude_deg": math.degrees(signals["lon"]),
           "velocity_ft_s": speed, "inertial_velocity_ft_s": float(np.linalg.norm(v_eci)),
           "gamma_deg": gamma, "inertial_gamma_deg": elements.flight_path_deg, "theta_deg": theta,
           "theta_ref_deg": gamma_ref,
           "theta_cmd_deg": math.degrees(math.asin(max(-1.0, min(1.0, float(command_x @ up))))),
           "inclination_deg": elements.inclination_deg,
           "inclination_error_deg": (math.degrees(inclination_error(ref, r_eci, v_eci))
                                     if ref.plane_normal is not None else 0.0),
           "perigee_nmi": elements.perigee_nmi, "apogee_nmi": elements.apogee_nmi,
           "alpha_deg": math.degrees(air.alpha_rad), "beta_deg": math.degrees(air.beta_rad),
           "qbar_psf": air.qbar_psf, "mach": air.mach, "qalpha_psf_deg": air.qalpha_psf_deg,
           "qbeta_psf_deg": air.qbeta_psf_deg, "mass_slug": x[MASS], "thrust_lbf": signals["thrust"] *
           stage.engines.count,
           "p_deg_s": math.degrees(x[RATE][0]), "q_deg_s": math.degrees(x[RATE][1]),
           "r_deg_s": math.degrees(x[RATE][2]),
           "phi_error_deg": math.degrees(errors[0]), "theta_error_deg": math.degrees(errors[1]),
           "psi_error_deg": math.degrees(errors[2]), "roll_demand": demands[0], "pitch_demand": demands[1],
           "yaw_demand": demands[2], "acc_y_ft_s2": signals["acc_y"], "acc_z_ft_s2": signals["acc_z"]}
    act = signals["act"]
    gimbal = np.zeros((2, PLANES_PER_VECTOR))
    shaft = np.zeros((2, PLANES_PER_VECTOR))

    def engine_slot(e):
        return e if stage.number == 1 else PLANES_PER_VECTOR - 1

    for kp, name in enumerate(stage.actuators.gimbals):
        axis = 0 if name[1] == "y" else 1
        slot = engine_slot(int(name.split("_")[1]) - 1)
        gimbal[axis, slot] = math.degrees(act[3 * kp + 1])
        shaft[axis, slot] = act[3 * kp] * 12.0
    for axis, letter in enumerate("yz"):
        for slot in range(PLANES_PER_VECTOR):
            row[f"d{letter}_{slot + 1}_deg"] = gimbal[axis, slot]
            row[f"xp{letter}_{slot + 1}_in"] = shaft[axis, slot]
    block = stage.actuators
    spring = block.stiffness_ft_lbf_rad * (act[0::3] / block.moment_arm_ft - act[1::3]) / block.moment_arm_ft
    row["actuator_power_hp"] = float(np.abs(spring * signals["act_rates"][0::3]).sum()) / 550.0
    slosh = signals["slosh"]
    for kt, tank in enumerate(phase.mass.tanks):
        row[f"slosh_{tank}_y_ft"] = slosh[4 * kt]
        row[f"slosh_{tank}_z_ft"] = slosh[4 * kt + 1]
    for j in range(4):
        row[f"rcs_{j + 1}_lbf"] = float(held.jets[j]) if j < len(held.jets) else 0.0
    return row


def fly_unguided(vehicle, *, max_time_s=3000.0, record_period_s=RECORD_PERIOD_S):
    """Stage 1 alone from the pad, uncontrolled (gimbals held at zero, no FCS, no RCS): it burns its propellant
    and coasts until its vertical velocity turns negative (the apogee). For comparisons with other simulators.

    Returns
    -------
    Flight
        Events ``lift_off``, ``cut_off`` (burnout) and ``apogee``.
    """
    start = time.perf_counter()
    dt = vehicle.parameters.step_s
    stage = vehicle.stages[0]
    phase = Phase(stage, True, True, None)
    x = initial_state(vehicle, phase)
    held = Held(np.zeros(phase.n_planes), np.zeros(phase.n_planes), np.zeros(0), 0.0, _damping(stage, 0.0),
                stage.actuators.initial_mode())
    events, rows, names = {"lift_off": 0.0}, [], None
    record_every = max(1, round(record_period_s / dt))
    static = kernel_inputs(vehicle, phase)
    k = 0
    while True:
        t = k * dt
        if phase.burning and x[MASS] <= phase.mass.dry_mass_slug:
            phase = Phase(stage, False, True, None)
            static = kernel_inputs(vehicle, phase)
            events["cut_off"] = t
        x_new, aux = kernel.rk4_step(t, x, dt, *_kernel_args(static, phase, held))
        lat, lon = aux[8], aux[9]
        up = (math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat))
        climbing = x[3] * up[0] + x[4] * up[1] + x[5] * up[2]
        last = (not phase.burning and climbing < 0.0) or t >= max_time_s
        if last:
            events["apogee"] = t
        if k % record_every == 0 or last:
            signals = _signals(vehicle, phase, held, x, aux)
            r_eci, v_eci = ecef_to_eci(vehicle.earth, t, x[POSITION], x[VELOCITY])
            row = _row(vehicle, phase, t, x, signals, orbit_elements(vehicle.earth, r_eci, v_eci), np.zeros(3),
                       np.zeros(3), held, t, x[ATTITUDE])
            names = names or tuple(row)
            rows.append([row[n] for n in names])
        if last:
            break
        x = x_new
        k += 1
    history = TimeHistory(np.array([r[0] for r in rows]), names[1:], np.array(rows).T[1:].copy())
    return Flight(history, events, time.perf_counter() - start, x.copy())
