"""The IFL model of the real vehicle builder reproduces the rebuilt perturbed vehicle (mini case and T80).

Source: the vehicle model rebuilt by :func:`robustlv.control.plant.analysis_vehicle`
at each end of every parameter's range (reference document section 4.2,
step 2). Closing the LFT with delta = +1 or -1 must give the rebuilt
matrices up to exactly the reported residual (``nonlinearity`` times the
size of the change), and the same frequency response to rounding where the
model is affine in the parameter.
"""

import numpy as np
from conftest import CLASSIC_CASE, MINI_CASE

from robustlv.control.plant import analysis_vehicle
from robustlv.data import load_case
from robustlv.uncertainty import dataset_at, extract_ifl, perturbed_model, stacked

AFFINE = 1e-10
OMEGA = np.logspace(-1, np.log10(200), 40)


def check_reproduction(dataset):
    ifl = extract_ifl(dataset, build=analysis_vehicle)
    affine = 0
    for parameter in ifl.parameters:
        for delta in (1.0, -1.0):
            lft = perturbed_model(ifl, {parameter.name: delta})
            rebuilt = analysis_vehicle(dataset_at(dataset, ifl.parameters, {parameter.name: delta}))
            error = np.linalg.norm(stacked(lft) - stacked(rebuilt), 2)
            dropped = np.sqrt(sum(s ** 2 for s in parameter.dropped))
            assert error <= parameter.nonlinearity * parameter.change_norm * (1 + 1e-6) + 10 * dropped + 1e-12 * \
                np.abs(stacked(rebuilt)).max(), (parameter.name, delta)
            if parameter.nonlinearity < AFFINE:
                # python-control's response (Hessenberg solve): the open-loop vehicle has repeated poles at 0
                g_lft, g_ref = lft.frequency_response(OMEGA).complex, rebuilt.frequency_response(OMEGA).complex
                scale = np.maximum(np.abs(g_ref).max(axis=-1, keepdims=True), 1e-6 * np.abs(g_ref).max())
                np.testing.assert_allclose(g_lft / scale, g_ref / scale, rtol=0, atol=1e-7, err_msg=parameter.name)
                affine += 1
    return ifl, affine


def test_mini_case_lft_reproduces_rebuilt_vehicle():
    dataset = load_case(MINI_CASE).slice("T10")
    ifl, affine = check_reproduction(dataset)
    # cm_alpha and thrust enter the equations linearly: exact LFTs
    assert {"cm_alpha", "thrust"} <= {p.name for p in ifl.parameters if p.nonlinearity < AFFINE}
    assert affine >= 4


def test_max_q_lft_reproduces_rebuilt_vehicle():
    dataset = load_case(CLASSIC_CASE).slice("T80")
    ifl, affine = check_reproduction(dataset)
    # aerodynamic slopes and dynamic pressure multiply states linearly (reference section 4.1, rank-1 terms)
    assert {"cm_alpha", "cn_beta", "qbar"} <= {p.name for p in ifl.parameters if p.nonlinearity < AFFINE}
    # a CG shift perturbs pitch and yaw: elements for both analyses (reference section 4.5)
    assert {"pitch", "lateral"} <= set(ifl.parameter("cg_x").wire_axes)
