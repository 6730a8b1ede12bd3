"""IFL extraction on a hand-made rigid-body builder and on the mini case.

The toy builder below is a textbook rigid launch-vehicle model (pitch:
theta, q, alpha; yaw: psi, r, beta; roll: phi, p) whose matrices are affine in
cm_alpha, thrust and the CG station, and rational (1 / V) in the airspeed, so
the extraction can be checked against analytic expectations: exact LFTs for
the affine parameters, a rank-2 CG shift (one pitch and one yaw wire,
reference document section 4.5); the rational airspeed is tested in
test_uncertainty_rational.
"""

import dataclasses

import control
import numpy as np
import pytest

from robustlv.data import UncertainParameter, UncertaintySet, load_case
from robustlv.errors import RobustlvError
from robustlv.uncertainty import (
    LATERAL,
    PITCH,
    dataset_at,
    extract_ifl,
    perturbed_model,
    stacked,
    upper_lft,
)
from robustlv.uncertainty.named import named_ss

STATES = ["theta", "q", "alpha", "psi", "r", "beta", "phi", "p"]


def toy_build(dataset, **_):
    """Rigid-body model of ``dataset`` (small-angle, body axes, gimballing engines only); outputs the states,
    ``qalpha`` and ``qbeta``."""
    m, v, qbar = dataset.mass.mass_slug, dataset.flight.velocity_ft_s, dataset.flight.qbar_psf
    aero = dataset.aero
    x_cg = dataset.mass.cg_ft[0]
    s, length = aero.ref_area_ft2, aero.ref_length_ft
    arm_aero = x_cg - aero.mrc_ft[0]
    m_alpha = qbar * s * (length * aero.cm_alpha_per_rad - aero.cz_alpha_per_rad * arm_aero) / dataset.mass.iyy_slug_ft2
    n_beta = qbar * s * (length * aero.cn_beta_per_rad + aero.cy_beta_per_rad * arm_aero) / dataset.mass.izz_slug_ft2
    z_alpha = qbar * s * aero.cz_alpha_per_rad / (m * v)
    y_beta = qbar * s * aero.cy_beta_per_rad / (m * v)
    engines = dataset.tvc_engines
    a = np.zeros((8, 8))
    a[0, 1] = a[3, 4] = a[6, 7] = 1.0
    a[1, 2], a[2, 1], a[2, 2] = m_alpha, 1.0, z_alpha
    a[4, 5], a[5, 4], a[5, 5] = n_beta, -1.0, y_beta
    inputs = [f"dy_{k}" for k in range(1, len(engines) + 1)] + [f"dz_{k}" for k in range(1, len(engines) + 1)]
    b = np.zeros((8, len(inputs) + 1))
    for k, e in enumerate(engines):
        arm = x_cg - e.position_ft[0]
        b[1, k] = -e.thrust_lbf * arm / dataset.mass.iyy_slug_ft2
        b[2, k] = -e.thrust_lbf / (m * v)
        b[4, len(engines) + k] = -e.thrust_lbf * arm / dataset.mass.izz_slug_ft2
        b[5, len(engines) + k] = e.thrust_lbf / (m * v)
        b[7, len(engines) + k] = -e.thrust_lbf * e.position_ft[2] / dataset.mass.ixx_slug_ft2
    direction = dataset.gust.direction()
    b[2, -1], b[1, -1] = direction[2] / v, m_alpha * direction[2] / v
    b[5, -1], b[4, -1] = -direction[1] / v, -n_beta * direction[1] / v
    # qalpha = Q (alpha - alpha_w), qbeta = Q (beta - beta_w): the aerodynamic incidences times Q
    c = np.vstack([np.eye(8), qbar * np.eye(8)[[2, 5]]])
    d = np.zeros((10, len(inputs) + 1))
    d[8, -1], d[9, -1] = -qbar * direction[2] / v, -qbar * direction[1] / v
    return named_ss(a, b, c, d, states=STATES, inputs=inputs + ["gust"], outputs=STATES + ["qalpha", "qbeta"])


def mini_t10():
    from conftest import MINI_CASE

    return load_case(MINI_CASE).slice("T10")


def with_velocity(dataset):
    """T10 with an asymmetric airspeed parameter added (+10 %, -5 %): not affine in the model."""
    extra = UncertainParameter(name="velocity", field="flight.velocity_ft_s", percent=10.0, percent_minus=5.0)
    uset = dataset.uncertainty_set
    return dataclasses.replace(uset, parameters=uset.parameters + (extra,))


def test_affine_parameters_reproduce_rebuilt_model_exactly():
    """Source: the rebuilt toy model at each end of the range (an affine model makes the LFT exact)."""
    dataset = mini_t10()
    ifl = extract_ifl(dataset, build=toy_build)
    omega = np.logspace(-1, 2, 30)
    for parameter in ifl.parameters:
        assert parameter.nonlinearity < 1e-12
        for delta in (1.0, -1.0):
            lft = perturbed_model(ifl, {parameter.name: delta})
            rebuilt = toy_build(dataset_at(dataset, ifl.parameters, {parameter.name: delta}))
            assert list(lft.input_labels) == list(rebuilt.input_labels)
            np.testing.assert_allclose(stacked(lft), stacked(rebuilt), rtol=0, atol=1e-10 * np.abs(
                stacked(rebuilt)).max())
            g_lft, g_ref = lft.frequency_response(omega).frdata, rebuilt.frequency_response(omega).frdata
            np.testing.assert_allclose(g_lft, g_ref, rtol=1e-9, atol=1e-12)


def test_cg_shift_gives_one_pitch_and_one_yaw_wire():
    """Source: analytic: the CG station multiplies the pitch and yaw TVC arms (reference section 4.5)."""
    ifl = extract_ifl(mini_t10(), build=toy_build)
    cg = ifl.parameter("cg_x")
    assert cg.rank == 2 and sorted(cg.wire_axes) == [LATERAL, PITCH]
    cm = ifl.parameter("cm_alpha")
    assert cm.rank == 1 and cm.wire_axes == (PITCH,)
    assert [b.parameter for b in ifl.delta_blocks(PITCH)] == ["cm_alpha", "thrust", "cg_x"]
    assert [b.size for b in ifl.delta_blocks(PITCH)] == [1, 1, 1]
    # thrust moves pitch and yaw TVC and the roll arm: pitch wire(s) and lateral wire(s)
    assert set(ifl.parameter("thrust").wire_axes) == {PITCH, LATERAL}


def test_cm_alpha_singular_value_is_the_analytic_change():
    """Source: analytic: the change is dM_alpha = qbar S L dCm / Iyy in dA[q, alpha] and dM_alpha / V in
    dB[q, gust] (a rank-1 matrix), so sigma_1 = dM_alpha sqrt(1 + 1 / V^2)."""
    dataset = mini_t10()
    ifl = extract_ifl(dataset, build=toy_build)
    expected = (dataset.flight.qbar_psf * dataset.aero.ref_area_ft2 * dataset.aero.ref_length_ft
                * 0.2 * abs(dataset.aero.cm_alpha_per_rad) / dataset.mass.iyy_slug_ft2
                * np.sqrt(1 + 1 / dataset.flight.velocity_ft_s ** 2))
    assert ifl.parameter("cm_alpha").singular_values[0] == pytest.approx(expected, rel=1e-12)


def test_independent_convention_has_one_block_per_wire():
    """Source: reference document section 4.5 (one delta element per singular value)."""
    ifl = extract_ifl(mini_t10(), build=toy_build, convention="independent")
    blocks = ifl.delta_blocks()
    assert len(blocks) == sum(p.rank for p in ifl.parameters)
    assert all(b.size == 1 for b in blocks)


def test_upper_lft_matches_python_control_lft():
    """Source: python-control's lft (same matrices, names dropped) on the augmented toy plant."""
    ifl = extract_ifl(mini_t10(), build=toy_build)
    plant = ifl.plant
    wp = [n for p in ifl.parameters for n in p.wire_inputs]
    zp = [n for p in ifl.parameters for n in p.wire_outputs]
    rng = np.random.default_rng(1)
    delta = np.diag(rng.uniform(-1, 1, len(wp)))
    ours = upper_lft(plant, delta, wp, zp)
    # StateSpace.lft is the lower LFT with the other system on the last inputs/outputs, where the wires are
    theirs = plant.lft(control.ss([], [], [], delta), nu=len(wp), ny=len(zp))
    np.testing.assert_allclose(ours.A, theirs.A, atol=1e-12)
    np.testing.assert_allclose(ours.B, theirs.B, atol=1e-12)
    assert list(ours.state_labels) == STATES and "gust" in ours.input_labels


def test_empty_set_is_refused():
    """Source: robustlv error contract (a set without parameters cannot be extracted)."""
    dataset = mini_t10()
    with pytest.raises(RobustlvError, match="no uncertain parameters"):
        extract_ifl(dataset, UncertaintySet(parameters=()), build=toy_build)
