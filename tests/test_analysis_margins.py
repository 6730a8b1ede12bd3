"""Full-loop margins (robustlv.analysis.margins) against python-control, analytic loops and the closed loop.

Sources: python-control's ``stability_margins`` (every crossing, ``returnall``)
on the same loops; the analytic loops L = k / (s (s + 1)^2) and L = k / s
(delay margin pi / (2 k)); the closed-loop poles of the slice's plant and FCS
with the demand scaled by the gain margin (stability flips there) and with a
Pade delay of the delay margin; the mu analysis's own closed loop
(``control_layer_close``), whose poles the broken loop must close back to.
"""

import control
import numpy as np
import pytest
from conftest import CLASSIC_CASE

from robustlv.analysis import broken_loop, control_layer_close
from robustlv.analysis.margins import (
    AXIS_DEMANDS,
    MARGIN_GRID,
    ModeMargin,
    axis_margins,
    delay_margin,
    full_loop_margins,
    loop_modes,
    mode_margin,
)
from robustlv.control.loops import join
from robustlv.control.margins import Crossing, loop_crossings
from robustlv.control.modal import frequency_response
from robustlv.control.plant import analysis_vehicle
from robustlv.control.slice_analysis import COMMANDS, slice_loops
from robustlv.data import load_case
from robustlv.data.design import MarginRequirements


@pytest.fixture(scope="module")
def t30():
    dataset = load_case(CLASSIC_CASE).slice("T30")
    return dataset, slice_loops(dataset)


def _poles(system):
    return np.linalg.eigvals(np.asarray(system.A))


def _contained(poles, reference, rtol=1e-6):
    return all(np.min(np.abs(reference - p)) < rtol * max(1.0, abs(p)) for p in poles)


@pytest.mark.parametrize("axis", ["pitch", "lateral"])
def test_broken_loop_closes_back_to_the_mu_analysis_loop(t30, axis):
    """(I + L)^-1 of the broken loop (python-control feedback) has the poles of the loop the mu analysis closes."""
    dataset, loops = t30
    loop = broken_loop(dataset, axis, loops=loops)
    assert list(loop.input_labels) == list(AXIS_DEMANDS[axis])
    assert list(loop.output_labels) == [f"{d}_loop" for d in AXIS_DEMANDS[axis]]
    closed = control.feedback(loop, np.eye(loop.ninputs))
    mu_loop = control_layer_close(dataset, loops=loops)(analysis_vehicle(dataset))
    assert _contained(_poles(closed), _poles(mu_loop))


def test_crossings_of_an_analytic_loop_match_python_control():
    """L = k / (s (s + 1)^2): python-control's exact margins, and the analytic phase crossover w = 1, |L| = k / 2."""
    k = 0.8
    loop = control.ss(control.tf([k], [1, 2, 1, 0]))
    crossings = loop_crossings(loop, np.logspace(-2, 2, 300))
    gm, pm, _, wpc, wgc, _ = control.stability_margins(loop)
    phase = [c for c in crossings if c.kind == "phase"]
    gain = [c for c in crossings if c.kind == "gain"]
    assert len(phase) == 1 and len(gain) == 1
    assert phase[0].frequency_rad_s == pytest.approx(1.0, rel=1e-6) == pytest.approx(wpc, rel=1e-6)
    assert -phase[0].gain_db == pytest.approx(20 * np.log10(2 / k), abs=1e-5)
    assert -phase[0].gain_db == pytest.approx(20 * np.log10(gm), abs=1e-5)
    assert gain[0].frequency_rad_s == pytest.approx(wgc, rel=1e-6)
    assert gain[0].critical_offset_deg == pytest.approx(pm, abs=1e-4)


def test_delay_margin_of_an_integrator():
    """L = k / s crosses 0 dB at w = k with -90 deg: a delay of (pi / 2) / k closes the loop on the imaginary axis."""
    k = 3.0
    crossings = loop_crossings(control.ss(control.tf([k], [1, 0])), np.logspace(-2, 3, 200))
    assert delay_margin(crossings) == pytest.approx(np.pi / (2 * k), rel=1e-6)


def test_every_crossing_of_the_t30_pitch_loop_matches_python_control(t30):
    """python-control's stability_margins (returnall) on a dense response of the same loop finds the same crossings:
    each of ours within 0.2 % in frequency and 0.05 dB / 0.1 deg of one of python-control's. The dense response
    is the modal one (robustlv.control.modal.frequency_response), checked against python-control's own on every
    100th point."""
    dataset, loops = t30
    loop = loops.broken_loop("pitch")
    modes = loop_modes(loop, dataset, "pitch")
    omega = np.unique(np.concatenate([MARGIN_GRID, *(m.grid() for m in modes)]))
    ours = loop_crossings(loop, omega)
    dense = np.unique(np.concatenate([omega, *(m.grid(1201) for m in modes), np.logspace(-3, 3, 8000)]))
    response = frequency_response(loop, dense)[:, 0, 0]
    sample = dense[::100]
    assert np.allclose(response[::100], control.frequency_response(loop, sample).complex.ravel(), rtol=1e-7)
    gm, pm, _, wpc, wgc, _ = control.stability_margins(
        (np.abs(response), np.degrees(np.angle(response)), dense), returnall=True)
    gm_db = 20 * np.log10(np.atleast_1d(gm))
    for c in ours:
        if c.kind == "phase":
            i = int(np.argmin(np.abs(np.log(np.atleast_1d(wpc) / c.frequency_rad_s))))
            assert np.atleast_1d(wpc)[i] == pytest.approx(c.frequency_rad_s, rel=2e-3)
            assert -gm_db[i] == pytest.approx(c.gain_db, abs=0.05)
        else:
            i = int(np.argmin(np.abs(np.log(np.atleast_1d(wgc) / c.frequency_rad_s))))
            assert np.atleast_1d(wgc)[i] == pytest.approx(c.frequency_rad_s, rel=2e-3)
            assert (np.atleast_1d(pm)[i] + 180) % 360 - 180 == pytest.approx(c.critical_offset_deg, abs=0.1)
    assert len(ours) == len(np.atleast_1d(wpc)) + len(np.atleast_1d(wgc))


def _max_pole(loops, demand, gain):
    inputs = [c for c in COMMANDS if c in loops.fcs.input_labels]
    closed = join(loops.plant, loops.fcs, inputs=inputs, outputs=["theta"], loop_gains={demand: gain})
    return _poles(closed).real.max()


def test_t30_pitch_margins_are_where_the_full_closed_loop_goes_unstable(t30):
    """The low-frequency gain margin and the flex-1 0 dB crossing: scaling the pitch demand past them (by 0.2 %)
    or delaying it (first-order Pade) past the delay margin destabilises the closed loop with slosh and flex."""
    dataset, loops = t30
    m = full_loop_margins(loops.broken_loop("pitch"), loops.broken_loop("pitch", rigid=True), dataset, "pitch",
                          MarginRequirements())
    assert _max_pole(loops, "pitch", 1.0) < 0
    low = 10 ** (m.gain_low_db / 20)
    assert _max_pole(loops, "pitch", low * 1.002) < 0 < _max_pole(loops, "pitch", low * 0.998)
    # the first bending mode's loop crosses 0 dB 44 deg from -180 with the design retuned for the full uncertainty
    # set (18.3 rad/s low-pass, damping 0.44; 20 deg with the earlier 22 rad/s): phase-stabilised outside the
    # Nichols diamond, which the loop no longer enters
    flex = next(x for x in m.modes if x.name == "flex_1")
    assert flex.stabilised == "phase" and 40 < flex.margin_deg < 60
    assert not m.nichols_entries
    # a delay just beyond the delay margin (second-order Pade) destabilises, just inside does not
    for factor, stable in ((0.95, True), (1.05, False)):
        num, den = control.pade(factor * m.delay_s, 2)
        delayed = control.feedback(loops.broken_loop("pitch") * control.ss(control.tf(num, den)), 1)
        assert (_poles(delayed).real.max() < 0) == stable


def test_a_mode_is_classified_by_its_own_crossings():
    """The rule: a 0 dB crossing makes a mode phase-stabilised (margin the critical offset there); a critical-phase
    crossing below 0 dB gain-stabilised (its attenuation); else its resonance peak decides."""
    from robustlv.analysis.margins import LoopMode
    mode = LoopMode(name="flex_1", kind="flex", frequency_rad_s=20.0, damping=0.01)
    req = MarginRequirements()
    zero_db = Crossing("gain", 19.0, 0.0, -170.0)
    critical = Crossing("phase", 21.0, -4.0, -180.0)
    assert mode_margin(mode, [zero_db, critical], (20.0, 3.0, 10.0), req) == ModeMargin(
        name="flex_1", kind="flex", stabilised="phase", freq_rad_s=19.0, margin_deg=pytest.approx(10.0))
    assert mode_margin(mode, [critical], (20.0, -2.0, 90.0), req).margin_db == pytest.approx(4.0)
    assert mode_margin(mode, [], (20.0, -9.0, 10.0), req).stabilised == "gain"
    assert mode_margin(mode, [], (20.0, -2.0, 90.0), req).margin_deg == pytest.approx(90.0)


def test_axis_margins_hold_each_lateral_loop_and_the_disk_margins(t30):
    """Roll and yaw broken alone and together; the multi-loop disk is no larger than the smaller single one."""
    dataset, loops = t30
    m = axis_margins(dataset, "lateral", loops=loops)
    assert [x.loop for x in m.loops] == ["roll", "yaw"] and set(m.rigid) == {"roll", "yaw"}
    assert m.multiloop.loop == "roll+yaw"
    assert m.multiloop.alpha <= m.weakest_disk.alpha * (1 + 1e-6)
