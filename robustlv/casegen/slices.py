"""Time-slice datasets and stage base files of a case, as TOML-ready dicts.

A slice takes its flight condition from the simulated ascent at the slice
time, its mass properties and slosh masses from the fill level the ascent
has reached, its engine thrusts from F = F_vac - p_atm A_e, and its
aerodynamic derivatives from :mod:`robustlv.casegen.aero` about the slice CG
(so ``aero.mrc_ft`` is the CG and ``cm_alpha_per_rad`` is the derivative the
time to double T2 = ln 2 / sqrt(qbar S L Cm_alpha / I_yy) uses). A solid
stage's slices carry no slosh and the motor's thrust at the slice time.
"""

import math

from robustlv.casegen.aero import BodyGeometry, axial_coefficient, derivatives_at, reference_area_ft2
from robustlv.casegen.atmosphere import standard_atmosphere
from robustlv.casegen.mass_properties import mass_state, vehicle_items
from robustlv.casegen.propulsion import stage_propulsion
from robustlv.casegen.slosh import stage_slosh_modes
from robustlv.casegen.trajectory import ignition_time_s, point_at, remaining_fraction


def stage_length_ft(description, stage_number):
    """Vehicle length from the nose tip to the base of the flying stage."""
    return -description.stage(stage_number).aft_x_ft


def body_geometry(description, stage_number):
    """Shape the aerodynamic model sees for the flying stage."""
    return BodyGeometry(length_ft=stage_length_ft(description, stage_number), diameter_ft=description.diameter_ft,
                        nose_length_ft=description.aero.nose_length_ft)


def gimbal_friction_ft_lbf(stage, coefficient):
    """Coulomb friction torque of a gimbal bearing carrying the engine's largest vacuum thrust: T_f = mu F r."""
    return coefficient * stage_propulsion(stage).max_vacuum_thrust_lbf * stage.actuator.bearing_radius_ft


def engine_positions(description, stage_number):
    """(name, (x, y, z), gimbals) of each engine: peripheral TVC engines on a circle, fixed ones on the axis.

    Peripheral engine k (1-based) sits at angle 45 deg (k - 1) from -z (top) toward +y, seen from aft.
    Coordinates are rounded to 1e-9 ft, so an engine on an axis has exactly 0 across it rather than the
    1e-16 ft a sine of pi leaves (noise a machine's libm may write differently).
    """
    cluster = description.stage(stage_number).engines
    out = []
    for k in range(cluster.count):
        if k < cluster.tvc_count and cluster.ring_radius_ft > 0:
            angle = 2.0 * math.pi * k / cluster.tvc_count
            y = round(cluster.ring_radius_ft * math.sin(angle), 9) + 0.0
            z = round(-cluster.ring_radius_ft * math.cos(angle), 9) + 0.0
        else:
            y, z = 0.0, 0.0
        out.append((f"E{k + 1}", (cluster.gimbal_x_ft, y, z), k < cluster.tvc_count))
    return out


def rcs_jets(description, stage_number):
    """The four bidirectional roll thrusters of a stage on their ring (reference document section 3.1).

    The ``+`` nozzles of the left and right thrusters push along -z, those of
    the top and bottom thrusters along -y.
    """
    rcs = description.stage(stage_number).rcs
    r = rcs.radius_ft
    layout = (("RCS_top", (0.0, -r), (0.0, -1.0, 0.0)), ("RCS_right", (r, 0.0), (0.0, 0.0, -1.0)),
              ("RCS_bottom", (0.0, r), (0.0, -1.0, 0.0)), ("RCS_left", (-r, 0.0), (0.0, 0.0, -1.0)))
    return [{"name": name, "position_ft": [rcs.x_ft, y, z], "force_direction": list(direction),
             "thrust_lbf": rcs.thrust_lbf, "bidirectional": True} for name, (y, z), direction in layout]


def stage_base(description, stage_number):
    """The stage base file every slice of the stage includes: geometry, engines, sensors, gust, actuator."""
    stage = description.stage(stage_number)
    cluster, act = stage.engines, stage.actuator
    propulsion = stage_propulsion(stage)
    engines = []
    for name, position, tvc in engine_positions(description, stage_number):
        engine = {"name": name, "position_ft": list(position), "thrust_lbf": propulsion.vacuum_thrust_lbf(0.0)}
        if tvc:
            engine.update(gimbal_pitch=True, gimbal_yaw=True, max_deflection_deg=cluster.max_deflection_deg,
                          nozzle_mass_slug=cluster.gimballed_mass_slug,
                          nozzle_inertia_slug_ft2=cluster.gimballed_inertia_slug_ft2,
                          nozzle_cg_to_gimbal_ft=cluster.gimballed_cg_aft_ft)
        engines.append(engine)
    base = {"stage": stage_number,
            "geometry": {"length_ft": stage_length_ft(description, stage_number),
                         "diameter_ft": description.diameter_ft},
            "aero": {"ref_area_ft2": reference_area_ft2(description), "ref_length_ft": description.diameter_ft,
                     "cmq_per_rad": description.aero.cmq_per_rad, "cnr_per_rad": description.aero.cmq_per_rad},
            "sensors": {"imu_ft": [description.sensors.imu_x_ft, 0.0, 0.0],
                        "accelerometer_ft": [description.sensors.accelerometer_x_ft, 0.0, 0.0]},
            "gust": {"azimuth_deg": description.gust.azimuth_deg, "elevation_deg": description.gust.elevation_deg},
            "actuator": {"loop_gain_per_s": act.loop_gain_per_s,
                         "piston_stiffness_ft_lbf_rad": act.piston_stiffness_ft_lbf_rad,
                         "mount_stiffness_ft_lbf_rad": act.mount_stiffness_ft_lbf_rad,
                         "nozzle_stiffness_ft_lbf_rad": act.nozzle_stiffness_ft_lbf_rad,
                         "moment_arm_ft": act.moment_arm_ft, "rate_limit_deg_s": act.rate_limit_deg_s,
                         "rocking_damping": act.rocking_damping,
                         "static_friction_ft_lbf": gimbal_friction_ft_lbf(stage, act.bearing_friction_static),
                         "dynamic_friction_ft_lbf": gimbal_friction_ft_lbf(stage, act.bearing_friction_dynamic)},
            "engines": engines}
    if stage.rcs is not None:
        base["rcs_jets"] = rcs_jets(description, stage_number)
    return base


def slice_state(description, points, spec):
    """Trajectory point, mass state and slosh modes of one slice."""
    stage_points = [p for p in points if p.time_s <= spec.time_s + 1e-9]
    stage_number = stage_points[-1].stage
    point = point_at([p for p in points if p.stage == stage_number], spec.time_s)
    fill = remaining_fraction(description, point)
    mass = mass_state(vehicle_items(description, stage_number, fill, point.fairing_on))
    return point, mass, stage_slosh_modes(description, stage_number, fill), fill


def slice_dataset(description, points, spec, flex=None):
    """The slice dataset of ``spec`` (a :class:`SliceSpec`) as a TOML-ready dict.

    ``flex`` is ``(modes_file, n_modes)`` of its selected flex set, or None.
    """
    point, mass, slosh, _ = slice_state(description, points, spec)
    stage_number = point.stage
    stage = description.stage(stage_number)
    propulsion = stage_propulsion(stage)
    burning_s = spec.time_s - ignition_time_s(description, stage_number)
    air = standard_atmosphere(point.altitude_ft)
    body = body_geometry(description, stage_number)
    cz_alpha, cm_alpha = derivatives_at(description.aero, body, point.mach, mass.cg_x_ft)
    cg = [mass.cg_x_ft, 0.0, 0.0]
    data = {
        "include": f"../stage{stage_number}/base.toml",
        "name": spec.name,
        "title": f"t = {spec.time_s:g} s, stage {stage_number}, Q-bar {point.qbar_psf:.1f} psf, Mach {point.mach:.2f}",
        "uncertainty": f"../uncertainty/{spec.name}.toml",
        "design": f"../design/{spec.name}.toml",
        "flight": {"time_s": spec.time_s, "mach": point.mach, "velocity_ft_s": point.velocity_ft_s,
                   "qbar_psf": point.qbar_psf, "altitude_ft": point.altitude_ft, "alpha_deg": point.alpha_deg,
                   "beta_deg": 0.0, "theta_deg": point.gamma_deg + point.alpha_deg,
                   "axial_accel_ft_s2": point.axial_accel_ft_s2, "gravity_ft_s2": point.gravity_ft_s2},
        "mass": {"mass_slug": mass.mass_slug, "cg_ft": cg, "ixx_slug_ft2": mass.ixx_slug_ft2,
                 "iyy_slug_ft2": mass.iyy_slug_ft2, "izz_slug_ft2": mass.izz_slug_ft2},
        "aero": {"mrc_ft": cg, "ca": axial_coefficient(description.aero, point.mach),
                 "cz_alpha_per_rad": cz_alpha, "cm_alpha_per_rad": cm_alpha,
                 "cy_beta_per_rad": cz_alpha, "cn_beta_per_rad": -cm_alpha},
        "engines": [{"name": name, "thrust_lbf": propulsion.engine_thrust_lbf(burning_s, air.pressure_psf)}
                    for name, _, _ in engine_positions(description, stage_number)],
        "slosh": [{"name": s.name, "mass_slug": s.mass_slug, "frequency_1g_rad_s": s.frequency_1g_rad_s,
                   "damping": spec.damping[s.name], "position_ft": [s.position_x_ft, 0.0, 0.0],
                   "tank_radius_ft": s.tank_radius_ft} for s in slosh],
    }
    if flex is not None:
        data["flex"] = {"modes_file": flex[0], "n_modes": flex[1]}
    return data

