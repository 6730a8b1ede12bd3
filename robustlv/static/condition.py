"""The vehicle at one trajectory time: a slice dataset built from the stage tables.

Static analysis runs along the whole trajectory, not only at the case's time
slices. At each trajectory time the flight condition comes from the trajectory
table, the mass, CG and inertias from the mass table (looked up by the
trajectory's vehicle mass; the CG is not in the trajectory), the aerodynamic
coefficients from the aero table at the trajectory's Mach and alpha, and the
engines, RCS jets, geometry and sensors from a slice of the stage (its
``template``). The engine thrusts are scaled together so that their sum equals
the trajectory's thrust; throttling then only has to make up the difference
between the trajectory's drag and the aero table's. As in the reference
document's static analysis, engines whose data give no throttle range may
throttle by a small ``throttle_room`` for the trim only (the dynamic models
ignore it).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robustlv.data.case import Case
from robustlv.data.slice import SliceDataset
from robustlv.data.tables import AeroTable, MassTable, Trajectory
from robustlv.data.vehicle import Aerodynamics, FlightCondition, MassProperties
from robustlv.errors import DatasetError, RobustlvError
from robustlv.static.aero_table import aero_point, cl_beta_at, cmq_at

# Reference document section 1.1: the engine files allow "a little room for throttling" to
# match the trajectory's axial acceleration in the trim; 5 % of thrust is that room here.
DEFAULT_THROTTLE_ROOM = 0.05


@dataclasses.dataclass(frozen=True, kw_only=True)
class StageData:
    """What static analysis of one stage reads.

    Attributes
    ----------
    stage : int
    trajectory : Trajectory
    mass_table : MassTable
    aero_table : AeroTable
    template : SliceDataset
        A slice of the stage giving engines, RCS jets, geometry and sensors.
    throttle_room : float
        Throttle range ``1 +- throttle_room`` (fraction of thrust) given to engines whose
        ``throttle_range`` is a single point.
    source : str
        Where the tables came from (for messages).
    """

    stage: int
    trajectory: Trajectory
    mass_table: MassTable
    aero_table: AeroTable
    template: SliceDataset
    throttle_room: float = DEFAULT_THROTTLE_ROOM
    source: str = ""


def stage_data(case: Case, stage: int, throttle_room: float = DEFAULT_THROTTLE_ROOM) -> StageData:
    """Collect :class:`StageData` of stage ``stage`` from a loaded case.

    The template is the first slice of the stage in flight order. A missing table or a
    stage without slices is a :class:`DatasetError` naming the key in ``case.toml``.
    """
    tables = case.stage(stage)
    where = case.root / "case.toml"
    for key in ("trajectory", "mass_table", "aero_table"):
        if getattr(tables, key) is None:
            raise DatasetError(where, f"stages[{stage}].{key}", "no file named",
                               f"a {key.replace('_', ' ')} file for static analysis of stage {stage}")
    slices = [d for d in case.slices.values() if d.stage == stage]
    if not slices:
        raise DatasetError(where, "slices", f"no slice of stage {stage}",
                           f"at least one stage-{stage} slice to take the engines and geometry from")
    if not 0.0 <= throttle_room < 1.0:
        raise RobustlvError(f"throttle room {throttle_room:g} is not usable; expected a fraction of thrust "
                            "from 0 (no throttling) to below 1.")
    return StageData(stage=stage, trajectory=tables.trajectory, mass_table=tables.mass_table,
                     aero_table=tables.aero_table, template=slices[0], throttle_room=float(throttle_room),
                     source=str(where))


def aerodynamics_at(table: AeroTable, mach: float, alpha_rad: float, beta_rad: float = 0.0) -> Aerodynamics:
    """Slice aerodynamics (:class:`~robustlv.data.Aerodynamics`) at (``mach``, ``alpha_rad``, ``beta_rad``).

    Pitch coefficients at alpha, lateral ones at beta through the body symmetry
    ``Cy(beta) = Cz(beta)``, ``Cn(beta) = -Cm(beta)``; yaw damping equals pitch damping.
    """
    pitch = aero_point(table, mach, alpha_rad)
    yaw = aero_point(table, mach, beta_rad)
    cmq = cmq_at(table, mach)
    return Aerodynamics(ref_area_ft2=table.ref_area_ft2, ref_length_ft=table.ref_length_ft,
                        mrc_ft=tuple(table.mrc_ft), ca=pitch.ca, cz_alpha_per_rad=pitch.cz_alpha_per_rad,
                        cm_alpha_per_rad=pitch.cm_alpha_per_rad, cy_beta_per_rad=yaw.cz_alpha_per_rad,
                        cn_beta_per_rad=-yaw.cm_alpha_per_rad, cl_beta_per_rad=cl_beta_at(table, mach),
                        cmq_per_rad=cmq, cnr_per_rad=cmq,
                        cz0=pitch.cz, cm0=pitch.cm, cy0=yaw.cz, cn0=-yaw.cm)


def mass_at(table: MassTable, mass_slug: float) -> MassProperties:
    """Mass properties at vehicle mass ``mass_slug`` (CG on the x axis, no products of inertia)."""
    return MassProperties(mass_slug=float(mass_slug), cg_ft=(table.at("cg_x_ft", mass_slug), 0.0, 0.0),
                          ixx_slug_ft2=table.at("ixx_slug_ft2", mass_slug),
                          iyy_slug_ft2=table.at("iyy_slug_ft2", mass_slug),
                          izz_slug_ft2=table.at("izz_slug_ft2", mass_slug))


def at_incidence(data: StageData, vehicle: SliceDataset, alpha_deg: float, beta_deg: float = 0.0) -> SliceDataset:
    """``vehicle`` (from :func:`slice_at`) flown at another incidence: aerodynamics and flight alpha, beta."""
    flight = dataclasses.replace(vehicle.flight, alpha_deg=float(alpha_deg), beta_deg=float(beta_deg))
    aero = aerodynamics_at(data.aero_table, flight.mach, np.radians(alpha_deg), np.radians(beta_deg))
    return dataclasses.replace(vehicle, flight=flight, aero=aero)


def _throttle_range(engine, room):
    low, high = engine.throttle_range
    return (1.0 - room, 1.0 + room) if low == high else (low, high)


def slice_at(data: StageData, time_s: float, *, alpha_deg: float | None = None,
             beta_deg: float = 0.0) -> SliceDataset:
    """The vehicle of ``data`` at trajectory time ``time_s`` as a :class:`~robustlv.data.SliceDataset`.

    Parameters
    ----------
    data : StageData
    time_s : float
        Clamped to the trajectory's time range.
    alpha_deg, beta_deg : float, optional
        Incidence to evaluate the aerodynamics at; alpha defaults to the trajectory's.

    Returns
    -------
    SliceDataset
        Named ``t<time>``; engine thrusts scaled to sum to the trajectory's thrust, throttle
        ranges widened by ``data.throttle_room`` where they are a point.
    """
    traj = data.trajectory
    t = float(np.clip(time_s, traj.time_s[0], traj.time_s[-1]))
    alpha = traj.at("alpha_deg", t) if alpha_deg is None else float(alpha_deg)
    gamma = traj.at("gamma_deg", t)
    flight = FlightCondition(time_s=t, mach=traj.at("mach", t), velocity_ft_s=traj.at("velocity_ft_s", t),
                             qbar_psf=traj.at("qbar_psf", t), altitude_ft=traj.at("altitude_ft", t),
                             alpha_deg=alpha, beta_deg=float(beta_deg),
                             theta_deg=float(np.clip(gamma + alpha, -90.0, 90.0)),
                             axial_accel_ft_s2=traj.at("axial_accel_ft_s2", t),
                             gravity_ft_s2=traj.at("gravity_ft_s2", t))
    engines = data.template.engines
    nominal = sum(e.thrust_lbf for e in engines)
    scale = traj.at("thrust_lbf", t) / nominal
    engines = tuple(dataclasses.replace(e, thrust_lbf=e.thrust_lbf * scale,
                                        throttle_range=_throttle_range(e, data.throttle_room)) for e in engines)
    return dataclasses.replace(
        data.template, name=f"t{t:g}", title=f"stage {data.stage} at t = {t:g} s (static analysis)",
        flight=flight, mass=mass_at(data.mass_table, traj.at("mass_slug", t)),
        aero=aerodynamics_at(data.aero_table, flight.mach, np.radians(alpha), np.radians(beta_deg)),
        engines=engines, slosh=(), flex=dataclasses.replace(data.template.flex, n_modes=0), flex_modes=())
