"""The parameters of a 6-DOF flight that a dispersion file may vary (dotted paths as in the uncertainty sets).

Every field carries its unit and valid range (:func:`robustlv.data.schema.spec`), so a dispersion
that takes a field outside it is refused before anything runs
(:mod:`robustlv.sim6dof.dispersions`). Paths: ``stage1.vacuum_thrust_lbf``, ``aero.ca_scale``,
``wind.peak_speed_ft_s``...
"""

import dataclasses

from robustlv.data.schema import spec


@dataclasses.dataclass(frozen=True, kw_only=True)
class StagePerformance:
    """One stage's engines and propellant (every engine of the stage alike)."""

    vacuum_thrust_lbf: float = spec("lbf", "vacuum thrust of one engine", low=0, low_open=True)
    isp_vacuum_s: float = spec("s", "vacuum specific impulse", low=0, low_open=True)
    exit_area_ft2: float = spec("ft^2", "nozzle exit area (thrust = F_vac - p A_e)", low=0)
    propellant_mass_slug: float = spec("slug", "usable propellant loaded", low=0, low_open=True)


@dataclasses.dataclass(frozen=True, kw_only=True)
class AeroScales:
    """Factors on the aerodynamic tables (1 = the case's tables)."""

    ca_scale: float = spec("-", "factor on the axial force coefficient", default=1.0, low=0)
    cn_scale: float = spec("-", "factor on the normal and side force coefficients", default=1.0, low=0)
    cm_scale: float = spec("-", "factor on the pitch and yaw moment coefficients", default=1.0, low=0)


@dataclasses.dataclass(frozen=True, kw_only=True)
class WindProfile:
    """A wind-shear profile plus Dryden gusts (:mod:`robustlv.sim6dof.winds`).

    The horizontal wind grows linearly from zero at the pad to ``peak_speed_ft_s`` at
    ``peak_altitude_ft``, holds over ``shear_band_ft`` above it and falls linearly to zero
    ``shear_band_ft`` further up (the shape of a synthetic design wind profile, NASA TM-2008-215633
    sec. 2.3), blowing toward ``toward_azimuth_deg``.
    """

    peak_speed_ft_s: float = spec("ft/s", "peak horizontal wind", default=0.0, low=0, high=400)
    peak_altitude_ft: float = spec("ft", "altitude of the peak", default=40000.0, low=1000, high=100000)
    shear_band_ft: float = spec("ft", "depth of the peak band and of the fall above it", default=10000.0,
                                low=100, high=50000)
    toward_azimuth_deg: float = spec("deg", "direction the wind blows toward, clockwise from north",
                                     default=270.0, low=-360, high=360)
    gust_sigma_ft_s: float = spec("ft/s", "RMS of the Dryden gust", default=0.0, low=0, high=100)
    gust_length_ft: float = spec("ft", "Dryden scale length", default=1750.0, low=10, high=1e5)


@dataclasses.dataclass(frozen=True, kw_only=True)
class FlightParameters:
    """What the flight depends on beyond the case's tables, each field a dispersion target."""

    stage1: StagePerformance = spec("-", "first-stage engines and propellant")
    stage2: StagePerformance = spec("-", "second-stage engine and propellant")
    aero: AeroScales = spec("-", "aerodynamic factors", default=AeroScales())
    wind: WindProfile = spec("-", "winds and gusts", default=WindProfile())
    payload_mass_slug: float = spec("slug", "payload mass", low=0, low_open=True)
    coast_s: float = spec("s", "coast from stage-1 cut-off and separation to stage-2 ignition", default=2.0,
                          low=0, high=60)
    step_s: float = spec("s", "integration step (fixed-step RK4; the FCS, RCS and friction logic sample at it); "
                         "0.02 s flies classic_lv's insertion within 1 ft/s and 100 ft of a 0.01 s flight",
                         default=0.02, low=1e-4, high=0.05)

    def stage(self, number):
        """The :class:`StagePerformance` of stage ``number``."""
        return self.stage1 if number == 1 else self.stage2
