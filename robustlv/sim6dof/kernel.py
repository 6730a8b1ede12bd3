"""The compiled right-hand side of the 6-DOF flight (numba): the equations of :func:`robustlv.sim6dof.flight.rates`
in one function over arrays, for the speed the whole flight needs (50x real time on one core).

Pure Python pays microseconds per small-array operation and the right-hand side has hundreds of
them: about 1 ms per evaluation, 200 s for a 500 s flight at four evaluations per 10 ms step.
Compiled, one evaluation costs a few microseconds. The kernel repeats, operation for operation, the
blocks the Python right-hand side calls (rigid body, J2 gravity, air data, engine and jet loads,
aero tables, :func:`robustlv.sim.pendulum.pendulum_dynamics`,
``robustlv.sim.gimbal.GimbalActuators.derivative``); ``tests/test_sim6dof_kernel.py`` checks it
against them side by side at states along a flight. The atmosphere is casegen's 1976 standard
atmosphere tabulated every ``ATMOSPHERE_STEP_FT`` (log-linear in pressure and density, linear in
the speed of sound), not a second model.
"""

import math

import numpy as np
from numba import njit

from robustlv.casegen.atmosphere import standard_atmosphere

ATMOSPHERE_STEP_FT = 100.0
SLOSH_PASSES = 3
ATMOSPHERE_RANGE_FT = (-4000.0, 1500000.0)
AUX = ("acc_y", "acc_z", "wdot_x", "wdot_y", "wdot_z", "f_x", "f_y", "f_z", "latitude", "longitude", "height",
       "alpha", "beta", "qbar", "mach", "airspeed", "thrust")


def atmosphere_table():
    """``(h0, dh, log p, log rho, a)`` of ``robustlv.casegen.atmosphere.standard_atmosphere`` on the grid."""
    h = np.arange(ATMOSPHERE_RANGE_FT[0], ATMOSPHERE_RANGE_FT[1] + ATMOSPHERE_STEP_FT, ATMOSPHERE_STEP_FT)
    air = [standard_atmosphere(v) for v in h]
    return (float(h[0]), ATMOSPHERE_STEP_FT, np.log([a.pressure_psf for a in air]),
            np.log([a.density_slug_ft3 for a in air]), np.array([a.speed_of_sound_ft_s for a in air]))


@njit(cache=True)
def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


@njit(cache=True)
def _bracket(grid, x):
    n = grid.shape[0]
    k = np.searchsorted(grid, x) - 1
    k = min(max(k, 0), n - 2)
    w = (x - grid[k]) / (grid[k + 1] - grid[k])
    return k, min(max(w, 0.0), 1.0)


@njit(cache=True)
def _geodetic(a, f, r):
    e2 = f * (2.0 - f)
    x, y, z = r[0], r[1], r[2]
    p = math.hypot(x, y)
    b = a * (1.0 - f)
    ep2 = (a * a - b * b) / (b * b)
    theta = math.atan2(z * a, p * b)
    lat = math.atan2(z + ep2 * b * math.sin(theta) ** 3, p - e2 * a * math.cos(theta) ** 3)
    for _ in range(2):
        n = a / math.sqrt(1.0 - e2 * math.sin(lat) ** 2)
        lat = math.atan2(z + e2 * n * math.sin(lat), p)
    s = math.sin(lat)
    n = a / math.sqrt(1.0 - e2 * s * s)
    c = math.cos(lat)
    height = p / c - n if abs(c) > 1e-9 else abs(z) - n * (1.0 - e2)
    return lat, math.atan2(y, x), height


@njit(cache=True)
def derivative(t, x, earth, atmosphere, wind, gust, mass, engines, aero, jets, act, damping, accelerometer,
               slosh_min):
    """State derivative and the ``AUX`` signals (see the module docstring; tuples as packed by
    :func:`robustlv.sim6dof.flight.kernel_inputs`)."""
    a_eq, flat, gm, omega_z, j2 = earth
    h0, dh, logp, logrho, sound = atmosphere
    peak_speed, peak_alt, band, toward = wind
    m_grid, cg_grid, ixx_grid, iyy_grid, s_mass, s_len, s_hinge = mass
    positions, pitch_plane, yaw_plane, f_vac, exit_area, mdot, burning = engines
    a_mach, a_alpha, a_beta, a_table, a_cmq, area, length_ref, mrc = aero
    jet_pos, jet_dir, jet_force = jets
    k_loop, arm, stiff, inertia_e, damp_e, dmax, rmax, fdyn, stuck, direction, noise, cmd, tload = act
    n_t = s_mass.shape[0]
    n_p = cmd.shape[0]
    out = np.empty_like(x)
    aux = np.zeros(len(AUX))
    r = x[0:3]
    v = x[3:6]
    q0, q1, q2, q3 = x[6], x[7], x[8], x[9]
    w = x[10:13]
    m = x[13]
    c = np.array([[1 - 2 * (q2 * q2 + q3 * q3), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
                  [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1 * q1 + q3 * q3), 2 * (q2 * q3 - q0 * q1)],
                  [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1 * q1 + q2 * q2)]])
    lat, lon, height = _geodetic(a_eq, flat, r)
    hh = min(max(height, h0), h0 + dh * (logp.shape[0] - 1) - 1e-6)
    ka = int((hh - h0) / dh)
    ka = min(ka, logp.shape[0] - 2)
    wa = (hh - h0) / dh - ka
    pressure = math.exp(logp[ka] + wa * (logp[ka + 1] - logp[ka]))
    density = math.exp(logrho[ka] + wa * (logrho[ka + 1] - logrho[ka]))
    speed_sound = sound[ka] + wa * (sound[ka + 1] - sound[ka])
    # shear wind (winds.shear_speed_ft_s) in the local east-north plane
    top = peak_alt + band
    if height <= 0.0 or height >= top + band:
        ws = 0.0
    elif height < peak_alt:
        ws = peak_speed * height / peak_alt
    elif height <= top:
        ws = peak_speed
    else:
        ws = peak_speed * (top + band - height) / band
    sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    east = np.array([-so, co, 0.0])
    north = np.array([-sl * co, -sl * so, cl])
    wind_v = ws * math.sin(toward) * east + ws * math.cos(toward) * north
    v_body = c.T @ (v - wind_v) - gust
    vx, vy, vz = v_body[0], v_body[1], v_body[2]
    airspeed = math.sqrt(vx * vx + vy * vy + vz * vz)
    if airspeed < 1e-6:
        alpha = beta = qbar = mach = 0.0
    else:
        alpha = math.atan2(vz, vx)
        beta = math.asin(max(-1.0, min(1.0, vy / airspeed)))
        qbar = 0.5 * density * airspeed * airspeed
        mach = airspeed / speed_sound
    # mass schedule
    km, wm = _bracket(m_grid, m)
    wm = (m - m_grid[km]) / (m_grid[km + 1] - m_grid[km])
    dm = m_grid[km + 1] - m_grid[km]
    cg_x = cg_grid[km] + wm * (cg_grid[km + 1] - cg_grid[km])
    ixx = ixx_grid[km] + wm * (ixx_grid[km + 1] - ixx_grid[km])
    iyy = iyy_grid[km] + wm * (iyy_grid[km + 1] - iyy_grid[km])
    diyy = (iyy_grid[km + 1] - iyy_grid[km]) / dm
    dixx = (ixx_grid[km + 1] - ixx_grid[km]) / dm
    cg = np.array([cg_x, 0.0, 0.0])
    thrust = f_vac - pressure * exit_area if burning else 0.0
    mass_rate = -mdot if burning else 0.0
    force = np.zeros(3)
    moment = np.zeros(3)
    n_e = positions.shape[0]
    axes = np.zeros((n_e, 3))
    for i in range(n_e):
        dy = x[14 + 4 * n_t + 3 * pitch_plane[i] + 1] if pitch_plane[i] >= 0 else 0.0
        dz = x[14 + 4 * n_t + 3 * yaw_plane[i] + 1] if yaw_plane[i] >= 0 else 0.0
        cy = math.cos(dy)
        axes[i, 0], axes[i, 1], axes[i, 2] = cy * math.cos(dz), cy * math.sin(dz), -math.sin(dy)
        fi = thrust * axes[i]
        force += fi
        moment += _cross(positions[i] - cg, fi)
    omega = np.array([0.0, 0.0, omega_z])
    if qbar > 1e-6:
        w_air = w - c.T @ omega
        i, wi = _bracket(a_mach, mach)
        j, wj = _bracket(a_alpha, alpha)
        k, wk = _bracket(a_beta, beta)
        cube = a_table[i:i + 2, j:j + 2, k:k + 2]
        face = cube[0] + wi * (cube[1] - cube[0])
        edge = face[0] + wj * (face[1] - face[0])
        coef = edge[0] + wk * (edge[1] - edge[0])
        qs = qbar * area
        kc, wc = _bracket(a_mach, mach)
        cmq = a_cmq[kc] + wc * (a_cmq[kc + 1] - a_cmq[kc])
        damping_q = cmq * length_ref / (2.0 * max(airspeed, 1.0))
        fa = qs * np.array([-coef[0], coef[1], coef[2]])
        ma = qs * length_ref * np.array([coef[3], coef[4] + damping_q * w_air[1], coef[5] + damping_q * w_air[2]])
        force += fa
        moment += ma + _cross(mrc - cg, fa)
    for jj in range(jet_pos.shape[0]):
        if jet_force[jj] != 0.0:
            fj = jet_force[jj] * jet_dir[jj]
            force += fj
            moment += _cross(jet_pos[jj] - cg, fj)
    inertia_diag = np.array([ixx, iyy, iyy])
    inertia_rate = np.array([dixx, diyy, diyy]) * mass_rate
    gyro = _cross(w, inertia_diag * w) + inertia_rate * w
    wdot0 = (moment - gyro) / inertia_diag
    specific = force / m
    ms_k = np.empty(n_t)
    ls_k = np.empty(n_t)
    d_k = np.empty(n_t)
    for kt in range(n_t):
        ms_k[kt] = s_mass[kt, km] + wm * (s_mass[kt, km + 1] - s_mass[kt, km])
        ls_k[kt] = s_len[kt, km] + wm * (s_len[kt, km + 1] - s_len[kt, km])
        d_k[kt] = s_hinge[kt, km] + wm * (s_hinge[kt, km + 1] - s_hinge[kt, km]) - cg_x
    moving = ms_k.sum()
    acc_body = specific
    wdot_est = wdot0
    slosh_force = np.zeros(3)
    slosh_moment = np.zeros(3)
    for _ in range(SLOSH_PASSES):
        slosh_force = np.zeros(3)
        slosh_moment = np.zeros(3)
        for kt in range(n_t):
            ls = ls_k[kt]
            d = np.array([d_k[kt], 0.0, 0.0])
            a_pivot = acc_body + _cross(wdot_est, d) + _cross(w, _cross(w, d))
            base = 14 + 4 * kt
            y, z, ydot, zdot = x[base], x[base + 1], x[base + 2], x[base + 3]
            if a_pivot[0] < slosh_min:
                xs = -math.sqrt(max(ls * ls - y * y - z * z, 0.0))
                reaction = -a_pivot
                out[base], out[base + 1], out[base + 2], out[base + 3] = 0.0, 0.0, 0.0, 0.0
            else:
                fr = 2.0 * damping[kt] * math.sqrt(max(a_pivot[0], 0.0) / ls)
                l2 = ls * ls
                depth2 = l2 - y * y - z * z
                xs = -math.sqrt(max(depth2, 1e-12))
                xdot = -(y * ydot + z * zdot) / xs
                rel = np.array([xs, y, z])
                a_mass = (a_pivot + _cross(wdot_est, rel) + _cross(w, _cross(w, rel))
                          + 2.0 * _cross(w, np.array([xdot, ydot, zdot])))
                lam = (xs * a_mass[0] + y * a_mass[1] + z * a_mass[2] - xdot * xdot - ydot * ydot
                       - zdot * zdot) / l2
                reaction = np.array([fr * xdot - lam * xs, fr * ydot - lam * y, fr * zdot - lam * z])
                acc = -reaction - a_mass
                out[base], out[base + 1], out[base + 2], out[base + 3] = ydot, zdot, acc[1], acc[2]
            fs = ms_k[kt] * reaction
            slosh_force += fs
            slosh_moment += _cross(d + np.array([xs, y, z]), fs)
        acc_body = (force + slosh_force) / (m - moving)
        wdot_est = (moment + slosh_moment - gyro) / inertia_diag
    total_force = force + slosh_force
    total_moment = moment + slosh_moment
    out[0:3] = v
    out[3:6] = c @ total_force / (m - moving) + _gravity(a_eq, gm, j2, r) - 2.0 * _cross(omega, v) \
        - _cross(omega, _cross(omega, r))
    wr = w - c.T @ omega
    p_, r_, s_ = wr[0], wr[1], wr[2]
    out[6] = 0.5 * (-q1 * p_ - q2 * r_ - q3 * s_)
    out[7] = 0.5 * (q0 * p_ + q2 * s_ - q3 * r_)
    out[8] = 0.5 * (q0 * r_ - q1 * s_ + q3 * p_)
    out[9] = 0.5 * (q0 * s_ + q1 * r_ - q2 * p_)
    wdot = (total_moment - gyro) / inertia_diag
    out[10:13] = wdot
    out[13] = mass_rate
    base = 14 + 4 * n_t
    for kp in range(n_p):
        stroke, delta, rate = x[base + 3 * kp], x[base + 3 * kp + 1], x[base + 3 * kp + 2]
        command = min(max(cmd[kp] + noise[kp], -dmax[kp]), dmax[kp])
        limit = arm[kp] * rmax[kp]
        stroke_rate = min(max(k_loop[kp] * (arm[kp] * command - stroke), -limit), limit)
        torque = stiff[kp] * (stroke / arm[kp] - delta) + damp_e[kp] * (stroke_rate / arm[kp] - rate) + tload[kp]
        out[base + 3 * kp] = stroke_rate
        out[base + 3 * kp + 1] = 0.0 if stuck[kp] else rate
        out[base + 3 * kp + 2] = 0.0 if stuck[kp] else (torque - fdyn[kp] * direction[kp]) / inertia_e[kp]
    specific_total = total_force / m
    ra = accelerometer - cg
    acc_sensor = specific_total + _cross(wdot, ra) + _cross(w, _cross(w, ra))
    aux[0], aux[1] = acc_sensor[1], acc_sensor[2]
    aux[2:5] = wdot
    aux[5:8] = specific_total
    aux[8], aux[9], aux[10] = lat, lon, height
    aux[11], aux[12], aux[13], aux[14], aux[15], aux[16] = alpha, beta, qbar, mach, airspeed, thrust
    return out, aux


@njit(cache=True)
def _gravity(a_eq, gm, j2, r):
    x, y, z = r[0], r[1], r[2]
    r2 = x * x + y * y + z * z
    rn = math.sqrt(r2)
    k = 1.5 * j2 * a_eq * a_eq / r2
    zz = 5.0 * z * z / r2
    mu_r3 = gm / (r2 * rn)
    return np.array([-mu_r3 * x * (1.0 + k * (1.0 - zz)), -mu_r3 * y * (1.0 + k * (1.0 - zz)),
                     -mu_r3 * z * (1.0 + k * (3.0 - zz))])


@njit(cache=True)
def rk4_step(t, x, dt, earth, atmosphere, wind, gust, mass, engines, aero, jets, act, damping, accelerometer,
             slosh_min):
    """One RK4 step with the inputs held; returns the new state (quaternion renormalised) and the AUX at ``t``."""
    k1, aux = derivative(t, x, earth, atmosphere, wind, gust, mass, engines, aero, jets, act, damping,
                         accelerometer, slosh_min)
    k2, _ = derivative(t + 0.5 * dt, x + 0.5 * dt * k1, earth, atmosphere, wind, gust, mass, engines, aero, jets,
                       act, damping, accelerometer, slosh_min)
    k3, _ = derivative(t + 0.5 * dt, x + 0.5 * dt * k2, earth, atmosphere, wind, gust, mass, engines, aero, jets,
                       act, damping, accelerometer, slosh_min)
    k4, _ = derivative(t + dt, x + dt * k3, earth, atmosphere, wind, gust, mass, engines, aero, jets, act, damping,
                       accelerometer, slosh_min)
    out = x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    norm = math.sqrt(out[6] ** 2 + out[7] ** 2 + out[8] ** 2 + out[9] ** 2)
    out[6:10] = out[6:10] / norm
    return out, aux


@njit(cache=True)
def load_torques(x, aux, n_tanks, positions, pitch_plane, yaw_plane, plane_engine, plane_axis, cg_x, nozzle_mass,
                 nozzle_arm, nozzle_inertia):
    """Load torque per gimbal plane, ``-I_e e . w' + m_e l_e e . (d x f_g)``
    (:func:`robustlv.sim6dof.flight.load_torques`) from the AUX's angular acceleration and specific force."""
    wdot = aux[2:5]
    specific = aux[5:8]
    base = 14 + 4 * n_tanks
    out = np.empty(plane_engine.shape[0])
    for kp in range(plane_engine.shape[0]):
        i = plane_engine[kp]
        dy = x[base + 3 * pitch_plane[i] + 1] if pitch_plane[i] >= 0 else 0.0
        dz = x[base + 3 * yaw_plane[i] + 1] if yaw_plane[i] >= 0 else 0.0
        cy = math.cos(dy)
        d = np.array([cy * math.cos(dz), cy * math.sin(dz), -math.sin(dy)])
        arm = positions[i] - np.array([cg_x, 0.0, 0.0])
        f_gimbal = specific + _cross(wdot, arm)
        a = plane_axis[kp]
        out[kp] = -nozzle_inertia[kp] * wdot[a] + nozzle_mass[kp] * nozzle_arm[kp] * _cross(d, f_gimbal)[a]
    return out
