"""The linear time-slice vehicle model: rigid body, aerodynamics, TVC, tail-wags-dog, slosh, flex, sensors, gust.

Frame: body axes x forward along the roll axis, y right, z down; locations in
the vehicle frame (ft, origin at the nose tip, x negative aft); ``r_P`` is the
vector from the CG to point P. The model is a perturbation about the slice's
flight condition, frozen in time (constant airspeed V, dynamic pressure Q,
thrust and axial acceleration A_x; no speed state, so no ``alpha V'/V`` term).
Trim force and moment coefficients (``cz0``...) only set the trim and do not
enter the perturbation equations.

Equations (all in body axes, linear):

* Forces F and moments M about the CG (aerodynamic, engine, RCS, slosh,
  tail-wags-dog) are summed per unit state and input. Aerodynamic moments
  about the moment reference centre are transferred to the CG with
  ``M_cg = M_mrc + (r_mrc x F_aero)``.
* Rotation: ``J w_dot = M`` with the full inertia tensor J (products included),
  ``w = (p, q, r)``; attitudes ``phi_dot = p``, ``theta_dot = q``, ``psi_dot = r``
  are small rotations from the reference attitude.
* Translation: ``alpha_dot = F_z / (m V) + q - beta_0 p - (g sin theta_0 / V) theta`` and
  ``beta_dot = F_y / (m V) - r + alpha_0 p + (g sin theta_0 / V) psi + (g cos theta_0 / V) phi``,
  the last terms being the body components of gravity after a small rotation
  from the reference attitude ``theta_0`` above the horizontal. With slosh
  (internal or external), m is the vehicle mass minus the sloshing masses and
  the inertia and CG are the dataset's (the Flixan convention).
* Aerodynamics: ``F_z = Q S C_z_alpha (alpha - alpha_w)``, ``F_y = Q S C_y_beta (beta - beta_w)``,
  moments ``Q S L [C_m_alpha (alpha - alpha_w) + C_mq q L/(2V)]`` and alike in yaw and roll.
  The ``gust`` input is the wind (air) velocity v_w along ``dataset.gust.direction()``
  ``d``; ``alpha_w = d_z v_w / V`` and ``beta_w = d_y v_w / V`` are the incidences it
  induces, so a wind toward ``+z`` lowers the aerodynamic incidence until the
  vehicle drifts with it (``alpha -> alpha_w``).
* Engines: see :mod:`robustlv.vehicle.effectors` for the gimbal signs (positive
  ``dy`` rotates the nozzle about ``+y``: force along ``-z``, nose-down moment;
  positive ``dz`` about ``+z``: force along ``+y``, nose-left moment). The thrust
  of every engine follows the local structural rotation ``sigma eta`` at its
  gimbal (force ``T (sigma eta x d0)``) and its line of action moves with the
  local deflection ``phi eta`` (moment ``phi eta x T d0``).
* Slosh (reference section 5.1): per tank, masses displaced ``y_s``, ``z_s`` from
  the tank centreline obey ``z_s'' + 2 zeta w_s z_s' + w_s^2 z_s = -a_z`` with
  ``w_s = w_1g sqrt(A_x / g)`` and ``a_z`` the specific force (acceleration minus
  gravity) of the tank at the slosh point, including rotation and flex. On the
  vehicle they put ``F = m_s (w_s^2 z_s + 2 zeta w_s z_s')`` at the slosh point
  and the couples ``M_y = -m_s A_x z_s``, ``M_z = +m_s A_x y_s`` of the displaced
  mass under axial acceleration.
* Flex (modal coordinates): ``eta'' + 2 zeta w eta' + w^2 eta = (1/m_g) sum_P (phi_P . F_P + sigma_P . C_P)``
  over the engine, RCS and slosh points and the gust point (the gust's
  aerodynamic force).
* Sensors: attitudes and rates at the IMU add the mode slopes
  (``theta_imu = theta + sigma_y(imu) eta``); accelerometers read the specific force
  ``F / m + w_dot x r + phi eta''`` along ``+y`` (``acc_y``) and ``+z`` (``acc_z``);
  ``qalpha = Q (alpha - alpha_w)`` and ``qbeta = Q (beta - beta_w)`` (psf rad).
* Tail-wags-dog (``twd=True``): inputs ``ddy_<i>``, ``ddz_<i>`` add the nozzle's
  inertial reaction (:func:`robustlv.vehicle.effectors.tail_wags_dog_loads`);
  outputs ``torque_y_<i>``, ``torque_z_<i>`` give the torque the vehicle's motion
  puts on the nozzle about its gimbal axis ``e``:
  ``-I_e e . (w_dot + sigma eta'') + m_e l_e e . (d0 x f_g) + m_e l_e delta e . ((e x d0) x A_x x)``
  with ``f_g`` the specific force at the gimbal; positive torque accelerates
  positive ``delta``.
* External slosh (reference section 5.3): no slosh states; inputs
  ``fslosh_<name>_y``, ``fslosh_<name>_z`` (lbf, force of the slosh mass on the
  tank at the slosh point) and ``mslosh_<name>_y``, ``mslosh_<name>_z`` (ft lbf,
  couples about body y and z from the displaced mass under axial acceleration,
  Flixan's ``My``, ``Nz``); outputs ``aslosh_<name>_y``, ``aslosh_<name>_z`` (ft/s^2,
  specific force of the tank at the slosh point).
"""

from __future__ import annotations

import control
import numpy as np

from robustlv.data.slice import SliceDataset, mode_point
from robustlv.data.vehicle import FlexMode, FlightCondition, SloshMass
from robustlv.errors import DatasetError
from robustlv.vehicle.effectors import (
    E_X,
    E_Y,
    E_Z,
    cross3,
    cross_rows,
    gimbal_loads,
    gimbal_planes,
    nozzle_axis,
    rcs_loads,
    tail_wags_dog_loads,
    throttle_loads,
)
from robustlv.vehicle.errors import check_model_inputs

RIGID_STATES = ("phi", "p", "theta", "q", "alpha", "psi", "r", "beta")


def _skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


STANDARD_GRAVITY_FT_S2 = 9.80665 / 0.3048
"""``g0``, the "1 g" of a tank's slosh frequency (ISO 80000-3 standard gravity, 32.174 ft/s^2)."""


def slosh_frequency_at(tank: SloshMass, flight: FlightCondition) -> float:
    """Slosh frequency at the slice's axial acceleration: ``w_s = w_1g sqrt(A_x / g0)`` (rad/s).

    The pendulum analogue of the first slosh mode has ``w^2 = A_x / L`` whatever the local gravity (Abramson,
    NASA SP-106, 1966, ch. 6), and ``w_1g`` is its frequency at one standard g (``robustlv.casegen.slosh``
    writes ``L = g0 / w_1g^2``). Scaling by the local gravity instead would raise the stage-2 slosh
    frequencies by ``sqrt(g0 / g)``: 3 % at 100 nmi.
    """
    return tank.frequency_1g_rad_s * np.sqrt(flight.axial_accel_ft_s2 / STANDARD_GRAVITY_FT_S2)


def model_modes(dataset: SliceDataset, flex: bool = True, n_modes: int | None = None) -> tuple[FlexMode, ...]:
    """The flex modes a model uses: the dataset's used modes, optionally only the first ``n_modes``."""
    if not flex:
        return ()
    modes = dataset.used_flex_modes
    if n_modes is None:
        return modes
    if not 0 <= n_modes <= len(modes):
        raise DatasetError(dataset.source, "flex.n_modes", f"a request for {n_modes} modes",
                           f"between 0 and the {len(modes)} modes the slice uses")
    return modes[:n_modes]


def model_loads(dataset: SliceDataset, twd: bool):
    """The effector loads of :func:`build_model`, in the order of its inputs: gimbals, tail-wags-dog (with
    ``twd``), throttles, RCS jets (:mod:`robustlv.vehicle.effectors`)."""
    return (gimbal_loads(dataset) + (tail_wags_dog_loads(dataset) if twd else []) + throttle_loads(dataset)
            + rcs_loads(dataset))


def _names(modes, internal, external, loads):
    states = list(RIGID_STATES)
    for t in internal:
        states += [f"slosh_{t.name}_y", f"slosh_{t.name}_ydot", f"slosh_{t.name}_z", f"slosh_{t.name}_zdot"]
    for m in modes:
        states += [f"eta_{m.number}", f"eta_{m.number}_dot"]
    inputs = [ld.name for ld in loads] + ["gust"]
    for t in external:
        inputs += [f"fslosh_{t.name}_y", f"fslosh_{t.name}_z", f"mslosh_{t.name}_y", f"mslosh_{t.name}_z"]
    outputs = list(RIGID_STATES) + ["phi_imu", "theta_imu", "psi_imu", "p_imu", "q_imu", "r_imu",
                                    "acc_y", "acc_z", "qalpha", "qbeta"]
    for t in external:
        outputs += [f"aslosh_{t.name}_y", f"aslosh_{t.name}_z"]
    outputs += [ld.name.replace("dd", "torque_", 1) for ld in loads if ld.name.startswith("dd")]
    return states, inputs, outputs


def signal_names(dataset: SliceDataset, *, slosh: bool = True, flex: bool = True, twd: bool = False,
                 n_modes: int | None = None, external_slosh: bool = False) -> tuple[list[str], list[str], list[str]]:
    """States, inputs and outputs of :func:`build_model` with the same switches, in its order."""
    internal = dataset.slosh if slosh and not external_slosh else ()
    external = dataset.slosh if external_slosh else ()
    return _names(model_modes(dataset, flex, n_modes), internal, external, model_loads(dataset, twd))


def build_model(dataset: SliceDataset, *, slosh: bool = True, flex: bool = True, twd: bool = False,
                n_modes: int | None = None, external_slosh: bool = False) -> control.StateSpace:
    """Linear vehicle model of one time slice as a named continuous ``control.StateSpace``.

    Solves the perturbation equations of the module docstring,
    ``x_dot = A x + B u``, ``y = C x + D u``.

    Parameters
    ----------
    dataset : SliceDataset
        The time slice.
    slosh : bool
        Include the slosh states ``slosh_<tank>_y``, ``_ydot``, ``_z``, ``_zdot``.
    flex : bool
        Include the flex states ``eta_<n>``, ``eta_<n>_dot`` of ``dataset.used_flex_modes``.
    twd : bool
        Tail-wags-dog: gimbal-acceleration inputs ``ddy_<i>``, ``ddz_<i>`` and
        load-torque outputs ``torque_y_<i>``, ``torque_z_<i>``.
    n_modes : int, optional
        Use only the first ``n_modes`` of the used flex modes.
    external_slosh : bool
        No slosh states; slosh force/couple inputs and tank-acceleration outputs instead
        (whatever ``slosh`` says).

    Returns
    -------
    control.StateSpace
        States, inputs and outputs named as :func:`signal_names` lists them.

    Raises
    ------
    robustlv.errors.DatasetError
        For a slice the equations cannot use (see :func:`robustlv.vehicle.errors.check_model_inputs`).
    """
    modes = model_modes(dataset, flex, n_modes)
    tanks = dataset.slosh if (slosh or external_slosh) else ()
    check_model_inputs(dataset, slosh=bool(tanks), modes=modes)
    loads = model_loads(dataset, twd)
    states, inputs, outputs = _names(modes, dataset.slosh if slosh and not external_slosh else (),
                                     dataset.slosh if external_slosh else (), loads)
    ns, n = len(states), len(states) + len(inputs)
    col = {name: i for i, name in enumerate(states + inputs)}
    flight, mass, aero = dataset.flight, dataset.mass, dataset.aero
    cg = np.asarray(mass.cg_ft, float)
    V, Q, ax, g = flight.velocity_ft_s, flight.qbar_psf, flight.axial_accel_ft_s2, flight.gravity_ft_s2
    nm = len(modes)
    # per location: (shapes, slopes), each n_modes x 3
    names = set().union(*(m.points for m in modes)) if modes else set()
    points = {}
    for name in names:
        shapes, slopes = zip(*(mode_point(m, name) for m in modes))
        points[name] = (np.array(shapes).reshape(nm, 3), np.array(slopes).reshape(nm, 3))
    force, moment, gen = np.zeros((3, n)), np.zeros((3, n)), np.zeros((nm, n))

    def unit(name):
        row = np.zeros(n)
        row[col[name]] = 1.0
        return row

    def point_load(point, position, f, c, coeff):
        """Add force f at ``position`` and couple c, times ``coeff``: a column index, or a row over states and
        inputs."""
        m = cross3(np.asarray(position, float) - cg, f) + c
        q = points[point][0] @ f + points[point][1] @ c if nm else np.zeros(0)
        if isinstance(coeff, int):
            force[:, coeff] += f
            moment[:, coeff] += m
            gen[:, coeff] += q
        else:
            force[:] += np.outer(f, coeff)
            moment[:] += np.outer(m, coeff)
            gen[:] += np.outer(q, coeff)

    # aerodynamics, with the gust as the incidence it induces
    gust = dataset.gust.direction()
    qs, qsl, damp = Q * aero.ref_area_ft2, Q * aero.ref_area_ft2 * aero.ref_length_ft, aero.ref_length_ft / (2 * V)
    alpha_t = unit("alpha") - gust[2] / V * unit("gust")
    beta_t = unit("beta") - gust[1] / V * unit("gust")
    f_aero = np.outer(E_Z, qs * aero.cz_alpha_per_rad * alpha_t) + np.outer(E_Y, qs * aero.cy_beta_per_rad * beta_t)
    m_mrc = (np.outer(E_X, qsl * (aero.cl_beta_per_rad * beta_t + aero.clp_per_rad * damp * unit("p")))
             + np.outer(E_Y, qsl * (aero.cm_alpha_per_rad * alpha_t + aero.cmq_per_rad * damp * unit("q")))
             + np.outer(E_Z, qsl * (aero.cn_beta_per_rad * beta_t + aero.cnr_per_rad * damp * unit("r"))))
    force += f_aero
    moment += m_mrc + _skew(np.asarray(aero.mrc_ft, float) - cg) @ f_aero
    f_gust = qs * np.array([0.0, aero.cy_beta_per_rad * -gust[1] / V, aero.cz_alpha_per_rad * -gust[2] / V])
    if nm:
        gen += np.outer(points["gust"][0] @ f_gust, unit("gust"))

    # effectors, one column each: the loads of point_load at once
    if loads:
        columns = [col[ld.name] for ld in loads]
        forces, couples = np.array([ld.force for ld in loads]), np.array([ld.couple for ld in loads])
        force[:, columns] += forces.T
        moment[:, columns] += (cross_rows(np.array([ld.position_ft for ld in loads]) - cg, forces) + couples).T
        if nm:
            gen[:, columns] += np.array([points[ld.point][0] @ ld.force + points[ld.point][1] @ ld.couple
                                         for ld in loads]).T
    # thrust following the structure at the gimbal: mode k rotates the thrust by its slope (force
    # slope_k x T at the gimbal) and moves its line of action by its shape (couple shape_k x T)
    etas = [col[f"eta_{mode.number}"] for mode in modes]
    for engine in dataset.engines if nm else ():
        thrust = engine.thrust_lbf * nozzle_axis(engine)
        shapes, slopes = points[engine.name]
        f = cross_rows(slopes, thrust)
        force[:, etas] += f.T
        moment[:, etas] += (cross_rows(np.asarray(engine.position_ft, float) - cg, f)
                            + cross_rows(shapes, thrust)).T
        gen[:, etas] += shapes @ f.T

    # slosh forces and couples on the tank
    slosh_rows = []
    for t in tanks:
        w = slosh_frequency_at(t, flight)
        for axis, e, couple in (("y", E_Y, E_Z), ("z", E_Z, -E_Y)):
            if external_slosh:
                point_load(t.name, t.position_ft, e, np.zeros(3), col[f"fslosh_{t.name}_{axis}"])
                point_load(t.name, t.position_ft, np.zeros(3), E_Y if axis == "y" else E_Z,
                           col[f"mslosh_{t.name}_{axis}"])
            else:
                pos, vel = unit(f"slosh_{t.name}_{axis}"), unit(f"slosh_{t.name}_{axis}dot")
                spring = t.mass_slug * (w ** 2 * pos + 2 * t.damping * w * vel)
                point_load(t.name, t.position_ft, e, np.zeros(3), spring)
                point_load(t.name, t.position_ft, np.zeros(3), couple, t.mass_slug * ax * pos)
                slosh_rows.append((t, axis, w, pos, vel))

    # accelerations
    rigid_mass = mass.mass_slug - sum(t.mass_slug for t in tanks)
    wdot = np.linalg.solve(mass.inertia_matrix(), moment)
    etadd = np.zeros((nm, n))
    for k, mode in enumerate(modes):
        w, z = mode.frequency_rad_s, mode.damping
        etadd[k] = (gen[k] / mode.generalized_mass_slug - w ** 2 * unit(f"eta_{mode.number}")
                    - 2 * z * w * unit(f"eta_{mode.number}_dot"))

    def specific_force(point, position):
        """Rows of the specific force at a point: F/m + w_dot x r + sum phi eta''."""
        f = force / rigid_mass - _skew(np.asarray(position, float) - cg) @ wdot
        return f + points[point][0].T @ etadd if nm else f

    def local_rotation(point, rows):
        """Rows of the rotation (or its rate or acceleration) at a point from the mode slopes."""
        return points[point][1].T @ rows if nm else np.zeros((3, n))

    alpha0, beta0 = np.radians(flight.alpha_deg), np.radians(flight.beta_deg)
    sth, cth = np.sin(np.radians(flight.theta_deg)), np.cos(np.radians(flight.theta_deg))
    deriv = {
        "phi": unit("p"), "theta": unit("q"), "psi": unit("r"),
        "p": wdot[0], "q": wdot[1], "r": wdot[2],
        "alpha": force[2] / (rigid_mass * V) + unit("q") - beta0 * unit("p") - g * sth / V * unit("theta"),
        "beta": (force[1] / (rigid_mass * V) - unit("r") + alpha0 * unit("p") + g * sth / V * unit("psi")
                 + g * cth / V * unit("phi")),
    }
    for t, axis, w, pos, vel in slosh_rows:
        tank_f = specific_force(t.name, t.position_ft)[1 if axis == "y" else 2]
        deriv[f"slosh_{t.name}_{axis}"] = vel
        deriv[f"slosh_{t.name}_{axis}dot"] = -w ** 2 * pos - 2 * t.damping * w * vel - tank_f
    for k, mode in enumerate(modes):
        deriv[f"eta_{mode.number}"] = unit(f"eta_{mode.number}_dot")
        deriv[f"eta_{mode.number}_dot"] = etadd[k]

    eta = np.array([unit(f"eta_{m.number}") for m in modes]).reshape(nm, n)
    etad = np.array([unit(f"eta_{m.number}_dot") for m in modes]).reshape(nm, n)
    att, rate = local_rotation("imu", eta), local_rotation("imu", etad)
    acc = specific_force("accelerometer", dataset.sensors.accelerometer_ft)
    out = {name: unit(name) for name in RIGID_STATES}
    out.update(phi_imu=unit("phi") + att[0], theta_imu=unit("theta") + att[1], psi_imu=unit("psi") + att[2],
               p_imu=unit("p") + rate[0], q_imu=unit("q") + rate[1], r_imu=unit("r") + rate[2],
               acc_y=acc[1], acc_z=acc[2], qalpha=Q * alpha_t, qbeta=Q * beta_t)
    for t in (tanks if external_slosh else ()):
        tank_f = specific_force(t.name, t.position_ft)
        out[f"aslosh_{t.name}_y"], out[f"aslosh_{t.name}_z"] = tank_f[1], tank_f[2]
    if twd:
        for i, engine in enumerate(dataset.tvc_engines, start=1):
            d0, ml = nozzle_axis(engine), engine.nozzle_mass_slug * engine.nozzle_cg_to_gimbal_ft
            f_g = specific_force(engine.name, engine.position_ft)
            spin = wdot + local_rotation(engine.name, etadd)
            for plane, e in gimbal_planes(engine):
                stiffness = ml * e @ cross3(cross3(e, d0), ax * E_X)
                out[f"torque_{plane}_{i}"] = (-engine.nozzle_inertia_slug_ft2 * e @ spin
                                              + ml * e @ (_skew(d0) @ f_g) + stiffness * unit(f"d{plane}_{i}"))

    xdot = np.array([deriv[s] for s in states])
    y = np.array([out[o] for o in outputs])
    return control.ss(xdot[:, :ns], xdot[:, ns:], y[:, :ns], y[:, ns:], states=states, inputs=inputs,
                      outputs=outputs, name=f"{dataset.name}_vehicle")
