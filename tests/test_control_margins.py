"""Margins of broken loops against closed-loop poles, analytic loops and the Nichols diamonds.

Sources: the closed-loop poles of the same plant and FCS with the loop gain
scaled (the gain margin is where stability flips), analytic margins of
L = k / (s (s + 1)^2), and the broken loop closed by python-control's
``feedback`` as a second path to the closed loop.
"""

import control
import numpy as np
import pytest
from conftest import CLASSIC_CASE

from robustlv.control.loops import join
from robustlv.control.margins import exclusion_zone_violations, loop_margins
from robustlv.control.slice_analysis import COMMANDS, slice_loops
from robustlv.data import load_case


@pytest.fixture(scope="module")
def t80_loops():
    return slice_loops(load_case(CLASSIC_CASE).slice("T80"))


def max_real_pole(loops, demand, gain):
    inputs = [c for c in COMMANDS if c in loops.fcs.input_labels]
    closed = join(loops.rigid_plant, loops.fcs, inputs=inputs, outputs=["theta"], loop_gains={demand: gain})
    return np.max(np.linalg.eigvals(closed.A).real)


@pytest.mark.parametrize("demand", ["pitch", "roll"])
def test_gain_margin_is_where_the_closed_loop_goes_unstable(t80_loops, demand):
    """Scaling the demand by 10^(GM/20) (1 -+ 1e-3) straddles the stability boundary of the closed loop."""
    assert max_real_pole(t80_loops, demand, 1.0) < 0
    margins = loop_margins(t80_loops.broken_loop(demand, rigid=True))
    for margin_db in (margins.gain_margin_db, margins.gain_reduction_margin_db):
        if not np.isfinite(margin_db):
            continue
        gain = 10 ** (margin_db / 20)
        inside, outside = (gain * (1 - 1e-3), gain * (1 + 1e-3)) if margin_db > 0 else (gain * (1 + 1e-3),
                                                                                         gain * (1 - 1e-3))
        assert max_real_pole(t80_loops, demand, inside) < 0 < max_real_pole(t80_loops, demand, outside)


def test_broken_loop_closes_back_to_the_closed_loop(t80_loops):
    """Poles of feedback(L, 1) (python-control) are poles of the closed loop that join builds."""
    loop = t80_loops.broken_loop("pitch", rigid=True)
    closed_by_feedback = np.sort_complex(np.linalg.eigvals(control.feedback(loop, 1).A))
    inputs = [c for c in COMMANDS if c in t80_loops.fcs.input_labels]
    closed = join(t80_loops.rigid_plant, t80_loops.fcs, inputs=inputs, outputs=["theta"])
    poles = np.linalg.eigvals(closed.A)
    for p in closed_by_feedback:
        assert np.min(np.abs(poles - p)) < 1e-6 * max(1.0, abs(p))


def test_margins_of_an_analytic_loop():
    """L = k / (s (s + 1)^2): phase -180 deg at w = 1 where |L| = k / 2, so GM = 2 / k; and the
    gain crossover w_c solves w_c (1 + w_c^2) = k, PM = 180 - 90 - 2 atan(w_c)."""
    k = 0.8
    loop = control.ss(control.tf([k], [1, 2, 1, 0]))
    margins = loop_margins(loop)
    assert margins.gain_margin_db == pytest.approx(20 * np.log10(2 / k), abs=1e-6)
    assert margins.gain_margin_rad_s == pytest.approx(1.0, rel=1e-6)
    wc = np.roots([1, 0, 1, -k]).real[np.argmin(np.abs(np.roots([1, 0, 1, -k]).imag))]
    assert margins.crossover_rad_s == pytest.approx(wc, rel=1e-6)
    assert margins.phase_margin_deg == pytest.approx(90 - 2 * np.degrees(np.arctan(wc)), abs=1e-4)



def test_frequency_response_path_matches_the_polynomial_path():
    """A loop too large for the polynomial path (15 states) gives the margins python-control finds exactly
    on its transfer function (polynomial crossings)."""
    tf = control.tf([0.8], [1, 2, 1, 0]) * control.tf([1], [0.01, 1]) ** 12
    gm, pm, _, wpc, wgc, _ = control.stability_margins(tf)
    margins = loop_margins(control.ss(tf))
    assert margins.gain_margin_db == pytest.approx(20 * np.log10(gm), abs=1e-4)
    assert margins.phase_margin_deg == pytest.approx(pm, abs=1e-3)
    assert margins.crossover_rad_s == pytest.approx(wgc, rel=1e-5)


def test_nichols_diamond():
    """|dphase| / 40 + |gain| / 8 < 1: the critical point (-180 deg, 0 dB) and (-160 deg, 3 dB) are inside;
    (-139 deg, 0 dB) and (-180 deg, 9 dB) are not."""
    omega = np.arange(4.0)
    response = np.array([-1.0, np.exp(1j * np.radians(200.0)) * 10 ** (3 / 20),
                         np.exp(1j * np.radians(221.0)), -(10 ** (9 / 20))])
    np.testing.assert_array_equal(exclusion_zone_violations(response, omega), [0.0, 1.0])


def test_the_modal_form_is_computed_once_per_system_and_again_for_another():
    """The same A, B, C are served from the cache (the very arrays, read-only); a changed A is decomposed
    again; the response equals python-control's ``frequency_response`` either way."""
    from robustlv.control.modal import frequency_response, modal_form

    sys1 = control.ss(control.tf([1.0, 3.0], [1.0, 0.4, 4.0]) * control.tf([2.0], [1.0, 5.0]))
    first, again = modal_form(sys1.A, sys1.B, sys1.C), modal_form(sys1.A.copy(), sys1.B.copy(), sys1.C.copy())
    assert all(x is y for x, y in zip(first, again)) and not first[0].flags.writeable
    sys2 = control.ss(sys1.A * 1.01, sys1.B, sys1.C, sys1.D)
    assert modal_form(sys2.A, sys2.B, sys2.C)[0] is not first[0]
    omega = np.logspace(-1, 1, 7)
    for system in (sys1, sys2, sys1):
        np.testing.assert_allclose(frequency_response(system, omega)[:, 0, 0],
                                   control.frequency_response(system, omega).complex.ravel(), rtol=1e-10)
