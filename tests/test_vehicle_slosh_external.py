"""The external-slosh vehicle variant wrapped with linear spring-mass models equals the internal-slosh model.

Reference document section 5.3 (external spring-mass validated against the
internal slosh, "the results are identical"); the spring-mass is section 5.1:
z_s'' + 2 zeta w z_s' + w^2 z_s = -a_z, F_z = m_s (w^2 z_s + 2 zeta w z_s'),
M_y = -m_s A_x z_s, N_z = +m_s A_x y_s.
"""

import pathlib

import control
import numpy as np
import pytest

import robustlv
from robustlv.vehicle import build_model, slosh_frequency_at

MINI = pathlib.Path(__file__).parent / "fixtures" / "mini_lv"


def spring_mass(tank, flight):
    """The section 5.1 linear slosh model of one tank, written independently of robustlv.vehicle."""
    w, z, m, ax = slosh_frequency_at(tank, flight), tank.damping, tank.mass_slug, flight.axial_accel_ft_s2
    osc = np.array([[0.0, 1.0], [-w ** 2, -2 * z * w]])
    a = np.block([[osc, np.zeros((2, 2))], [np.zeros((2, 2)), osc]])
    b = np.array([[0.0, 0.0], [-1.0, 0.0], [0.0, 0.0], [0.0, -1.0]])
    c = np.array([[m * w ** 2, 2 * m * z * w, 0, 0], [0, 0, m * w ** 2, 2 * m * z * w],
                  [0, 0, -m * ax, 0], [m * ax, 0, 0, 0]])
    n = tank.name
    return control.ss(a, b, c, np.zeros((4, 2)), inputs=[f"aslosh_{n}_y", f"aslosh_{n}_z"],
                      outputs=[f"fslosh_{n}_y", f"fslosh_{n}_z", f"mslosh_{n}_y", f"mslosh_{n}_z"],
                      states=[f"s_{n}_{k}" for k in range(4)], name=f"slosh_{n}")


@pytest.mark.parametrize("flex", [False, True])
def test_external_spring_mass_reproduces_internal_slosh(flex):
    d = robustlv.load_case(MINI).slice("T10")
    internal = build_model(d, flex=flex, twd=True)
    external = build_model(d, flex=flex, twd=True, external_slosh=True)
    assert not any(s.startswith("slosh_") for s in external.state_labels)
    inputs = [u for u in internal.input_labels]
    outputs = [y for y in internal.output_labels]
    loop = control.interconnect([external] + [spring_mass(t, d.flight) for t in d.slosh],
                                inplist=inputs, outlist=outputs, inputs=inputs, outputs=outputs)
    omega = np.logspace(-1, 2, 30)
    for w in omega:
        np.testing.assert_allclose(loop(1j * w), internal(1j * w), rtol=1e-9,
                                   atol=1e-9 * np.abs(internal(1j * w)).max())
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(loop.A)),
                               np.sort_complex(np.linalg.eigvals(internal.A)), rtol=1e-8, atol=1e-10)
