"""The physical description of a vehicle (``vehicle_description.toml``) as frozen records.

The description is the single source of every generated file of a case: stage
geometry, dry and propellant masses, tank stations, engine layout and
performance, aerodynamic shape, trajectory knobs and the time slices. The
records reuse :func:`robustlv.data.schema.from_toml`, so a bad description is
reported like a bad dataset.

A stage burns liquid propellants (``tanks`` with an oxidizer and a fuel role, a
``mixture_ratio``, the engines' ``vacuum_thrust_lbf`` and ``isp_vacuum_s``) or is a
solid motor (a ``motor`` table: grain and burn-rate law, one engine, no tanks; its
propellant mass, thrust and Isp follow from the grain: :mod:`robustlv.casegen.solid_motor`).
The README's "Vehicle description" section lists every field with its unit.
"""

import dataclasses
import math

from robustlv.casegen.orbit import inclination_deg
from robustlv.casegen.propulsion import stage_propulsion
from robustlv.casegen.solid_motor import grain_mass_slug, grain_volume_ft3
from robustlv.data.orbit import LaunchSite, OrbitTarget
from robustlv.data.schema import Vec3, from_toml, spec
from robustlv.data.toml_io import read_toml
from robustlv.errors import DatasetError


@dataclasses.dataclass(frozen=True, kw_only=True)
class Launch:
    kick_start_s: float = spec("s", "end of the vertical rise", low=0)
    kick_duration_s: float = spec("s", "pitch-over duration", low=0, low_open=True)
    kick_angle_deg: float = spec("deg", "flight-path angle removed in the pitch-over", low=0, high=45)
    stage2_ignition_delay_s: float = spec("s", "coast from stage-1 burnout (separation) to stage-2 ignition",
                                          low=0)
    stage2_steering_start_s: float = spec("s", "end of the zero-alpha flight of stage 2, start of its steering",
                                          low=0)
    stage2_steering_ramp_s: float = spec("s", "time the steering takes to reach the linear-tangent angle",
                                         low=0, low_open=True)
    stage2_pitch_initial_deg: float = spec("deg", "linear-tangent steering: thrust above the horizon at its start",
                                           low=-89, high=89)
    stage2_pitch_final_deg: float = spec("deg", "linear-tangent steering: thrust above the horizon at burnout",
                                         low=-89, high=89)


@dataclasses.dataclass(frozen=True, kw_only=True)
class AeroShape:
    nose_length_ft: float = spec("ft", "tangent-ogive nose length", low=0, low_open=True)
    fairing_length_ft: float = spec("ft", "fairing length from the nose tip", low=0, low_open=True)
    viscous_crossflow_cd: float = spec("-", "crossflow drag coefficient of the cylinder", low=0)
    crossflow_efficiency: float = spec("-", "Jorgensen eta", low=0, high=1)
    normal_force_scale: float = spec("-", "factor on the slender-body normal-force slope", low=0, low_open=True)
    mach: tuple[float, ...] = spec("-", "table Mach breakpoints", low=0)
    alpha_deg: tuple[float, ...] = spec("deg", "table incidence breakpoints")
    ca0: tuple[float, ...] = spec("-", "axial force coefficient at zero incidence per Mach", low=0)
    cn_alpha_mach_factor: tuple[float, ...] = spec("-", "normal-force-slope factor per Mach", low=0)
    cmq_per_rad: float = spec("1/rad", "pitch damping per q L / (2 V)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class LumpedItem:
    mass_slug: float = spec("slug", "mass", low=0, low_open=True)
    x_forward_ft: float = spec("ft", "forward end of the item")
    x_aft_ft: float = spec("ft", "aft end of the item")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Fairing(LumpedItem):
    separation_s: float = spec("s", "jettison time", low=0)


@dataclasses.dataclass(frozen=True, kw_only=True)
class SensorStations:
    imu_x_ft: float = spec("ft", "IMU station")
    accelerometer_x_ft: float = spec("ft", "accelerometer station")


@dataclasses.dataclass(frozen=True, kw_only=True)
class GustDirection:
    azimuth_deg: float = spec("deg", "gust azimuth from +z toward +y")
    elevation_deg: float = spec("deg", "gust elevation toward +x")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Tank:
    name: str = spec("-", "tank name, unique in the stage (slices give its slosh damping by this name)")
    role: str = spec("-", "oxidizer or fuel: the usable load drains at the stage's mixture ratio")
    forward_x_ft: float = spec("ft", "forward end of the cylindrical tank")
    aft_x_ft: float = spec("ft", "aft end (bulkhead) of the tank")
    radius_ft: float = spec("ft", "inner radius of the cylindrical tank", low=0, low_open=True)
    density_slug_ft3: float = spec("slug/ft^3", "propellant density", low=0, low_open=True)

    def _problems(self):
        if self.role not in TANK_ROLES:
            yield ("role", f'"{self.role}"', f"one of {', '.join(TANK_ROLES)}")


TANK_ROLES = ("oxidizer", "fuel")


@dataclasses.dataclass(frozen=True, kw_only=True)
class SolidMotor:
    """Grain and burn-rate law of a solid motor (:mod:`robustlv.casegen.solid_motor`)."""

    grain_forward_x_ft: float = spec("ft", "station of the grain's forward end")
    grain_length_ft: float = spec("ft", "grain length", low=0, low_open=True)
    grain_outer_radius_ft: float = spec("ft", "grain outer radius (the case's inner radius)", low=0, low_open=True)
    density_slug_ft3: float = spec("slug/ft^3", "propellant density", low=0, low_open=True)
    web_ft: tuple[float, ...] = spec("ft", "web burnt, the rows of the burning-area table, from 0", low=0)
    burning_area_ft2: tuple[float, ...] = spec("ft^2", "burning area at each web of web_ft", low=0, low_open=True)
    burn_rate_ref_in_s: float = spec("in/s", "burn rate at the reference pressure", low=0, low_open=True)
    burn_rate_ref_pressure_psi: float = spec("psi", "reference pressure of the burn rate", low=0, low_open=True)
    pressure_exponent: float = spec("-", "n of the burn-rate law r = a p^n", low=0, high=1, high_open=True)
    characteristic_velocity_ft_s: float = spec("ft/s", "characteristic velocity c*", low=0, low_open=True)
    throat_area_ft2: float = spec("ft^2", "nozzle throat area", low=0, low_open=True)
    thrust_coefficient_vacuum: float = spec("-", "vacuum thrust coefficient C_F", low=1, high=2.5)

    def _problems(self):
        if len(self.web_ft) < 2 or self.web_ft[0] != 0.0 or any(b <= a for a, b in zip(self.web_ft, self.web_ft[1:])):
            yield ("web_ft", f"{list(self.web_ft)}", "at least two webs, from 0, strictly increasing")
        elif len(self.burning_area_ft2) != len(self.web_ft):
            yield ("burning_area_ft2", f"{len(self.burning_area_ft2)} areas", f"{len(self.web_ft)}, one per web_ft")
        else:
            volume = grain_volume_ft3(self)
            case = math.pi * self.grain_outer_radius_ft ** 2 * self.grain_length_ft
            if volume >= case:
                yield ("burning_area_ft2", f"a propellant volume integral A_b dy = {volume:.1f} ft^3",
                       f"less than the case volume pi R^2 L = {case:.1f} ft^3")


@dataclasses.dataclass(frozen=True, kw_only=True)
class EngineCluster:
    count: int = spec("-", "engines of the stage (a solid motor: 1)", low=1)
    tvc_count: int = spec("-", "gimballing engines (the rest are fixed, on the axis)", low=0)
    gimbal_x_ft: float = spec("ft", "gimbal plane")
    ring_radius_ft: float = spec("ft", "radius of the circle of peripheral engines", low=0)
    vacuum_thrust_lbf: float | None = spec("lbf", "vacuum thrust per engine (liquid; a solid motor's follows from "
                                           "its grain)", default=None, low=0, low_open=True)
    isp_vacuum_s: float | None = spec("s", "vacuum specific impulse (liquid; a solid motor's is C_F c* / g0)",
                                      default=None, low=0, low_open=True)
    exit_area_ft2: float = spec("ft^2", "nozzle exit area (thrust = F_vac - p_atm A_e)", low=0)
    engine_mass_slug: float = spec("slug", "mass of one engine", low=0, low_open=True)
    gimballed_mass_slug: float = spec("slug", "gimballing mass of one engine", low=0, low_open=True)
    gimballed_cg_aft_ft: float = spec("ft", "gimballing-mass CG aft of the gimbal", low=0)
    gimballed_inertia_slug_ft2: float = spec("slug ft^2", "gimballing inertia about the gimbal", low=0,
                                             low_open=True)
    max_deflection_deg: float = spec("deg", "gimbal limit", low=0, low_open=True)


@dataclasses.dataclass(frozen=True, kw_only=True)
class ActuatorData:
    loop_gain_per_s: float = spec("1/s", "actuator loop gain", low=0, low_open=True)
    piston_stiffness_ft_lbf_rad: float = spec("ft lbf/rad", "piston stiffness", low=0, low_open=True)
    mount_stiffness_ft_lbf_rad: float = spec("ft lbf/rad", "backup-structure stiffness", low=0, low_open=True)
    nozzle_stiffness_ft_lbf_rad: float = spec("ft lbf/rad", "nozzle stiffness", low=0, low_open=True)
    moment_arm_ft: float = spec("ft", "moment arm", low=0, low_open=True)
    rate_limit_deg_s: float = spec("deg/s", "rate limit", low=0, low_open=True)
    rocking_damping: float = spec("-", "damping ratio of the engine rocking mode", low=0, high=1, high_open=True)
    bearing_radius_ft: float = spec("ft", "radius of the gimbal bearing (where its friction acts)", low=0)
    bearing_friction_static: float = spec("-", "breakaway friction coefficient of the gimbal bearing", low=0)
    bearing_friction_dynamic: float = spec("-", "sliding friction coefficient of the gimbal bearing", low=0)


@dataclasses.dataclass(frozen=True, kw_only=True)
class RcsRing:
    thrust_lbf: float = spec("lbf", "thrust of each bidirectional thruster", low=0, low_open=True)
    x_ft: float = spec("ft", "station of the thruster ring")
    radius_ft: float = spec("ft", "radius of the thruster ring", low=0, low_open=True)
    disturbance_torque_ft_lbf: Vec3 = spec("ft lbf", "disturbance torques on the stage (roll, pitch, yaw)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Stage:
    forward_x_ft: float = spec("ft", "forward end of the stage")
    aft_x_ft: float = spec("ft", "aft end of the stage")
    structure_mass_slug: float = spec("slug", "dry structure, spread evenly over the stage", low=0, low_open=True)
    aft_structure_mass_slug: float = spec("slug", "thrust structure, spread from the gimbal plane to the base",
                                          low=0)
    propellant_mass_slug: float | None = spec("slug", "loaded propellant (all tanks; a solid motor's follows from "
                                              "its grain)", default=None, low=0, low_open=True)
    residual_fraction: float = spec("-", "unusable fraction at burnout", low=0, high=0.2)
    mixture_ratio: float | None = spec("-", "oxidizer / fuel mass ratio of a liquid stage", default=None, low=0,
                                       low_open=True)
    slosh_frequency_1g_rad_s: float | None = spec("rad/s", "first slosh frequency of the tanks at 1 g",
                                                  default=None, low=0, low_open=True)
    bending_stiffness_lbf_ft2: float = spec("lbf ft^2", "barrel EI", low=0, low_open=True)
    interstage_stiffness_lbf_ft2: float = spec("lbf ft^2", "interstage EI", default=0.0, low=0)
    interstage_aft_x_ft: float = spec("ft", "aft end of the interstage", default=0.0)
    tanks: tuple[Tank, ...] = spec("-", "liquid propellant tanks, forward first", default=())
    motor: SolidMotor | None = spec("-", "solid motor (instead of tanks)", default=None)
    engines: EngineCluster = spec("-", "engine cluster")
    actuator: ActuatorData = spec("-", "gimbal actuator")
    rcs: RcsRing | None = spec("-", "roll thrusters", default=None)

    def _problems(self):
        yield from (_solid_problems(self) if self.motor is not None else _liquid_problems(self))


def _solid_problems(stage):
    if stage.tanks:
        yield ("tanks", f"{len(stage.tanks)} tanks beside a motor", "no tanks in a solid stage")
    if stage.engines.count != 1 or stage.engines.tvc_count != 1:
        yield ("engines.count", f"{stage.engines.count} engines, {stage.engines.tvc_count} gimballed",
               "one gimballed nozzle on a solid motor (count = 1, tvc_count = 1)")
    for name in ("vacuum_thrust_lbf", "isp_vacuum_s"):
        if getattr(stage.engines, name) is not None:
            yield (f"engines.{name}", "a value", "none: a solid motor's follows from its grain and burn-rate law")
    if stage.propellant_mass_slug is not None:
        yield ("propellant_mass_slug", "a value", "none: a solid motor's is its grain's rho_p integral A_b dy")
    if stage.residual_fraction != 0.0:
        yield ("residual_fraction", f"{stage.residual_fraction:g}",
               "0: the grain burns its whole web (the burning-area table ends at burnout)")


def _liquid_problems(stage):
    for name in ("propellant_mass_slug", "mixture_ratio", "slosh_frequency_1g_rad_s"):
        if getattr(stage, name) is None:
            yield (name, "nothing", "a positive number for a liquid stage (or a motor table for a solid one)")
    for name in ("vacuum_thrust_lbf", "isp_vacuum_s"):
        if getattr(stage.engines, name) is None:
            yield (f"engines.{name}", "nothing", "a positive number for a liquid stage's engines")
    roles = sorted(t.role for t in stage.tanks)
    if roles != sorted(TANK_ROLES):
        yield ("tanks", f"tank roles {roles}", "one oxidizer and one fuel tank")
    names = [t.name for t in stage.tanks]
    if len(set(names)) != len(names):
        yield ("tanks", f"the tank names {names}", "a different name for each tank")


@dataclasses.dataclass(frozen=True, kw_only=True)
class SliceSpec:
    name: str = spec("-", "slice name")
    time_s: float = spec("s", "flight time", low=0)
    damping: dict[str, float] | None = spec("-", "slosh damping ratio per tank of the flying stage (none for a "
                                            "solid stage)", default=None, low=0, high=1)


@dataclasses.dataclass(frozen=True, kw_only=True)
class VehicleDescription:
    """The whole physical description of a two-stage vehicle."""

    title: str = spec("-", "one line naming the vehicle")
    diameter_ft: float = spec("ft", "body diameter", low=0, low_open=True)
    launch: Launch = spec("-", "trajectory knobs")
    launch_site: LaunchSite = spec("-", "launch site and azimuth")
    orbit: OrbitTarget = spec("-", "target orbit of stage 2")
    aero: AeroShape = spec("-", "aerodynamic shape")
    payload: LumpedItem = spec("-", "payload")
    fairing: Fairing = spec("-", "payload fairing")
    sensors: SensorStations = spec("-", "sensor stations")
    gust: GustDirection = spec("-", "gust direction")
    stage1: Stage = spec("-", "first stage")
    stage2: Stage = spec("-", "second stage")
    slices: tuple[SliceSpec, ...] = spec("-", "time slices")

    def stage(self, number):
        """Stage ``number`` (1 or 2)."""
        return self.stage1 if number == 1 else self.stage2


def read_description(path):
    """Read and validate a vehicle description file.

    The target orbit's inclination must be the one the launch site and azimuth give
    (:func:`robustlv.casegen.orbit.inclination_deg`): the ascent is flown in one plane.
    """
    description = from_toml(VehicleDescription, read_toml(path), file=path)
    site, orbit = description.launch_site, description.orbit
    planar = inclination_deg(site.latitude_deg, site.azimuth_deg)
    if abs(orbit.inclination_deg - planar) > 0.01:
        raise DatasetError(path, "orbit.inclination_deg", f"{orbit.inclination_deg:g}",
                           f"{planar:.2f} deg, the inclination of the plane through the launch site at latitude "
                           f"{site.latitude_deg:g} deg along azimuth {site.azimuth_deg:g} deg (the ascent is "
                           "planar: cos i = cos(latitude) sin(azimuth))")
    if orbit.apogee_nmi < orbit.perigee_nmi:
        raise DatasetError(path, "orbit.apogee_nmi", f"{orbit.apogee_nmi:g}, below perigee_nmi {orbit.perigee_nmi:g}",
                           "an apogee at or above the perigee")
    description = with_grain_propellant(description)
    _check_slices(path, description)
    return description


def with_grain_propellant(description):
    """The description with each solid stage's propellant mass set to its grain's (``propellant_mass_slug``)."""
    stages = {f"stage{n}": dataclasses.replace(s, propellant_mass_slug=grain_mass_slug(s.motor))
              for n, s in ((1, description.stage1), (2, description.stage2)) if s.motor is not None}
    return dataclasses.replace(description, **stages)


def flying_stage(description, time_s):
    """The stage that flies at ``time_s``: 1 up to its burnout, 2 after it."""
    return 1 if time_s <= stage_propulsion(description.stage1).burn_time_s else 2


def _check_slices(path, description):
    """The stage-2 phases come in order, and each slice flies a stage's burn (not the coast) and gives a slosh
    damping for each tank of that stage."""
    burnout = stage_propulsion(description.stage1).burn_time_s
    ignition = burnout + description.launch.stage2_ignition_delay_s
    steering, fairing = description.launch.stage2_steering_start_s, description.fairing.separation_s
    if not ignition < steering < fairing:
        raise DatasetError(path, "launch.stage2_steering_start_s", f"{steering:g} s",
                           f"a time between the stage-2 ignition ({ignition:.1f} s: stage-1 burnout {burnout:.1f} s "
                           f"plus the coast) and the fairing jettison (fairing.separation_s = {fairing:g} s)")
    times = [s.time_s for s in description.slices]
    if times != sorted(set(times)):
        raise DatasetError(path, "slices", f"the slice times {times}", "strictly increasing slice times")
    for k, item in enumerate(description.slices):
        if burnout < item.time_s < ignition:
            raise DatasetError(path, f"slices[{k}].time_s", f"{item.time_s:g} s, in the coast",
                               f"a time in the stage-1 burn (0 to {burnout:.1f} s) or after stage-2 ignition "
                               f"({ignition:.1f} s)")
        number = flying_stage(description, item.time_s)
        tanks = [t.name for t in description.stage(number).tanks]
        given = sorted(item.damping or {})
        if given != sorted(tanks):
            raise DatasetError(path, f"slices[{k}].damping", f"dampings for {given or 'no tank'}",
                               f"one slosh damping ratio for each tank of stage {number}, the stage flying at "
                               f"{item.time_s:g} s: {tanks or 'none (a solid stage has no tanks)'}")
