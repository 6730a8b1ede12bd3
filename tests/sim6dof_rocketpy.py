"""The unguided single-stage ascent that robustlv's 6-DOF and RocketPy both fly (test and benchmark helper).

The vehicle is classic_lv's stage 1 (stage 2 on top as dead mass) with a 500 slug propellant load (a 27 s
burn), constant thrust (the nozzle exit area set to zero, as RocketPy's thrust curve does not depend on the
ambient pressure), axial drag only (the normal-force and moment tables scaled to zero: no lift, no
weathercock), launched vertically from the case's pad. RocketPy gets the same dry and propellant masses, the
same constant thrust and burn time, the same CA(Mach) over the same reference area, the same 1976 atmosphere
(casegen's, as a custom atmosphere) and the same launch site; each simulator keeps its own gravity
(RocketPy: Somigliana with height; robustlv: J2 with the centrifugal term) and Earth-rotation (Coriolis) model.
"""

import dataclasses
import math
import time

import numpy as np

from robustlv.casegen.atmosphere import standard_atmosphere
from robustlv.sim6dof import flight_vehicle, nominal_parameters
from robustlv.sim6dof.flight import fly_unguided
from robustlv.sim6dof.parameters import AeroScales

M_PER_FT, KG_PER_SLUG, N_PER_LBF, PA_PER_PSF = 0.3048, 14.5939029, 4.44822162, 47.880259
PROPELLANT_SLUG = 500.0


def ascent_vehicle(case):
    """The comparison vehicle (module docstring)."""
    p = nominal_parameters(case)
    stage1 = dataclasses.replace(p.stage1, exit_area_ft2=0.0, propellant_mass_slug=PROPELLANT_SLUG)
    return flight_vehicle(case, dataclasses.replace(p, stage1=stage1, aero=AeroScales(cn_scale=0.0, cm_scale=0.0)))


def robustlv_ascent(case):
    """``(apogee_ft, apogee_time_s, realtime_factor)`` of robustlv's 6-DOF (height above the ellipsoid)."""
    flight = fly_unguided(ascent_vehicle(case))
    return float(flight.history["altitude_ft"][-1]), flight.events["apogee"], flight.realtime_factor


def rocketpy_ascent(case):
    """``(apogee_ft, apogee_time_s, realtime_factor)`` of RocketPy flying the same ascent."""
    from rocketpy import Environment, Flight, GenericMotor, Rocket

    vehicle = ascent_vehicle(case)
    stage = vehicle.stages[0]
    schedule = stage.mass[True]
    engines = stage.engines
    dry, full = schedule.dry_mass_slug, schedule.full_mass_slug
    burn = (full - dry) / engines.mass_flow_slug_s
    thrust_n = engines.count * engines.vacuum_thrust_lbf * N_PER_LBF
    site = case.launch_site
    env = Environment(latitude=site.latitude_deg, longitude=site.longitude_deg,
                      elevation=site.altitude_ft * M_PER_FT, max_expected_height=200000.0)
    heights = np.linspace(0.0, 200000.0, 2001)
    air = [standard_atmosphere(h / M_PER_FT) for h in heights]
    env.set_atmospheric_model(type="custom_atmosphere",
                              pressure=list(zip(heights, [a.pressure_psf * PA_PER_PSF for a in air])),
                              temperature=list(zip(heights, [a.temperature_r / 1.8 for a in air])),
                              wind_u=0.0, wind_v=0.0)
    radius = math.sqrt(stage.aero.ref_area_ft2 / math.pi) * M_PER_FT
    mach = stage.aero.mach
    ca = [float(stage.aero.table[i, len(stage.aero.alpha_rad) // 2, len(stage.aero.beta_rad) // 2, 0])
          for i in range(len(mach))]
    drag = list(zip(mach, ca))
    motor = GenericMotor(thrust_source=thrust_n, burn_time=burn, chamber_radius=radius / 2, chamber_height=10.0,
                         chamber_position=0.0, propellant_initial_mass=(full - dry) * KG_PER_SLUG,
                         nozzle_radius=radius / 4, dry_mass=0.0)
    inertia = schedule.iyy_slug_ft2[0] * KG_PER_SLUG * M_PER_FT ** 2
    rocket = Rocket(radius=radius, mass=dry * KG_PER_SLUG,
                    inertia=(inertia, inertia, schedule.ixx_slug_ft2[0] * KG_PER_SLUG * M_PER_FT ** 2),
                    power_off_drag=drag, power_on_drag=drag, center_of_mass_without_motor=0.0,
                    coordinate_system_orientation="tail_to_nose")
    rocket.add_motor(motor, position=0.0)
    start = time.perf_counter()
    flight = Flight(rocket=rocket, environment=env, rail_length=5.0, inclination=90.0, heading=0.0,
                    terminate_on_apogee=True)
    wall = time.perf_counter() - start
    return float(flight.apogee) / M_PER_FT, float(flight.apogee_time), float(flight.apogee_time) / wall
