"""The spherical pendulum against the reference's equations 2 and 5 and its kinematics (section 5.2), and
against analytic results: small-angle frequency sqrt(A_x / l), conserved energy and angular momentum, decay."""

import control
import numpy as np
import pytest

from robustlv.data import load_case
from robustlv.sim import simulate, simulation_loop
from robustlv.sim.pendulum import (
    SphericalPendulum,
    pendulum_angles,
    pendulum_dynamics,
    pendulum_position,
    spherical_pendulums,
)

AX, LENGTH, MASS = 43.6, 3.0, 49.0


def _free(block):
    """A pivot with a constant specific force: a linear part that only closes the names (aslosh = 0)."""
    return control.ss(np.zeros((0, 0)), np.zeros((0, 4)), np.zeros((2, 0)), np.zeros((2, 4)),
                      inputs=list(block.outputs), outputs=list(block.inputs), name="pivot")


def _reference_accelerations(th, ph, thd, phd, a, c):
    """Reference section 5.2: theta'' (eq. 2), phi'' (eq. 5), then Ys''/l, Zs''/l (kinematics), with the pivot's
    lateral specific force resolved toward the mass (A_xi) and along the latitude (A_t) as the equations use them."""
    ax, ay, az = a
    a_xi = ay * np.cos(ph) - az * np.sin(ph)
    a_t = ay * np.sin(ph) + az * np.cos(ph)
    thdd = phd ** 2 * np.cos(th) * np.sin(th) - ax / LENGTH * np.sin(th) - a_xi / LENGTH * np.cos(th) - c * thd
    phdd = -2 * thd * phd * np.cos(th) / np.sin(th) + a_t / (LENGTH * np.sin(th)) - c * phd
    ydd = (thdd * np.cos(th) * np.cos(ph) - phdd * np.sin(th) * np.sin(ph) - (thd ** 2 + phd ** 2) * np.sin(th)
           * np.cos(ph) - 2 * thd * phd * np.cos(th) * np.sin(ph))
    zdd = (-thdd * np.cos(th) * np.sin(ph) - phdd * np.sin(th) * np.cos(ph) + (thd ** 2 + phd ** 2) * np.sin(th)
           * np.sin(ph) - 2 * thd * phd * np.cos(th) * np.cos(ph))
    return LENGTH * ydd, LENGTH * zdd


def test_cartesian_form_is_reference_equations_2_and_5():
    """Source: reference section 5.2, equations 2 and 5 and the slosh-mass accelerations, at random states;
    the force on the vehicle is -m (Ys'' + A_y) (reference: mass x inertial acceleration)."""
    rng = np.random.default_rng(5)
    for _ in range(20):
        th, ph = rng.uniform(0.05, 1.2), rng.uniform(-np.pi, np.pi)
        thd, phd = rng.normal(0, 2), rng.normal(0, 4)
        a = (AX, rng.normal(0, 5), rng.normal(0, 5))
        c = rng.uniform(0, 0.5)
        _, acc, reaction = pendulum_dynamics(LENGTH, c, pendulum_position(LENGTH, th, ph, thd, phd), a)
        ydd, zdd = _reference_accelerations(th, ph, thd, phd, a, c)
        assert acc[1:] == pytest.approx([ydd, zdd], rel=1e-9, abs=1e-9)
        assert reaction[1:] == pytest.approx([-(ydd + a[1]), -(zdd + a[2])], rel=1e-9, abs=1e-9)


def test_angles_invert_the_kinematics():
    """Source: reference 5.2 kinematics (Ys = l sin theta cos phi, Zs = -l sin theta sin phi) inverted."""
    state = pendulum_position(LENGTH, 0.4, 2.0, 0.3, -1.5)
    assert np.array(pendulum_angles(LENGTH, *state), float) == pytest.approx([0.4, 2.0, 0.3, -1.5], rel=1e-12)


def test_small_angle_frequency_is_sqrt_a_over_l():
    """Source: reference eq. 3, w^2 = A_x / l (analytic); period from the zero crossings of a 0.5 deg swing."""
    block = SphericalPendulum("LOX", MASS, LENGTH, 0.0, AX, (np.radians(0.5), 0.0, 0.0, 0.0))
    t = np.linspace(0.0, 10.0, 4001)
    y = simulate(_free(block), t, blocks=[block])["pendulum_LOX_y"]
    crossings = t[:-1] - y[:-1] * (t[1:] - t[:-1]) / (y[1:] - y[:-1])
    crossings = crossings[np.sign(y[:-1]) != np.sign(y[1:])]
    period = 2.0 * np.mean(np.diff(crossings))
    assert period == pytest.approx(2 * np.pi * np.sqrt(LENGTH / AX), rel=1e-4)


def test_energy_and_spin_momentum_conserved_without_damping():
    """Source: analytic invariants of the undamped spherical pendulum under a constant axial specific force:
    energy |r'|^2 / 2 + A_x x and angular momentum about the tank axis y z' - z y'; 30 deg, 200 deg/s spin."""
    block = SphericalPendulum("LOX", MASS, LENGTH, 0.0, AX, (np.radians(30.0), 0.3, 0.0, np.radians(200.0)))
    t = np.linspace(0.0, 10.0, 2001)
    h = simulate(_free(block), t, blocks=[block])
    y, z, yd, zd = (h[s] for s in block.states)
    x = -np.sqrt(LENGTH ** 2 - y ** 2 - z ** 2)
    xd = -(y * yd + z * zd) / x
    energy = 0.5 * (xd ** 2 + yd ** 2 + zd ** 2) + AX * x
    momentum = y * zd - z * yd
    assert np.ptp(energy) < 1e-7 * abs(energy[0])
    assert np.ptp(momentum) < 1e-7 * abs(momentum[0])
    theta = pendulum_angles(LENGTH, y, z, yd, zd)[0]
    assert np.ptp(theta) > np.radians(2.0)


def test_small_swing_decays_at_zeta_w():
    """Source: eq. 3 with D = 2 zeta w m (analytic): the amplitude of a small swing decays as exp(-zeta w t)."""
    zeta = 0.05
    block = SphericalPendulum("LOX", MASS, LENGTH, zeta, AX, (np.radians(0.5), 0.0, 0.0, 0.0))
    t = np.linspace(0.0, 8.0, 1601)
    theta = pendulum_angles(LENGTH, *(simulate(_free(block), t, blocks=[block])[s] for s in block.states))[0]
    late = theta[t > 6.0].max()
    w = np.sqrt(AX / LENGTH)
    assert late / np.radians(0.5) == pytest.approx(np.exp(-zeta * w * t[t > 6.0][np.argmax(theta[t > 6.0])]),
                                                   rel=2e-3)


def test_pendulum_on_the_vehicle_at_small_angles_is_the_linear_slosh():
    """Source: the vehicle's internal spring-mass slosh (reference 5.1), which the pendulum must reduce to at small
    angles with l = A_x / w_s^2; T350 from rest with 0.2 deg commands, without flex (speed)."""
    dataset = load_case("cases/classic_lv").slice("T350")
    t = np.linspace(0.0, 3.0, 151)
    inputs = {"theta_cmd": np.radians(0.2), "psi_cmd": np.radians(-0.2)}
    internal = simulate(simulation_loop(dataset, flex=False), t, inputs=inputs)
    pendulum = simulate(simulation_loop(dataset, slosh="external", flex=False), t, inputs=inputs,
                        blocks=spherical_pendulums(dataset))
    for name in ("theta", "psi", "q", "dy_1", "dz_1"):
        assert np.max(np.abs(pendulum[name] - internal[name])) < 1e-5 * np.max(np.abs(internal[name])), name
