"""One-off tuning of a vehicle description's free knobs to the reference figures.

``python -m robustlv.casegen.tuning cases/classic_lv/vehicle_description.toml``
prints the tuned values; they are pasted into the description by hand (the
generator itself only simulates). Deterministic: fixed starting points,
SciPy's ``least_squares`` (trust-region reflective) and ``brentq``.

Knobs and targets:

- stage-1 kick start and angle, vacuum Isp and nozzle exit area: Q-bar at the
  stage-1 slices (log residuals divided by each figure's tolerance) and the
  time of max-Q (80 s); the vacuum thrust follows from 22,803 lbf per engine at
  T10 and the propellant load from a 170 s burn;
- the stage-2 lofting angle: zero flight-path angle at stage-2 burnout;
- the normal-force scale: time to double 0.5 s at T80.
"""

import dataclasses
import math
import sys

import numpy as np
from scipy.optimize import brentq, least_squares

from robustlv.casegen.aero import derivatives_at, reference_area_ft2
from robustlv.casegen.atmosphere import standard_atmosphere
from robustlv.casegen.description import read_description
from robustlv.casegen.slices import body_geometry, slice_state
from robustlv.casegen.trajectory import mass_flow_slug_s, point_at, simulate_ascent

QBAR_TARGETS = {30.0: (90.0, 0.05), 60.0: (416.0, 0.05), 80.0: (530.0, 0.05), 100.0: (360.0, 0.05),
                120.0: (155.0, 0.05), 140.0: (47.0, 0.10), 166.0: (6.0, 0.20)}
TVC_THRUST_T10_LBF = 22803.0
STAGE1_BURN_S = 170.0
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
    propellant = mass_flow_slug_s(engines) * STAGE1_BURN_S / (1.0 - s1.residual_fraction)
    launch = dataclasses.replace(description.launch, kick_angle_deg=kick_angle_deg, kick_start_s=kick_start_s)
    return dataclasses.replace(description, launch=launch,
                               stage1=dataclasses.replace(s1, engines=engines, propellant_mass_slug=propellant))


def qbar_residuals(description):
    """Tolerance-scaled log Q-bar errors at the stage-1 slices, and the max-Q time error over 5 s."""
    points = [p for p in simulate_ascent(description) if p.stage == 1]
    residuals = [math.log(point_at(points, t).qbar_psf / q) / tol for t, (q, tol) in QBAR_TARGETS.items()]
    peak = max(points, key=lambda p: p.qbar_psf)
    return residuals + [(peak.time_s - MAX_Q_TIME_S) / 5.0]


def tune_stage1(description):
    """Least-squares fit of the stage-1 knobs; the T10 altitude is iterated to a fixed point."""
    x = np.array(STAGE1_START)
    altitude = 400.0
    for _ in range(3):
        fit = least_squares(lambda k: qbar_residuals(with_stage1_knobs(description, *k, altitude)), x,
                            bounds=([0.1, 3.0, 300.0, 0.5], [10.0, 30.0, 460.0, 8.0]), diff_step=1e-3,
                            xtol=1e-10, ftol=1e-10, gtol=1e-10)
        x = fit.x
        tuned = with_stage1_knobs(description, *x, altitude)
        altitude = point_at(simulate_ascent(tuned), 10.0).altitude_ft
    return with_stage1_knobs(description, *x, altitude)


def _burnout_gamma(description, pitch_up_deg):
    launch = dataclasses.replace(description.launch, stage2_pitch_up_deg=pitch_up_deg)
    return simulate_ascent(dataclasses.replace(description, launch=launch))[-1].gamma_deg


def tune_lofting(description):
    """Stage-2 lofting angle giving a zero flight-path angle at stage-2 burnout."""
    angle = brentq(lambda a: _burnout_gamma(description, a), 0.0, 30.0, xtol=1e-4)
    return dataclasses.replace(description, launch=dataclasses.replace(description.launch, stage2_pitch_up_deg=angle))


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
    """All tuned knobs, in order: stage 1, stage-2 lofting, normal-force scale."""
    return tune_normal_force(tune_lofting(tune_stage1(description)))


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    tuned = tune(read_description(argv[0]))
    s1 = tuned.stage1
    print(f"launch.kick_start_s = {tuned.launch.kick_start_s:.4f}")
    print(f"launch.kick_angle_deg = {tuned.launch.kick_angle_deg:.4f}")
    print(f"launch.stage2_pitch_up_deg = {tuned.launch.stage2_pitch_up_deg:.4f}")
    print(f"stage1.engines.isp_vacuum_s = {s1.engines.isp_vacuum_s:.3f}")
    print(f"stage1.engines.exit_area_ft2 = {s1.engines.exit_area_ft2:.4f}")
    print(f"stage1.engines.vacuum_thrust_lbf = {s1.engines.vacuum_thrust_lbf:.1f}")
    print(f"stage1.propellant_mass_slug = {s1.propellant_mass_slug:.1f}")
    print(f"aero.normal_force_scale = {tuned.aero.normal_force_scale:.4f}")
    for name, value in zip(QBAR_TARGETS, qbar_residuals(tuned)):
        print(f"  Q-bar residual at {name:g} s: {value:+.3f} tolerances")
    return 0


if __name__ == "__main__":
    sys.exit(main())
