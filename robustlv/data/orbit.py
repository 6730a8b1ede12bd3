"""The launch site and the target orbit of a case (``[launch_site]`` and ``[orbit]`` in ``case.toml``).

Both tables are optional: a case that stops at a frozen-slice analysis needs neither. The ascent
generator (``robustlv.casegen.trajectory``), the case summary and the 6-DOF simulation read them
from here, so the trajectory flown and the orbit reported are the same one.

The target is a Keplerian orbit given by its perigee and apogee altitudes above the equatorial radius
of WGS-84 and its inclination; a circular orbit has ``perigee_nmi == apogee_nmi``.
"""

import dataclasses

from robustlv.data.schema import spec


@dataclasses.dataclass(frozen=True, kw_only=True)
class LaunchSite:
    """Geodetic position of the pad and the launch azimuth."""

    latitude_deg: float = spec("deg", "geodetic latitude of the pad", low=-90.0, high=90.0)
    longitude_deg: float = spec("deg", "longitude of the pad, east positive", low=-180.0, high=360.0)
    altitude_ft: float = spec("ft", "pad altitude above the WGS-84 ellipsoid", default=0.0, low=-1000.0,
                              high=20000.0)
    azimuth_deg: float = spec("deg", "launch azimuth, clockwise from north", low=0.0, high=360.0)


@dataclasses.dataclass(frozen=True, kw_only=True)
class OrbitTarget:
    """The orbit stage 2 inserts into."""

    perigee_nmi: float = spec("nmi", "perigee altitude above the equatorial radius", low=0.0, low_open=True)
    apogee_nmi: float = spec("nmi", "apogee altitude above the equatorial radius", low=0.0, low_open=True)
    inclination_deg: float = spec("deg", "inclination of the orbit plane", low=0.0, high=180.0)

