"""The physical description of a vehicle (``vehicle_description.toml``) as frozen records.

The description is the single source of every generated file of a case: stage
geometry, dry and propellant masses, tank stations, engine layout and
performance, aerodynamic shape, trajectory knobs and the time slices. The
records reuse :func:`robustlv.data.schema.from_toml`, so a bad description is
reported like a bad dataset.
"""

import dataclasses

from robustlv.casegen.orbit import inclination_deg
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
    name: str = spec("-", "propellant (LOX, LH2)")
    forward_x_ft: float = spec("ft", "forward end of the cylindrical tank")
    aft_x_ft: float = spec("ft", "aft end (bulkhead) of the tank")
    radius_ft: float = spec("ft", "inner radius of the cylindrical tank", low=0, low_open=True)
    density_slug_ft3: float = spec("slug/ft^3", "propellant density", low=0, low_open=True)


@dataclasses.dataclass(frozen=True, kw_only=True)
class EngineCluster:
    count: int = spec("-", "engines", low=1)
    tvc_count: int = spec("-", "gimballing engines (the rest are fixed, on the axis)", low=0)
    gimbal_x_ft: float = spec("ft", "gimbal plane")
    ring_radius_ft: float = spec("ft", "radius of the circle of peripheral engines", low=0)
    vacuum_thrust_lbf: float = spec("lbf", "vacuum thrust per engine", low=0, low_open=True)
    isp_vacuum_s: float = spec("s", "vacuum specific impulse", low=0, low_open=True)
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
    disturbance_torque_ft_lbf: Vec3 = spec("ft lbf", "stage-2 disturbance torques (roll, pitch, yaw)")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Stage:
    forward_x_ft: float = spec("ft", "forward end of the stage")
    aft_x_ft: float = spec("ft", "aft end of the stage")
    structure_mass_slug: float = spec("slug", "dry structure, spread evenly over the stage", low=0, low_open=True)
    aft_structure_mass_slug: float = spec("slug", "thrust structure, spread from the gimbal plane to the base",
                                          low=0)
    propellant_mass_slug: float = spec("slug", "loaded propellant (both tanks)", low=0, low_open=True)
    residual_fraction: float = spec("-", "unusable fraction at burnout", low=0, high=0.2)
    slosh_frequency_1g_rad_s: float = spec("rad/s", "first slosh frequency of the tanks at 1 g", low=0,
                                           low_open=True)
    bending_stiffness_lbf_ft2: float = spec("lbf ft^2", "barrel EI", low=0, low_open=True)
    interstage_stiffness_lbf_ft2: float = spec("lbf ft^2", "interstage EI", default=0.0, low=0)
    interstage_aft_x_ft: float = spec("ft", "aft end of the interstage", default=0.0)
    tanks: tuple[Tank, ...] = spec("-", "propellant tanks, forward first")
    engines: EngineCluster = spec("-", "engine cluster")
    actuator: ActuatorData = spec("-", "gimbal actuator")
    rcs: RcsRing | None = spec("-", "roll thrusters", default=None)


@dataclasses.dataclass(frozen=True, kw_only=True)
class SliceSpec:
    name: str = spec("-", "slice name")
    time_s: float = spec("s", "flight time", low=0)
    damping: dict[str, float] = spec("-", "slosh damping ratio per tank", low=0, high=1)


@dataclasses.dataclass(frozen=True, kw_only=True)
class VehicleDescription:
    """The whole physical description of a two-stage vehicle."""

    title: str = spec("-", "vehicle")
    diameter_ft: float = spec("ft", "body diameter", low=0, low_open=True)
    mixture_ratio: float = spec("-", "LOX / LH2 mass ratio", low=0, low_open=True)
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
    return description
