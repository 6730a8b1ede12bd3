"""The summary of a flight (``summary.json``): insertion against the target, events, peak loads, speed.

The target's figures are those of the case's orbit at its perigee: altitude ``r_p - a_eq``,
inertial velocity by the vis-viva equation ``v_p = sqrt(mu (2/r_p - 1/a))`` and flight-path
angle 0; the insertion's are the vehicle's at cut-off (the last sample of the flight), its altitude in the
target's convention, ``|r| - a_eq`` above the equatorial radius as the perigee and apogee are (the history's
``altitude_ft`` is the geodetic height, higher than that by the ellipsoid's fall below the equatorial radius at
the insertion's latitude: about 15,800 ft at classic_lv's 28.3 deg).
"""

import math

import numpy as np

from robustlv.sim6dof.orbit import NMI_FT
from robustlv.sim6dof.rigid_body import POSITION

INSERTION_KEYS = ("altitude_ft", "inertial_velocity_ft_s", "flight_path_deg", "perigee_nmi", "apogee_nmi",
                  "inclination_deg")


def target_figures(earth, orbit):
    """The target orbit's figures under ``INSERTION_KEYS`` (module docstring), or None without one."""
    if orbit is None:
        return None
    re = earth.equatorial_radius_ft
    rp = re + orbit.perigee_nmi * NMI_FT
    a = re + 0.5 * (orbit.perigee_nmi + orbit.apogee_nmi) * NMI_FT
    return {"altitude_ft": rp - re, "inertial_velocity_ft_s": math.sqrt(earth.gm_ft3_s2 * (2.0 / rp - 1.0 / a)),
            "flight_path_deg": 0.0, "perigee_nmi": orbit.perigee_nmi, "apogee_nmi": orbit.apogee_nmi,
            "inclination_deg": orbit.inclination_deg}


def flight_summary(vehicle, flight):
    """The ``summary.json`` mapping of a flight."""
    h = flight.history
    altitude = float(np.linalg.norm(flight.state[POSITION])) - vehicle.earth.equatorial_radius_ft
    insertion = {"altitude_ft": altitude, "inertial_velocity_ft_s": h["inertial_velocity_ft_s"][-1],
                 "flight_path_deg": h["inertial_gamma_deg"][-1], "perigee_nmi": h["perigee_nmi"][-1],
                 "apogee_nmi": h["apogee_nmi"][-1], "inclination_deg": h["inclination_deg"][-1]}
    gimbals = [n for n in h.names if n[:3] in ("dy_", "dz_") and n.endswith("_deg")]
    return {"insertion": {k: float(v) for k, v in insertion.items()},
            "target": target_figures(vehicle.earth, vehicle.orbit),
            "events": {k: float(v) for k, v in flight.events.items()},
            "max_qalpha_psf_deg": float(np.max(np.abs(h["qalpha_psf_deg"]))),
            "max_gimbal_deg": float(max(np.max(np.abs(h[n])) for n in gimbals)),
            "realtime_factor": flight.realtime_factor}
