"""Stage-level tables of a case: trajectory, mass properties, slosh and aerodynamics.

The mass and slosh tables run over vehicle mass from the full to the empty
stage (stage 2 in two pieces: with the fairing, then without it, so the
jettison is a step and the mass column stays strictly decreasing). Slosh
damping in the table follows the slice values, linear in flight time between
slices and held beyond the first and last.
"""

import math

import numpy as np

from robustlv.casegen.aero import coefficients, reference_area_ft2
from robustlv.casegen.mass_properties import mass_state, vehicle_items
from robustlv.casegen.slices import body_geometry
from robustlv.casegen.slosh import stage_slosh_modes
from robustlv.casegen.trajectory import remaining_fraction

TABLE_POINTS = 21
_TRAJECTORY_COLUMNS = ("time_s", "altitude_ft", "velocity_ft_s", "mach", "qbar_psf", "gamma_deg", "alpha_deg",
                       "mass_slug", "thrust_lbf", "drag_lbf", "axial_accel_ft_s2", "gravity_ft_s2",
                       "density_slug_ft3", "speed_of_sound_ft_s")


def trajectory_table(description, points, stage_number):
    """The stage's trajectory columns; at a mass step only the point after the step is kept."""
    stage_points = [p for p in points if p.stage == stage_number]
    kept = [p for i, p in enumerate(stage_points)
            if i + 1 == len(stage_points) or stage_points[i + 1].time_s > p.time_s]
    table = {name: [float(getattr(p, name)) for p in kept] for name in _TRAJECTORY_COLUMNS}
    rcs = description.stage(stage_number).rcs
    if rcs is not None:
        table["disturbance_torque_ft_lbf"] = list(rcs.disturbance_torque_ft_lbf)
    return table


def _segments_in_flight(description, points, stage_number):
    """(fill, fairing_on, vehicle mass) of the table rows: the fills flown, with the fairing until its jettison."""
    fills = list(np.linspace(1.0, 0.0, TABLE_POINTS))
    if stage_number == 1:
        rows = [(f, True) for f in fills]
    else:
        jettison = [p for p in points if p.stage == 2 and not p.fairing_on][0]
        f_j = remaining_fraction(description, jettison)
        rows = ([(f, True) for f in fills if f > f_j] + [(f_j, True), (f_j, False)]
                + [(f, False) for f in fills if f < f_j])
    return [(f, on, mass_state(vehicle_items(description, stage_number, f, on)).mass_slug) for f, on in rows]


def _damping_at_mass(description, points, stage_number, tank, mass_slug):
    stage_points = [p for p in points if p.stage == stage_number]
    masses = np.array([p.mass_slug for p in stage_points])[::-1]
    times = np.array([p.time_s for p in stage_points])[::-1]
    time_s = float(np.interp(mass_slug, masses, times))
    specs = [s for s in description.slices if stage_points[0].time_s <= s.time_s <= stage_points[-1].time_s]
    return float(np.interp(time_s, [s.time_s for s in specs], [s.damping[tank] for s in specs]))


def mass_table(description, points, stage_number):
    """Mass, CG and inertias versus vehicle mass as the stage drains."""
    rows = [mass_state(vehicle_items(description, stage_number, fill, fairing_on))
            for fill, fairing_on, _ in _segments_in_flight(description, points, stage_number)]
    return {"mass_slug": [r.mass_slug for r in rows], "cg_x_ft": [r.cg_x_ft for r in rows],
            "ixx_slug_ft2": [r.ixx_slug_ft2 for r in rows], "iyy_slug_ft2": [r.iyy_slug_ft2 for r in rows],
            "izz_slug_ft2": [r.izz_slug_ft2 for r in rows]}


def slosh_table(description, points, stage_number):
    """Pendulum parameters of each tank versus vehicle mass."""
    segments = _segments_in_flight(description, points, stage_number)
    modes = [stage_slosh_modes(description, stage_number, fill) for fill, _, _ in segments]
    masses = [m for _, _, m in segments]
    tanks = []
    for k, tank in enumerate(description.stage(stage_number).tanks):
        column = [m[k] for m in modes]
        tanks.append({"name": tank.name, "mass_slug": [c.mass_slug for c in column],
                      "position_x_ft": [c.position_x_ft for c in column],
                      "frequency_1g_rad_s": [c.frequency_1g_rad_s for c in column],
                      "damping": [_damping_at_mass(description, points, stage_number, tank.name, m) for m in masses],
                      "pendulum_length_ft": [c.pendulum_length_ft for c in column],
                      "hinge_x_ft": [c.hinge_x_ft for c in column]})
    return {"vehicle_mass_slug": masses, "tanks": tanks}


def aero_table(description, stage_number):
    """CA, Cz, Cm on the description's Mach x alpha grid, moments about the nose tip."""
    shape = description.aero
    body = body_geometry(description, stage_number)
    grids = {"ca": [], "cz": [], "cm": []}
    for mach in shape.mach:
        rows = [coefficients(shape, body, mach, math.radians(a), 0.0) for a in shape.alpha_deg]
        for name, k in (("ca", 0), ("cz", 1), ("cm", 2)):
            grids[name].append([r[k] for r in rows])
    return {"ref_area_ft2": reference_area_ft2(description), "ref_length_ft": description.diameter_ft,
            "mrc_ft": [0.0, 0.0, 0.0], "mach": list(shape.mach), "alpha_deg": list(shape.alpha_deg), **grids,
            "cmq_per_rad": [shape.cmq_per_rad] * len(shape.mach)}
