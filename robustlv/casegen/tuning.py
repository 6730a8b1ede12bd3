"""One-off tuning of a vehicle description's free knobs to the reference figures.

``python -m robustlv.casegen.tuning cases/classic_lv/vehicle_description.toml``
prints the tuned values; they are pasted into the description by hand (the
generator itself only simulates). Deterministic: fixed starting points,
SciPy's ``least_squares`` (trust-region reflective).

Knobs and targets:

- stage-1 kick start and angle, vacuum Isp and nozzle exit area: Q-bar at the
  stage-1 slices (log residuals divided by each figure's tolerance), the
  time of max-Q (80 s) and the Q-bar at stage-2 ignition (0.5 psf, a factor of 2);
  the vacuum thrust follows from 22,803 lbf per engine at T10 and the propellant
  load from a 170 s burn (why the exit area is a knob and not chosen for a stage-1
  thrust of about 210,000 lbf: the case README);
- the stage-2 linear-tangent steering angles: at engine cutoff (the target's perigee speed) the altitude
  is the target's perigee and the flight-path angle zero;
- the normal-force scale: time to double 0.5 s at T80.
"""

import dataclasses
import math
import sys

import numpy as np
from scipy.optimize import least_squares

from robustlv.casegen.aero import derivatives_at, reference_area_ft2
from robustlv.casegen.atmosphere import G0_FT_S2, standard_atmosphere
from robustlv.casegen.description import read_description
from robustlv.casegen.orbit import FT_PER_NMI
from robustlv.casegen.slices import body_geometry, slice_state
from robustlv.casegen.trajectory import (
    cutoff_velocity_ft_s,
    point_at,
    simulate_ascent,
)

QBAR_TARGETS = {30.0: (90.0, 0.05), 60.0: (416.0, 0.05), 80.0: (530.0, 0.05), 100.0: (360.0, 0.05),
                120.0: (155.0, 0.05), 140.0: (47.0, 0.10), 166.0: (6.0, 0.20)}
TVC_THRUST_T10_LBF = 22803.0
STAGE1_BURN_S = 170.0
STAGE2_START_QBAR_PSF = (0.5, 2.0)   # the figure and the factor it may be off by
MAX_Q_TIME_S = 80.0
TIME_TO_DOUBLE_T80_S = 0.5
# starting point of the stage-1 fit: kick angle (deg), kick start (s), vacuum Isp (s), exit area (ft^2)
STAGE1_START = (1.5, 18.0, 400.0, 3.0)


def with_stage1_knobs(description, kick_angle_deg, kick_start_s, isp_vacuum_s, exit_area_ft2, t10_altitude_ft):
    """The description with the stage-1 knobs set and the vacuum thrust and propellant they imply."""
    s1 = description.stage1
    vacuum = TVC_THRUST_T10_LBF + standard_atmosphere(t10_altitude_ft).pressure_psf * exit_area_ft2
    engines = dataclasses.replace(s1.engines, isp_vacuum_s=isp_vacuum_s, exit_area_ft2=exit_area_ft2,
                                  vacuum_thrust_lbf=vacuum)
    flow = engines.count * vacuum / (isp_vacuum_s * G0_FT_S2)
    propellant = flow * STAGE1_BURN_S / (1.0 - s1.residual_fraction)
    launch = dataclasses.replace(description.launch, kick_angle_deg=kick_angle_deg, kick_start_s=kick_start_s)
    return dataclasses.replace(description, launch=launch,
                               stage1=dataclasses.replace(s1, engines=engines, propellant_mass_slug=propellant))


def qbar_residuals(description):
    """Tolerance-scaled errors: log Q-bar at the stage-1 slices, the max-Q time over 5 s and log Q-bar at
    stage-2 ignition."""
    ascent = simulate_ascent(description)
    points = [p for p in ascent if p.stage == 1]
    residuals = [math.log(point_at(points, t).qbar_psf / q) / tol for t, (q, tol) in QBAR_TARGETS.items()]
    peak = max(points, key=lambda p: p.qbar_psf)
    ignition = next(p for p in ascent if p.stage == 2)
    return residuals + [(peak.time_s - MAX_Q_TIME_S) / 5.0,
                        math.log(ignition.qbar_psf / STAGE2_START_QBAR_PSF[0]) / math.log(STAGE2_START_QBAR_PSF[1])]


def tune_stage1(description):
    """Least-squares fit of the stage-1 knobs; the T10 altitude is iterated to a fixed point."""
    x = np.array(STAGE1_START)
    altitude = 400.0
    for _ in range(3):
        fit = least_squares(lambda k: qbar_residuals(with_stage1_knobs(description, *k, altitude)), x,
                            bounds=([0.1, 3.0, 300.0, 0.05], [10.0, 30.0, 460.0, 8.0]), diff_step=1e-3,
                            xtol=1e-10, ftol=1e-10, gtol=1e-10)
        x = fit.x
        tuned = with_stage1_knobs(description, *x, altitude)
        altitude = point_at(simulate_ascent(tuned), 10.0).altitude_ft
    return with_stage1_knobs(description, *x, altitude)


STEERING_START = (20.0, -10.0)   # initial and final thrust angles above the horizon (deg)


def insertion_residuals(description):
    """Errors at the end of the ascent: altitude (per 1,000 ft), flight-path angle (deg), speed short of the
    cutoff speed (per 100 ft/s, zero when guidance cut the engine off)."""
    end = simulate_ascent(description)[-1]
    target_ft = description.orbit.perigee_nmi * FT_PER_NMI
    return [(end.altitude_ft - target_ft) / 1000.0, end.gamma_deg,
            (end.velocity_ft_s - cutoff_velocity_ft_s(description)) / 100.0]


def with_steering(description, initial_deg, final_deg):
    """The description with the stage-2 steering angles set."""
    return dataclasses.replace(description, launch=dataclasses.replace(
        description.launch, stage2_pitch_initial_deg=initial_deg, stage2_pitch_final_deg=final_deg))


def tune_steering(description):
    """Stage-2 steering angles that insert into the target orbit (least squares on insertion_residuals)."""
    fit = least_squares(lambda k: insertion_residuals(with_steering(description, *k)), np.array(STEERING_START),
                        bounds=([-60.0, -80.0], [80.0, 60.0]), diff_step=1e-4, xtol=1e-10, ftol=1e-10, gtol=1e-10)
    return with_steering(description, *fit.x)


def tune_normal_force(description):
    """Normal-force scale giving T2 = ln 2 / sqrt(qbar S L Cm_alpha / I_yy) = 0.5 s at T80."""
    spec = next(s for s in description.slices if s.name == "T80")
    point, mass, _, _ = slice_state(description, simulate_ascent(description), spec)
    unit = dataclasses.replace(description.aero, normal_force_scale=1.0)
    _, cm_alpha = derivatives_at(unit, body_geometry(description, 1), point.mach, mass.cg_x_ft)
    m_alpha = point.qbar_psf * reference_area_ft2(description) * description.diameter_ft * cm_alpha \
        / mass.iyy_slug_ft2
    scale = (math.log(2.0) / TIME_TO_DOUBLE_T80_S) ** 2 / m_alpha
    return dataclasses.replace(description, aero=dataclasses.replace(description.aero, normal_force_scale=scale))


def tune(description):
    """All tuned knobs, in order: stage 1, stage-2 steering, normal-force scale."""
    return tune_normal_force(tune_steering(tune_stage1(description)))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    tuned = tune(read_description(argv[0]))
    s1 = tuned.stage1
    print(f"launch.kick_start_s = {tuned.launch.kick_start_s:.4f}")
    print(f"launch.kick_angle_deg = {tuned.launch.kick_angle_deg:.4f}")
    print(f"launch.stage2_pitch_initial_deg = {tuned.launch.stage2_pitch_initial_deg:.4f}")
    print(f"launch.stage2_pitch_final_deg = {tuned.launch.stage2_pitch_final_deg:.4f}")
    print(f"stage1.engines.isp_vacuum_s = {s1.engines.isp_vacuum_s:.3f}")
    print(f"stage1.engines.exit_area_ft2 = {s1.engines.exit_area_ft2:.4f}")
    print(f"stage1.engines.vacuum_thrust_lbf = {s1.engines.vacuum_thrust_lbf:.1f}")
    print(f"stage1.propellant_mass_slug = {s1.propellant_mass_slug:.1f}")
    print(f"aero.normal_force_scale = {tuned.aero.normal_force_scale:.4f}")
    names = [f"Q-bar at {t:g} s" for t in QBAR_TARGETS] + ["max-Q time", "stage-2 ignition Q-bar"]
    for name, value in zip(names, qbar_residuals(tuned)):
        print(f"  {name} residual: {value:+.3f} tolerances")
    return 0


if __name__ == "__main__":
    sys.exit(main())
