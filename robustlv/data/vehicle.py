"""Records of one time-slice vehicle dataset.

Frames and signs: body axes with x forward along the roll axis, y right, z down.
Locations are body-axis coordinates in ft of a vehicle frame whose origin is
the nose tip, so every station aft of the nose has a negative x (an engine
gimbal 100 ft aft of the nose is at x = -100). Angles are radians inside
robustlv; fields that hold degrees end in ``_deg``.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.data.schema import Vec3, spec


def _outside(position, geometry):
    x, y, z = position
    radius = 0.5 * geometry.diameter_ft
    return x > 1e-9 or x < -geometry.length_ft - 1e-9 or np.hypot(y, z) > radius * 1.5


@dataclasses.dataclass(frozen=True, kw_only=True)
class Geometry:
    """Outer shape of the vehicle as flown at this slice."""

    length_ft: float = spec("ft", "length from the nose tip to the base", low=0, low_open=True)
    diameter_ft: float = spec("ft", "body diameter (cylindrical cross-section)", low=0, low_open=True)


@dataclasses.dataclass(frozen=True, kw_only=True)
class FlightCondition:
    """The trajectory point the model is linearised about."""

    time_s: float = spec("s", "flight time", low=0)
    mach: float = spec("-", "Mach number", low=0)
    velocity_ft_s: float = spec("ft/s", "airspeed", low=0)
    qbar_psf: float = spec("psf", "dynamic pressure", low=0)
    altitude_ft: float = spec("ft", "altitude above sea level", low=-1000)
    alpha_deg: float = spec("deg", "trim angle of attack", default=0.0, low=-30, high=30)
    beta_deg: float = spec("deg", "trim sideslip angle", default=0.0, low=-30, high=30)
    theta_deg: float = spec("deg", "pitch attitude of the body x axis above the local horizontal",
                            default=90.0, low=-90, high=90)
    axial_accel_ft_s2: float = spec("ft/s^2", "acceleration along body x from thrust minus drag, "
                                    "as the trajectory flies it", low=0, low_open=True)
    gravity_ft_s2: float = spec("ft/s^2", "local gravitational acceleration", default=32.174,
                                low=0, high=40)


@dataclasses.dataclass(frozen=True, kw_only=True)
class MassProperties:
    """Mass, CG and inertia of the whole vehicle, slosh masses included."""

    mass_slug: float = spec("slug", "vehicle mass", low=0, low_open=True)
    cg_ft: Vec3 = spec("ft", "centre of gravity in the vehicle frame")
    ixx_slug_ft2: float = spec("slug ft^2", "roll moment of inertia about the CG", low=0, low_open=True)
    iyy_slug_ft2: float = spec("slug ft^2", "pitch moment of inertia about the CG", low=0, low_open=True)
    izz_slug_ft2: float = spec("slug ft^2", "yaw moment of inertia about the CG", low=0, low_open=True)
    ixy_slug_ft2: float = spec("slug ft^2", "product of inertia (positive-integral convention)", default=0.0)
    ixz_slug_ft2: float = spec("slug ft^2", "product of inertia", default=0.0)
    iyz_slug_ft2: float = spec("slug ft^2", "product of inertia", default=0.0)

    def inertia_matrix(self) -> np.ndarray:
        """The inertia tensor J = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]] (slug ft^2)."""
        return np.array([[self.ixx_slug_ft2, -self.ixy_slug_ft2, -self.ixz_slug_ft2],
                         [-self.ixy_slug_ft2, self.iyy_slug_ft2, -self.iyz_slug_ft2],
                         [-self.ixz_slug_ft2, -self.iyz_slug_ft2, self.izz_slug_ft2]])

    def _problems(self):
        eig = np.linalg.eigvalsh(self.inertia_matrix())
        if eig.min() <= 0:
            yield ("ixx_slug_ft2", f"an inertia tensor with eigenvalues {np.round(eig, 3).tolist()}",
                   "a positive-definite inertia tensor")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Aerodynamics:
    """Aerodynamic coefficients at the flight condition, body axes, per radian.

    Forces are Q-bar S C, moments Q-bar S L C about the moment reference centre;
    damping derivatives multiply the rate times L / (2 V).
    """

    ref_area_ft2: float = spec("ft^2", "reference area S", low=0, low_open=True)
    ref_length_ft: float = spec("ft", "reference length L", low=0, low_open=True)
    mrc_ft: Vec3 = spec("ft", "moment reference centre in the vehicle frame")
    ca: float = spec("-", "axial force coefficient, positive aft (drag)", default=0.0)
    cz_alpha_per_rad: float = spec("1/rad", "normal force along +z per alpha (negative: lift up)")
    cm_alpha_per_rad: float = spec("1/rad", "pitch moment per alpha about the MRC (positive: unstable)")
    cy_beta_per_rad: float = spec("1/rad", "side force along +y per beta")
    cn_beta_per_rad: float = spec("1/rad", "yaw moment per beta about the MRC (negative: unstable)")
    cl_beta_per_rad: float = spec("1/rad", "roll moment per beta", default=0.0)
    cmq_per_rad: float = spec("1/rad", "pitch damping per q L/(2V)", default=0.0)
    cnr_per_rad: float = spec("1/rad", "yaw damping per r L/(2V)", default=0.0)
    clp_per_rad: float = spec("1/rad", "roll damping per p L/(2V)", default=0.0)
    cz0: float = spec("-", "normal force coefficient at the trim incidence", default=0.0)
    cm0: float = spec("-", "pitch moment coefficient at the trim incidence", default=0.0)
    cy0: float = spec("-", "side force coefficient at the trim incidence", default=0.0)
    cn0: float = spec("-", "yaw moment coefficient at the trim incidence", default=0.0)
    cl0: float = spec("-", "roll moment coefficient at the trim incidence", default=0.0)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Engine:
    """One rocket engine; thrust acts along -x of its nozzle, through the gimbal point."""

    name: str = spec("-", "engine name, used in signal names (dy_<i>, dz_<i> follow the order)")
    position_ft: Vec3 = spec("ft", "gimbal point in the vehicle frame")
    thrust_lbf: float = spec("lbf", "thrust at this slice", low=0, low_open=True)
    gimbal_pitch: bool = spec("-", "gimbals in pitch (about the body y axis)", default=False)
    gimbal_yaw: bool = spec("-", "gimbals in yaw (about the body z axis)", default=False)
    max_deflection_deg: float = spec("deg", "gimbal deflection limit", default=0.0, low=0, high=30)
    throttle: bool = spec("-", "throttle is an input of the models", default=False)
    throttle_range: tuple[float, float] = spec("-", "min and max throttle as fractions of thrust",
                                               default=(1.0, 1.0), low=0, high=2)
    mount_pitch_deg: float = spec("deg", "fixed tilt of the thrust line in pitch", default=0.0,
                                  low=-30, high=30)
    mount_yaw_deg: float = spec("deg", "fixed tilt of the thrust line in yaw", default=0.0, low=-30, high=30)
    nozzle_mass_slug: float = spec("slug", "mass of the gimballing part (tail-wags-dog)", default=0.0, low=0)
    nozzle_inertia_slug_ft2: float = spec("slug ft^2", "inertia of the gimballing part about the gimbal",
                                          default=0.0, low=0)
    nozzle_cg_to_gimbal_ft: float = spec("ft", "distance from the gimbal aft to the nozzle CG",
                                         default=0.0, low=0)

    def _problems(self):
        low, high = self.throttle_range
        if low > high:
            yield ("throttle_range", f"[{low}, {high}]", "min <= max")
        if (self.gimbal_pitch or self.gimbal_yaw) and self.max_deflection_deg <= 0:
            yield ("max_deflection_deg", f"{self.max_deflection_deg}", "a positive limit for a gimballing engine")


@dataclasses.dataclass(frozen=True, kw_only=True)
class RcsJet:
    """A reaction-control thruster; its input is the force along ``force_direction`` in lbf."""

    name: str = spec("-", "thruster name")
    position_ft: Vec3 = spec("ft", "nozzle location in the vehicle frame")
    force_direction: Vec3 = spec("-", "unit vector of the force on the vehicle for a positive command")
    thrust_lbf: float = spec("lbf", "thrust when on", low=0, low_open=True)
    bidirectional: bool = spec("-", "fires both ways (command in [-thrust, +thrust])", default=True)

    def _problems(self):
        norm = float(np.linalg.norm(self.force_direction))
        if abs(norm - 1.0) > 1e-6:
            yield ("force_direction", f"a vector of length {norm:.6g}", "a unit vector")


@dataclasses.dataclass(frozen=True, kw_only=True)
class SloshMass:
    """A propellant slosh mode as a spring-mass (pendulum analogy) in y and z."""

    name: str = spec("-", "tank or propellant name (LOX, LH2)")
    mass_slug: float = spec("slug", "sloshing mass", low=0)
    frequency_1g_rad_s: float = spec("rad/s", "slosh frequency at 1 g axial acceleration", low=0, low_open=True)
    damping: float = spec("-", "damping ratio", low=0, high=1, high_open=True)
    position_ft: Vec3 = spec("ft", "sloshing mass at rest, vehicle frame")
    tank_radius_ft: float = spec("ft", "tank radius (for the pendulum model)", default=0.0, low=0)


@dataclasses.dataclass(frozen=True, kw_only=True)
class Sensors:
    """Where the flight-control sensors sit."""

    imu_ft: Vec3 = spec("ft", "inertial measurement unit (attitude and rate gyros)")
    accelerometer_ft: Vec3 = spec("ft", "normal and lateral accelerometers")


@dataclasses.dataclass(frozen=True, kw_only=True)
class Gust:
    """Direction of the wind-gust input ``gust`` (ft/s).

    The gust velocity in body axes is v_w (sin el, cos el sin az, cos el cos az):
    azimuth in the y-z plane from +z toward +y, elevation out of that plane toward +x.
    """

    azimuth_deg: float = spec("deg", "gust azimuth in the body y-z plane from +z toward +y",
                              default=0.0, low=-360, high=360)
    elevation_deg: float = spec("deg", "gust elevation toward +x", default=0.0, low=-90, high=90)

    def direction(self) -> np.ndarray:
        """Unit vector of the gust velocity in body axes."""
        az, el = np.radians(self.azimuth_deg), np.radians(self.elevation_deg)
        return np.array([np.sin(el), np.cos(el) * np.sin(az), np.cos(el) * np.cos(az)])


@dataclasses.dataclass(frozen=True, kw_only=True)
class Actuator:
    """Electro-mechanical gimbal actuator of one engine (all TVC engines of a stage alike)."""

    loop_gain_per_s: float = spec("1/s", "position-loop gain of the shaft (first-order bandwidth)",
                                  low=0, low_open=True)
    piston_stiffness_ft_lbf_rad: float = spec("ft lbf/rad", "actuator piston stiffness at the gimbal",
                                              low=0, low_open=True)
    mount_stiffness_ft_lbf_rad: float = spec("ft lbf/rad", "backup-structure stiffness", low=0, low_open=True)
    nozzle_stiffness_ft_lbf_rad: float = spec("ft lbf/rad", "nozzle/bell stiffness", low=0, low_open=True)
    moment_arm_ft: float = spec("ft", "actuator moment arm about the gimbal", low=0, low_open=True)
    rocking_damping: float = spec("-", "damping ratio of the nozzle rocking mode (viscous term across the "
                                  "springs, c = 2 zeta sqrt(K I_e))", default=0.0, low=0, high=1, high_open=True)
    rate_limit_deg_s: float = spec("deg/s", "gimbal rate limit", default=20.0, low=0, low_open=True)
    static_friction_ft_lbf: float = spec("ft lbf", "Coulomb breakaway friction at the gimbal", default=0.0, low=0)
    dynamic_friction_ft_lbf: float = spec("ft lbf", "Coulomb sliding friction at the gimbal", default=0.0, low=0)

    def combined_stiffness(self) -> float:
        """Series stiffness K = 1 / (1/K_piston + 1/K_mount + 1/K_nozzle) (ft lbf/rad)."""
        return 1.0 / (1.0 / self.piston_stiffness_ft_lbf_rad + 1.0 / self.mount_stiffness_ft_lbf_rad
                      + 1.0 / self.nozzle_stiffness_ft_lbf_rad)


@dataclasses.dataclass(frozen=True, kw_only=True)
class FlexSettings:
    """Which flex-mode set the slice uses."""

    modes_file: str = spec("-", "selected flex-mode set, path relative to this dataset", default="")
    n_modes: int = spec("-", "how many of its modes the models use", default=0, low=0)


@dataclasses.dataclass(frozen=True, kw_only=True)
class ModePoint:
    """A mode's shape at one vehicle location, per unit modal displacement (vehicle units)."""

    shape: Vec3 = spec("ft/ft", "translation (x, y, z) per unit modal coordinate")
    slope: Vec3 = spec("rad/ft", "rotation (about x, y, z) per unit modal coordinate")


@dataclasses.dataclass(frozen=True, kw_only=True)
class FlexMode:
    """One structural mode in vehicle units."""

    number: int = spec("-", "mode number in the finite-element set", low=1)
    frequency_rad_s: float = spec("rad/s", "natural frequency", low=0, low_open=True)
    damping: float = spec("-", "modal damping ratio", low=0, high=1, high_open=True)
    generalized_mass_slug: float = spec("slug", "generalized mass", low=0, low_open=True)
    points: dict[str, ModePoint] = spec("-", "shape and slope at each named location: engine and RCS "
                                        "names, slosh names, 'imu', 'accelerometer', 'gust'")


@dataclasses.dataclass(frozen=True, kw_only=True)
class FlexModeSet:
    """A file of selected flex modes (written by mode selection)."""

    title: str = spec("-", "what the set is", default="")
    notes: str = spec("-", "how it was selected", default="")
    modes: tuple[FlexMode, ...] = spec("-", "the modes, strongest first or by number", default=())
