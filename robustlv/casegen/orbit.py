"""Two-body orbit of a burnout state, and the Earth the ascent flies over.

The point-mass ascent (:mod:`robustlv.casegen.trajectory`) flies over a
spherical, non-rotating Earth of the WGS-84 equatorial radius R_e with the
WGS-84 gravitational parameter mu, so its altitudes are the altitudes above R_e
in which :class:`robustlv.data.orbit.OrbitTarget` states the target, and its
velocity is the inertial velocity. From a state at radius r = R_e + h with speed
V and flight-path angle gamma (above the local horizontal), the Keplerian orbit
is (Vallado, *Fundamentals of Astrodynamics and Applications*, 4th ed., sec. 2.2)

    specific energy  E = V^2 / 2 - mu / r,      semi-major axis  a = -mu / (2 E),
    angular momentum h_m = r V cos(gamma),      eccentricity     e = sqrt(1 - h_m^2 / (mu a)),
    perigee radius   r_p = a (1 - e),           apogee radius    r_a = a (1 + e),

and the speed at perigee of an orbit given by its perigee and apogee radii is
V_p = sqrt(2 mu r_a / (r_p (r_p + r_a))) (vis-viva). A trajectory flown in the
plane through the launch site along the launch azimuth Az has the inclination
cos(i) = cos(latitude) sin(Az) (Vallado sec. 6.4; no plane change).
"""

import dataclasses
import math

FT_PER_M = 1.0 / 0.3048
FT_PER_NMI = 1852.0 * FT_PER_M
EARTH_EQUATORIAL_RADIUS_FT = 6378137.0 * FT_PER_M  # WGS-84 semi-major axis
EARTH_MU_FT3_S2 = 3.986004418e14 * FT_PER_M ** 3    # WGS-84 GM


@dataclasses.dataclass(frozen=True)
class OrbitState:
    """A point of an orbit and the orbit it lies on (altitudes above the equatorial radius)."""

    altitude_ft: float
    inertial_velocity_ft_s: float
    flight_path_deg: float
    perigee_nmi: float
    apogee_nmi: float
    inclination_deg: float

    def as_dict(self):
        """The fields by name (the ``insertion`` object of ``robustlv summary --json``)."""
        return dataclasses.asdict(self)


def gravity_ft_s2(altitude_ft):
    """Inverse-square gravity mu / (R_e + h)^2 (ft/s^2)."""
    return EARTH_MU_FT3_S2 / (EARTH_EQUATORIAL_RADIUS_FT + altitude_ft) ** 2


def inclination_deg(latitude_deg, azimuth_deg):
    """Inclination of the plane through the site along the azimuth: cos(i) = cos(lat) sin(Az)."""
    value = math.cos(math.radians(latitude_deg)) * math.sin(math.radians(azimuth_deg))
    return math.degrees(math.acos(max(-1.0, min(1.0, value))))


def perigee_velocity_ft_s(perigee_nmi, apogee_nmi):
    """Speed at perigee of the orbit with these perigee and apogee altitudes (vis-viva)."""
    rp = EARTH_EQUATORIAL_RADIUS_FT + perigee_nmi * FT_PER_NMI
    ra = EARTH_EQUATORIAL_RADIUS_FT + apogee_nmi * FT_PER_NMI
    return math.sqrt(2.0 * EARTH_MU_FT3_S2 * ra / (rp * (rp + ra)))


def orbit_of_state(altitude_ft, velocity_ft_s, gamma_deg, inclination):
    """The :class:`OrbitState` of a burnout state (module docstring)."""
    r = EARTH_EQUATORIAL_RADIUS_FT + altitude_ft
    energy = 0.5 * velocity_ft_s ** 2 - EARTH_MU_FT3_S2 / r
    if energy >= 0.0:
        raise ValueError(f"the state at {altitude_ft:.0f} ft, {velocity_ft_s:.0f} ft/s is not on a closed orbit")
    a = -EARTH_MU_FT3_S2 / (2.0 * energy)
    h = r * velocity_ft_s * math.cos(math.radians(gamma_deg))
    e = math.sqrt(max(0.0, 1.0 - h * h / (EARTH_MU_FT3_S2 * a)))
    return OrbitState(altitude_ft=float(altitude_ft), inertial_velocity_ft_s=float(velocity_ft_s),
                      flight_path_deg=float(gamma_deg),
                      perigee_nmi=float((a * (1.0 - e) - EARTH_EQUATORIAL_RADIUS_FT) / FT_PER_NMI),
                      apogee_nmi=float((a * (1.0 + e) - EARTH_EQUATORIAL_RADIUS_FT) / FT_PER_NMI),
                      inclination_deg=float(inclination))


def target_state(orbit):
    """The :class:`OrbitState` at the perigee of an :class:`~robustlv.data.orbit.OrbitTarget`."""
    return OrbitState(altitude_ft=orbit.perigee_nmi * FT_PER_NMI,
                      inertial_velocity_ft_s=perigee_velocity_ft_s(orbit.perigee_nmi, orbit.apogee_nmi),
                      flight_path_deg=0.0, perigee_nmi=orbit.perigee_nmi, apogee_nmi=orbit.apogee_nmi,
                      inclination_deg=orbit.inclination_deg)


def case_insertion(case):
    """(insertion, target) :class:`OrbitState` of a loaded case, or None if it has no ``[orbit]``.

    The insertion is the last point of the last stage's trajectory table (the engine cutoff of the generated
    ascent); its inclination is the plane's through the launch site (module docstring).
    """
    if case.orbit is None or case.launch_site is None:
        return None
    last = case.stage(max(case.stages)).trajectory
    inclination = inclination_deg(case.launch_site.latitude_deg, case.launch_site.azimuth_deg)
    insertion = orbit_of_state(last.altitude_ft[-1], last.velocity_ft_s[-1], last.gamma_deg[-1], inclination)
    return insertion, target_state(case.orbit)
