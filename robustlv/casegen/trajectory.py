"""Point-mass ascent of a two-stage vehicle to orbit: vertical rise, pitch-over, gravity turn, coast, steering.

The vehicle is a point of mass m over a spherical non-rotating Earth
(:mod:`robustlv.casegen.orbit`: WGS-84 equatorial radius R_e and GM mu), flying
in the vertical plane of the launch azimuth with speed V, flight-path angle gamma
and altitude h:

    dV/dt     = (T cos(alpha) - D) / m - g sin(gamma)
    dgamma/dt = T sin(alpha) / (m V) - (g / V - V / (R_e + h)) cos(gamma)
    dh/dt     = V sin(gamma),      dm/dt = -mdot

with T = n (F_vac(t) - p(h) A_e) and mdot(t) of the stage's engines or solid motor
(:mod:`robustlv.casegen.propulsion`), D = qbar S CA(Mach), qbar = rho V^2 / 2 of the
1976 standard atmosphere and g = mu / (R_e + h)^2. Stage 1 rises vertically
until the kick, turns gamma down at a constant rate for the kick duration, then
flies a zero-alpha gravity turn to burnout. Stage 1 separates at burnout; stage 2
coasts (the coast is not sampled: no slice lies in it, and the drag of a few
psf for a few seconds is neglected) until its ignition
``launch.stage2_ignition_delay_s`` later, flies on at zero alpha while the air
still loads it, and from ``launch.stage2_steering_start_s`` to burnout t_b steers by the
linear-tangent law

    tan(chi) = tan(chi_0) + (tan(chi_f) - tan(chi_0)) (t - t_s) / (t_b - t_s),
    alpha = min((t - t_s) / t_r, 1) (chi - gamma),

chi the thrust direction above the local horizontal, reached over the ramp time
t_r = ``launch.stage2_steering_ramp_s`` from the zero-alpha flight (the optimal steering of a
vacuum stage in a flat-Earth field: Bryson and Ho, *Applied Optimal Control*,
sec. 2.7). Guidance cuts the engine
off when V reaches the perigee speed of the target orbit; the two angles are
tuned (:mod:`robustlv.casegen.tuning`) so that the altitude there is the target's
perigee and gamma is zero. The fairing is jettisoned at its separation time (a
step in mass).
"""

import dataclasses
import math

import numpy as np
from scipy.integrate import solve_ivp

from robustlv.casegen.aero import axial_coefficient, reference_area_ft2
from robustlv.casegen.atmosphere import standard_atmosphere
from robustlv.casegen.mass_properties import dry_mass_slug, mass_state, vehicle_items
from robustlv.casegen.orbit import (
    EARTH_EQUATORIAL_RADIUS_FT,
    gravity_ft_s2,
    perigee_velocity_ft_s,
)
from robustlv.casegen.propulsion import stage_propulsion


@dataclasses.dataclass(frozen=True)
class TrajectoryPoint:
    """The state and derived quantities at one time."""

    time_s: float
    altitude_ft: float
    velocity_ft_s: float
    mach: float
    qbar_psf: float
    gamma_deg: float
    alpha_deg: float
    mass_slug: float
    thrust_lbf: float
    drag_lbf: float
    axial_accel_ft_s2: float
    gravity_ft_s2: float
    density_slug_ft3: float
    speed_of_sound_ft_s: float
    stage: int
    fairing_on: bool


def burn_time_s(description, stage_number):
    """Burn time of a stage at full flow (liquid) or to burnout of its grain (solid)."""
    return stage_propulsion(description.stage(stage_number)).burn_time_s


def ignition_time_s(description, stage_number=2):
    """Ignition time of a stage: 0 for stage 1, stage-1 burnout plus the coast for stage 2."""
    if stage_number == 1:
        return 0.0
    return burn_time_s(description, 1) + description.launch.stage2_ignition_delay_s


def _alpha_rad(description, stage_number, time_s, gamma_rad):
    if stage_number == 1:
        return 0.0
    launch = description.launch
    start = launch.stage2_steering_start_s
    if time_s < start:
        return 0.0
    burnout = ignition_time_s(description) + burn_time_s(description, 2)
    fraction = (time_s - start) / (burnout - start)
    tan_chi0 = math.tan(math.radians(launch.stage2_pitch_initial_deg))
    tan_chif = math.tan(math.radians(launch.stage2_pitch_final_deg))
    ramp = min((time_s - start) / launch.stage2_steering_ramp_s, 1.0)
    return ramp * (math.atan(tan_chi0 + (tan_chif - tan_chi0) * fraction) - gamma_rad)


def _point(description, stage_number, fairing_on, time_s, state):
    velocity, gamma, altitude, mass = state
    air = standard_atmosphere(altitude)
    propulsion = stage_propulsion(description.stage(stage_number))
    thrust = propulsion.count * propulsion.engine_thrust_lbf(time_s - ignition_time_s(description, stage_number),
                                                             air.pressure_psf)
    mach = velocity / air.speed_of_sound_ft_s
    qbar = 0.5 * air.density_slug_ft3 * velocity ** 2
    drag = qbar * reference_area_ft2(description) * axial_coefficient(description.aero, mach)
    return TrajectoryPoint(time_s=time_s, altitude_ft=altitude, velocity_ft_s=velocity, mach=mach, qbar_psf=qbar,
                           gamma_deg=math.degrees(gamma),
                           alpha_deg=math.degrees(_alpha_rad(description, stage_number, time_s, gamma)),
                           mass_slug=mass, thrust_lbf=thrust, drag_lbf=drag, axial_accel_ft_s2=(thrust - drag) / mass,
                           gravity_ft_s2=gravity_ft_s2(altitude), density_slug_ft3=air.density_slug_ft3,
                           speed_of_sound_ft_s=air.speed_of_sound_ft_s, stage=stage_number, fairing_on=fairing_on)


def _rates(description, stage_number, phase):
    launch = description.launch
    propulsion = stage_propulsion(description.stage(stage_number))
    ignition = ignition_time_s(description, stage_number)

    def rates(time_s, state):
        p = _point(description, stage_number, True, time_s, state)
        velocity, gamma, altitude = state[0], state[1], state[2]
        alpha = math.radians(p.alpha_deg)
        g = p.gravity_ft_s2
        dv = (p.thrust_lbf * math.cos(alpha) - p.drag_lbf) / p.mass_slug - g * math.sin(gamma)
        if phase == "vertical":
            dgamma = 0.0
        elif phase == "kick":
            dgamma = -math.radians(launch.kick_angle_deg) / launch.kick_duration_s
        else:
            dgamma = (p.thrust_lbf * math.sin(alpha) / (p.mass_slug * velocity)
                      - (g / velocity - velocity / (EARTH_EQUATORIAL_RADIUS_FT + altitude)) * math.cos(gamma))
        return [dv, dgamma, velocity * math.sin(gamma), -propulsion.mass_flow_slug_s(time_s - ignition)]

    return rates


def _coast_rates(time_s, state):
    velocity, gamma, altitude, _ = state
    g = gravity_ft_s2(altitude)
    gamma_rate = -(g / velocity - velocity / (EARTH_EQUATORIAL_RADIUS_FT + altitude)) * math.cos(gamma)
    return [-g * math.sin(gamma), gamma_rate, velocity * math.sin(gamma), 0.0]


def cutoff_velocity_ft_s(description):
    """Stage-2 engine cutoff: the perigee speed of the target orbit."""
    return perigee_velocity_ft_s(description.orbit.perigee_nmi, description.orbit.apogee_nmi)


def _phases(description):
    launch = description.launch
    t1 = burn_time_s(description, 1)
    ignition = ignition_time_s(description)
    t2 = ignition + burn_time_s(description, 2)
    kick_end = launch.kick_start_s + launch.kick_duration_s
    fairing = description.fairing.separation_s
    steering = launch.stage2_steering_start_s
    if not ignition < steering < fairing:
        raise ValueError(f"the stage-2 steering starts at {steering:g} s: expected between the ignition "
                         f"({ignition:.1f} s) and the fairing jettison ({fairing:g} s)")
    return ((1, "vertical", 0.0, launch.kick_start_s), (1, "kick", launch.kick_start_s, kick_end),
            (1, "turn", kick_end, t1), (2, "coast", t1, ignition), (2, "turn", ignition, steering),
            (2, "steer", steering, fairing), (2, "steer", fairing, t2))


def simulate_ascent(description, step_s=1.0):
    """Fly the ascent of a description and sample it every ``step_s`` seconds plus at every phase end.

    Returns
    -------
    tuple of TrajectoryPoint
        In time order, none in the coast between stage-1 burnout and stage-2 ignition; at the fairing
        jettison two points share the time (before and after the step in mass). The last point is the
        stage-2 engine cutoff: at the target's perigee speed, or at burnout if the speed is not reached.
    """
    state = [0.0, math.pi / 2, description.launch_site.altitude_ft,
             mass_state(vehicle_items(description, 1, 1.0)).mass_slug]
    points = []
    fairing_time = description.fairing.separation_s
    cutoff = cutoff_velocity_ft_s(description)

    def reaches_orbit_speed(time_s, y):
        return y[0] - cutoff

    reaches_orbit_speed.terminal, reaches_orbit_speed.direction = True, 1.0
    for stage_number, phase, start, end in _phases(description):
        if phase == "coast":
            state = [state[0], state[1], state[2], mass_state(vehicle_items(description, 2, 1.0)).mass_slug]
            state = list(solve_ivp(_coast_rates, (start, end), state, method="DOP853", rtol=1e-10,
                                   atol=[1e-8, 1e-11, 1e-6, 1e-8]).y[:, -1])
            continue
        if stage_number == 2 and start >= fairing_time:
            state = [state[0], state[1], state[2], state[3] - description.fairing.mass_slug]
        fairing_on = stage_number == 1 or start < fairing_time
        times = np.concatenate([np.arange(math.ceil(start / step_s) * step_s, end, step_s), [end]])
        times = times[times >= start]
        solution = solve_ivp(_rates(description, stage_number, phase), (start, end), state, t_eval=times,
                             method="DOP853", rtol=1e-10, atol=[1e-8, 1e-11, 1e-6, 1e-8],
                             events=reaches_orbit_speed if stage_number == 2 else None)
        samples = [(float(t), solution.y[:, k]) for k, t in enumerate(solution.t)]
        if solution.status == 1:   # cutoff
            samples.append((float(solution.t_events[0][0]), solution.y_events[0][0]))
        for t, y in samples:
            point = _point(description, stage_number, fairing_on, t, y)
            if points and point.time_s == points[-1].time_s and point.stage == points[-1].stage \
                    and point.fairing_on == points[-1].fairing_on:
                points[-1] = point
            else:
                points.append(point)
        state = list(samples[-1][1])
        if solution.status == 1:
            break
    return tuple(points)


def remaining_fraction(description, point):
    """Fraction of the flying stage's usable propellant left at a trajectory point."""
    stage = description.stage(point.stage)
    empty = dry_mass_slug(description, point.stage, point.fairing_on)
    usable = stage.propellant_mass_slug * (1.0 - stage.residual_fraction)
    return min(max((point.mass_slug - empty) / usable, 0.0), 1.0)


def point_at(points, time_s):
    """The trajectory point at ``time_s`` (linear interpolation between samples of the same phase)."""
    for a, b in zip(points, points[1:]):
        if a.time_s <= time_s <= b.time_s and a.stage == b.stage and a.fairing_on == b.fairing_on:
            w = 0.0 if b.time_s == a.time_s else (time_s - a.time_s) / (b.time_s - a.time_s)
            values = {f.name: (getattr(a, f.name) + w * (getattr(b, f.name) - getattr(a, f.name))
                               if isinstance(getattr(a, f.name), float) else getattr(a, f.name))
                      for f in dataclasses.fields(a)}
            return TrajectoryPoint(**values)
    raise ValueError(f"time {time_s} s is outside the simulated ascent")
