"""The flying vehicle of a case: each stage's engines, actuators, mass and slosh schedules, aero tables,
RCS and flight control schedule, with the launch site, the target orbit and the guidance.

Sources, all from the case folder: the slices and stage tables of ``case.toml`` (engine
layout, actuators, RCS jets, aerodynamic tables, trajectories, designs), its launch site and
target orbit (:class:`robustlv.data.orbit.LaunchSite`, :class:`~robustlv.data.orbit.OrbitTarget`),
and its ``vehicle_description.toml`` (the physical description the case generator builds the case
from) for what the slices freeze and a flight changes: propellant loads, Isp, nozzle exit areas,
the fairing, and the lumped masses whose fill level sets the mass properties
(:mod:`robustlv.sim6dof.mass_model`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from robustlv.casegen.atmosphere import G0_FT_S2
from robustlv.casegen.description import read_description
from robustlv.data.case import Case
from robustlv.errors import DatasetError
from robustlv.sim.gimbal import gimbal_actuators
from robustlv.sim.rcs import reaction_control
from robustlv.sim6dof import upfg
from robustlv.sim6dof.aerodynamics import aero_tables
from robustlv.sim6dof.earth import WGS84, Earth
from robustlv.sim6dof.fcs import stage_schedule
from robustlv.sim6dof.guidance import Guidance, steering_start_s, target_plane_normal
from robustlv.sim6dof.mass_model import mass_schedule
from robustlv.sim6dof.parameters import FlightParameters, StagePerformance
from robustlv.sim6dof.propulsion import EngineSet

DESCRIPTION_FILE = "vehicle_description.toml"
RCS_HOLD_DEADBAND_DEG = 0.5


@dataclasses.dataclass(frozen=True)
class StageModel:
    """Everything one stage flies with (module docstring).

    Attributes
    ----------
    number : int
    engines : EngineSet
    actuators : robustlv.sim.gimbal.GimbalActuators
        One block over the stage's gimbal planes.
    plane_engine, plane_axis : numpy.ndarray of int
        Per plane, the engine index and the axis (1: pitch about y, 2: yaw about z).
    nozzle_mass_slug, nozzle_arm_ft, nozzle_inertia_slug_ft2 : numpy.ndarray
        Per plane, the gimballing mass, its CG distance aft of the gimbal and its inertia (load torque).
    mass : dict
        ``fairing_on`` (bool) to :class:`robustlv.sim6dof.mass_model.MassSchedule`.
    aero : robustlv.sim6dof.aerodynamics.AeroTables
    schedule : robustlv.sim6dof.fcs.Schedule
    damping_time_s, damping : numpy.ndarray
        Slosh damping ratios of the tanks (rows) at the slices' times.
    roll_rcs, hold_rcs : robustlv.sim.rcs.ReactionControl or None
        Phase-plane RCS of roll (stage-2 burn) and of all axes (coast before ignition).
    jet_positions_ft, jet_directions : numpy.ndarray
    gust_direction : numpy.ndarray
        Unit vector of the gust in body axes.
    accelerometer_ft : numpy.ndarray
    trajectory_start_s : float
        First time of the stage's trajectory table.
    """

    number: int
    engines: EngineSet
    actuators: object
    plane_engine: np.ndarray
    plane_axis: np.ndarray
    nozzle_mass_slug: np.ndarray
    nozzle_arm_ft: np.ndarray
    nozzle_inertia_slug_ft2: np.ndarray
    mass: dict
    aero: object
    schedule: object
    damping_time_s: np.ndarray
    damping: np.ndarray
    roll_rcs: object
    hold_rcs: object
    jet_positions_ft: np.ndarray
    jet_directions: np.ndarray
    gust_direction: np.ndarray
    accelerometer_ft: np.ndarray
    trajectory_start_s: float


@dataclasses.dataclass(frozen=True)
class FlightVehicle:
    """The vehicle, its flight parameters, the Earth, the pad, the target and the guidance."""

    stages: tuple
    parameters: FlightParameters
    earth: object
    site: object
    orbit: object
    guidance: Guidance
    fairing_time_s: float
    fairing_mass_slug: float
    title: str


def description_of(case):
    """The case's vehicle description (module docstring); a :class:`DatasetError` if it has none."""
    path = case.root / DESCRIPTION_FILE
    if not path.is_file():
        raise DatasetError(case.root, DESCRIPTION_FILE, "no such file",
                           "the vehicle description the 6-DOF flight takes propellant loads, Isp and exit areas from")
    description = read_description(path)
    for number in (1, 2):
        if description.stage(number).motor is not None:
            raise DatasetError(path, f"stage{number}.motor", "a solid motor",
                               "liquid stages only: the 6-DOF flight burns each stage at constant vacuum thrust and "
                               "flow (a solid motor's thrust follows its grain, which the 6-DOF does not model yet)")
    return description


def nominal_parameters(case: Case) -> FlightParameters:
    """The :class:`~robustlv.sim6dof.parameters.FlightParameters` of the case's description (engines, propellant,
    payload, the coast to ignition)."""
    description = description_of(case)

    def performance(stage):
        engines = stage.engines
        return StagePerformance(vacuum_thrust_lbf=engines.vacuum_thrust_lbf, isp_vacuum_s=engines.isp_vacuum_s,
                                exit_area_ft2=engines.exit_area_ft2, propellant_mass_slug=stage.propellant_mass_slug)

    return FlightParameters(stage1=performance(description.stage1), stage2=performance(description.stage2),
                            payload_mass_slug=description.payload.mass_slug,
                            coast_s=description.launch.stage2_ignition_delay_s)


def _described(description, parameters):
    """The description with the parameters' propellant loads, engines and payload."""
    stages = {}
    for n in (1, 2):
        stage, p = description.stage(n), parameters.stage(n)
        engines = dataclasses.replace(stage.engines, vacuum_thrust_lbf=p.vacuum_thrust_lbf,
                                      isp_vacuum_s=p.isp_vacuum_s, exit_area_ft2=p.exit_area_ft2)
        stages[f"stage{n}"] = dataclasses.replace(stage, engines=engines, propellant_mass_slug=p.propellant_mass_slug)
    payload = dataclasses.replace(description.payload, mass_slug=parameters.payload_mass_slug)
    return dataclasses.replace(description, payload=payload, **stages)


def _stage_model(case, description, parameters, number):
    slices = [case.slice(n) for n in case.slice_names if case.slice(n).stage == number]
    if not slices:
        raise DatasetError(case.root / "case.toml", "slices", f"no stage-{number} slice",
                           "slices of both stages (their designs schedule the flight control)")
    first = slices[0]
    performance = parameters.stage(number)
    tvc = first.tvc_engines
    actuators = gimbal_actuators(first, noise_deg=0.0)
    planes = actuators.gimbals
    names = [e.name for e in first.engines]
    tvc_index = {i + 1: names.index(e.name) for i, e in enumerate(tvc)}
    pitch, yaw = -np.ones(len(names), int), -np.ones(len(names), int)
    plane_engine, plane_axis = [], []
    for k, plane in enumerate(planes):
        engine = tvc_index[int(plane.split("_")[1])]
        (pitch if plane[1] == "y" else yaw)[engine] = k
        plane_engine.append(engine)
        plane_axis.append(1 if plane[1] == "y" else 2)
    engines = EngineSet(np.array([e.position_ft for e in first.engines], float), pitch, yaw,
                        performance.vacuum_thrust_lbf, performance.exit_area_ft2, performance.isp_vacuum_s)
    by_plane = [tvc[int(p.split("_")[1]) - 1] for p in planes]
    fixed = max(slices, key=lambda s: s.flight.qbar_psf)
    schedule = stage_schedule(slices, fixed, planes, pitch_yaw_only=number == 2)
    tanks = [t.name for t in first.slosh]
    damping = np.array([[next(t.damping for t in s.slosh if t.name == name) for s in slices] for name in tanks])
    mass = {True: mass_schedule(description, number, True)}
    if number == 2:
        mass[False] = mass_schedule(description, number, False)
    if list(mass[True].tanks) != tanks:
        raise DatasetError(first.source, "slosh", f"tanks {tanks}", f"the description's tanks {list(mass[True].tanks)}")
    table = case.stage(number).aero_table
    trajectory = case.stage(number).trajectory
    if table is None or trajectory is None:
        raise DatasetError(case.root / "case.toml", f"stages[{number}]", "no aero_table or trajectory",
                           "the stage's aerodynamic table and reference trajectory")
    jets = first.rcs_jets
    roll_rcs = reaction_control(first, axes=("roll",)) if jets else None
    hold_rcs = reaction_control(first, axes=("roll", "pitch", "yaw"), deadband_deg=RCS_HOLD_DEADBAND_DEG) \
        if jets else None
    return StageModel(
        number=number, engines=engines, actuators=actuators, plane_engine=np.array(plane_engine),
        plane_axis=np.array(plane_axis), nozzle_mass_slug=np.array([e.nozzle_mass_slug for e in by_plane]),
        nozzle_arm_ft=np.array([e.nozzle_cg_to_gimbal_ft for e in by_plane]),
        nozzle_inertia_slug_ft2=np.array([e.nozzle_inertia_slug_ft2 for e in by_plane]), mass=mass,
        aero=aero_tables(table, parameters.aero), schedule=schedule,
        damping_time_s=np.array([s.flight.time_s for s in slices]), damping=damping, roll_rcs=roll_rcs,
        hold_rcs=hold_rcs, jet_positions_ft=np.array([j.position_ft for j in jets], float).reshape(-1, 3),
        jet_directions=np.array([j.force_direction for j in jets], float).reshape(-1, 3),
        gust_direction=first.gust.direction(), accelerometer_ft=np.array(first.sensors.accelerometer_ft, float),
        trajectory_start_s=float(trajectory.time_s[0]))


def flight_vehicle(case: Case, parameters: FlightParameters | None = None, *, earth: Earth = WGS84) -> FlightVehicle:
    """The :class:`FlightVehicle` of a case (nominal parameters unless given).

    Raises
    ------
    robustlv.errors.DatasetError
        Without a ``[launch_site]`` in ``case.toml``, a vehicle description, or slices of both stages.
    """
    if case.launch_site is None:
        raise DatasetError(case.root / "case.toml", "launch_site", "no [launch_site] table",
                           "the pad's latitude_deg, longitude_deg and azimuth_deg for the 6-DOF flight")
    description = description_of(case)
    parameters = parameters or nominal_parameters(case)
    described = _described(description, parameters)
    stages = tuple(_stage_model(case, described, parameters, n) for n in (1, 2))
    theta = []
    for n in (1, 2):
        t = case.stage(n).trajectory
        theta.append((np.asarray(t.time_s, float), np.radians(np.add(t.gamma_deg, t.alpha_deg))))
    orbit = case.orbit
    normal = target_plane_normal(earth, case.launch_site, orbit.inclination_deg) if orbit is not None else None
    peg_target = (upfg.orbit_target(earth.gm_ft3_s2, earth.equatorial_radius_ft, orbit.perigee_nmi, orbit.apogee_nmi,
                                    normal) if orbit is not None else None)
    engines = stages[1].engines
    peg_stage = upfg.Stage(engines.count * engines.vacuum_thrust_lbf, engines.isp_vacuum_s * G0_FT_S2)
    launch = description.launch
    guidance = Guidance(tuple(x for x, _ in theta), tuple(y for _, y in theta),
                        math.radians(case.launch_site.azimuth_deg), normal,
                        steering_start_s(case.stage(1).trajectory), peg_target, peg_stage,
                        launch.stage2_steering_start_s, launch.stage2_steering_ramp_s)
    return FlightVehicle(stages, parameters, earth, case.launch_site, case.orbit, guidance,
                         description.fairing.separation_s, description.fairing.mass_slug, case.title)
