"""Engine thrust, flow rate, and the forces and moments of each gimballed engine and RCS jet (reference 6.8.1).

Each engine gives ``F = F_vac - p A_e`` (lbf) at ambient pressure ``p`` (the thrust equation of a
rocket nozzle, Sutton & Biblarz, *Rocket Propulsion Elements*, 9th ed., eq. 3-21, with the vacuum
thrust ``F_vac = mdot v_e + p_e A_e``) and burns ``mdot = F_vac / (Isp_vac g0)``. Its thrust acts at
the gimbal point along the nozzle axis turned by the gimbal angles: ``dy`` about body ``+y``, then
``dz`` about body ``+z`` (the sign convention of :mod:`robustlv.vehicle.effectors`)::

    d = (cos dy cos dz, cos dy sin dz, -sin dy),   F_i = T_i d_i,   M_i = (r_i - r_cg) x F_i

An RCS jet of thrust ``f_j`` along its force direction ``u_j`` at ``r_j`` gives ``f_j u_j`` and
``(r_j - r_cg) x f_j u_j``.
"""

import dataclasses

import numpy as np

from robustlv.casegen.atmosphere import G0_FT_S2
from robustlv.sim6dof.vectors import cross


@dataclasses.dataclass(frozen=True)
class EngineSet:
    """The engines of a stage.

    Attributes
    ----------
    positions_ft : numpy.ndarray
        ``n x 3`` gimbal points, vehicle frame.
    pitch_plane, yaw_plane : numpy.ndarray of int
        Per engine, the index of its ``dy`` (``dz``) gimbal plane in the actuator block, or -1
        for an engine that does not gimbal that way (the fixed centre engine of stage 1).
    vacuum_thrust_lbf, exit_area_ft2, isp_vacuum_s : float
        Per engine, all alike.
    """

    positions_ft: np.ndarray
    pitch_plane: np.ndarray
    yaw_plane: np.ndarray
    vacuum_thrust_lbf: float
    exit_area_ft2: float
    isp_vacuum_s: float

    @property
    def count(self):
        return len(self.positions_ft)

    @property
    def mass_flow_slug_s(self):
        """Flow of the whole stage ``n F_vac / (Isp_vac g0)`` (slug/s)."""
        return self.count * self.vacuum_thrust_lbf / (self.isp_vacuum_s * G0_FT_S2)

    def thrust_lbf(self, pressure_psf):
        """Thrust of one engine at ambient pressure (module docstring)."""
        return self.vacuum_thrust_lbf - pressure_psf * self.exit_area_ft2


def gimbal_angles(engines, deflections_rad):
    """``(dy, dz)`` per engine from the actuator block's plane angles (zero for a fixed plane)."""
    padded = np.append(deflections_rad, 0.0)
    return padded[engines.pitch_plane], padded[engines.yaw_plane]


def engine_loads(engines, thrust_lbf, dy, dz, cg_ft):
    """Total force (lbf) and moment about the CG (ft lbf) of the engines, and the unit thrust axes.

    ``thrust_lbf`` is the thrust of one engine; ``dy``, ``dz`` the gimbal angles per engine.
    """
    cy = np.cos(dy)
    axes = np.column_stack([cy * np.cos(dz), cy * np.sin(dz), -np.sin(dy)])
    forces = thrust_lbf * axes
    moments = cross(engines.positions_ft - cg_ft, forces)
    return forces.sum(axis=0), moments.sum(axis=0), axes


def jet_loads(positions_ft, directions, forces_lbf, cg_ft):
    """Force and moment about the CG of RCS jets firing ``forces_lbf`` (signed, along their directions)."""
    forces = forces_lbf[:, None] * directions
    return forces.sum(axis=0), cross(positions_ft - cg_ft, forces).sum(axis=0)
