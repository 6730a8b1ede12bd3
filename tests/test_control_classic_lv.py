"""The tuned designs of the bundled vehicle against the reference document's figures.

Sources: reference document sections 2.2 and 3.2 and the "Control design
(LQR)" and "Slosh and flexibility" tables of the reference figures: every
slice stable with slosh and flex, rigid-body margins of at least 6 dB and
30 deg, gust sensitivity below 1 at T30, T60 and T80, bandwidths near the
published ones, the first bending mode phase-stabilised at T10 (+22 dB
between two critical points) and the LOX slosh mode phase-unstable at T30
(LOX between the centre of rotation and the CG) yet stable through its damping.
The LOX phase pattern is measured through the loop: closed-loop against
open-loop damping of the LOX mode (robustlv.control.modes.slosh_damping) in the
analysis loop of each slice (T350 at the case's zeta 0.02; at 0.002 its LOX
mode is unstable, tests/test_sim_t350_slosh.py).
"""

import pytest
from conftest import CLASSIC_CASE

from robustlv.control.slice_analysis import analyse_loops
from robustlv.data import load_case

SLICES = ["T10", "T30", "T60", "T80", "T100", "T120", "T140", "T166", "T180", "T280", "T350", "T420", "T490"]
BANDWIDTH_RAD_S = {"T10": 2.5, "T166": 3.0, "T280": 1.3, "T420": 1.35, "T490": 1.4}
# stage 2 in vacuum: alpha and beta drift (flight-path angle) with a pole at 0 that no loop sees
NEUTRAL_POLE = 1e-7


@pytest.fixture(scope="module")
def analyses():
    case = load_case(CLASSIC_CASE)
    return {name: analyse_loops(case.slice(name)) for name in SLICES}


@pytest.mark.parametrize("name", SLICES)
def test_closed_loop_stable_with_slosh_and_flex(analyses, name):
    assert analyses[name].max_real_pole < NEUTRAL_POLE


@pytest.mark.parametrize("name", ["T30", "T280", "T350", "T420"])
def test_lox_phase_unstable_in_the_loop_where_the_reference_says(analyses, name):
    """Slosh: "LOX phase-unstable when the LOX mass lies between the centre of rotation and the CG (T30, T280,
    T350, T420)": the loop takes damping from the LOX mode."""
    lox = {s.tank: s for s in analyses[name].slosh}["LOX"]
    assert lox.closed_loop_damping < lox.open_loop_damping


def test_both_tanks_phase_stable_in_the_loop_at_the_end_of_stage2(analyses):
    """Slosh: "T490: 0.001 both phase-stable" (reference section 3.2.5): the loop adds damping to both modes."""
    modes = {s.tank: s for s in analyses["T490"].slosh}
    assert modes["LOX"].phase_stable and modes["LH2"].phase_stable


@pytest.mark.parametrize("name", SLICES)
def test_rigid_body_margins(analyses, name):
    for demand in ("pitch", "yaw"):
        margins = analyses[name].rigid_margins[demand]
        assert margins.meets(6.0, 30.0), (demand, margins)
    roll = analyses[name].rigid_margins["roll"]
    assert roll.meets(6.0, 30.0), roll


@pytest.mark.parametrize("name", ["T30", "T60", "T80"])
def test_gust_sensitivity_below_one(analyses, name):
    assert analyses[name].gust_peak < 1.0


@pytest.mark.parametrize("name", sorted(BANDWIDTH_RAD_S))
def test_bandwidth_near_the_reference(analyses, name):
    """Pitch crossover of the rigid loop within 20 % of the published bandwidth."""
    assert analyses[name].rigid_margins["pitch"].crossover_rad_s == pytest.approx(BANDWIDTH_RAD_S[name], rel=0.2)


def test_first_bending_mode_phase_stabilised_at_t10(analyses):
    peaks = {p.name: p for p in analyses["T10"].mode_peaks["pitch"]}
    first = min((p for p in peaks.values() if p.name.startswith("flex_")), key=lambda p: p.frequency_rad_s)
    assert first.gain_db > 10.0
    assert first.stabilisation == "phase"


def test_lox_slosh_phase_unstable_but_damped_at_t30(analyses):
    lox = {s.tank: s for s in analyses["T30"].slosh}["LOX"]
    assert not lox.phase_stable
    assert lox.closed_loop_damping > 0
