"""The 6-DOF linearised about the flown trajectory (finite differences, loop open) against
robustlv.vehicle.build_model of the slice: rigid-body and slosh poles at a stage-1 and a stage-2 slice."""


import pytest
from conftest import CLASSIC_CASE

from robustlv.data import load_case
from robustlv.sim6dof import flight_vehicle, fly
from robustlv.sim6dof.linearisation import compare_poles


@pytest.fixture(scope="module")
def flown():
    case = load_case(CLASSIC_CASE)
    vehicle = flight_vehicle(case)
    flight = fly(vehicle, until_s=351.0, snapshot_times_s=(80.0, 350.0), record_period_s=50.0)
    return case, vehicle, flight


@pytest.mark.parametrize("slice_name, rigid_tolerance, slosh_tolerance", [("T80", 0.03, 0.003), ("T350", None, 0.001)])
def test_rigid_and_slosh_poles_agree_with_the_linear_slice_model(flown, slice_name, rigid_tolerance,
                                                                 slosh_tolerance):
    """Source: robustlv.vehicle.build_model of the slice (an independent, linear derivation of the same physics).
    Tolerances, and their cause: the linear model freezes speed, dynamic pressure and thrust, linearises the
    aero tables at the slice's point-mass trajectory and has no Earth rotation, the 6-DOF flies its own state
    (2.7 % on the max-Q aerodynamic roots). The slosh poles agree to 0.10 % at T80 and 0.013 % at T350 (LH2
    4.2541 rad/s against 4.2547, LOX 5.3078 against 5.3082). They differed by 3.06 % at T350 until two terms
    were corrected: the linear model scaled the 1 g slosh frequency by the local gravity instead of standard
    gravity (sqrt(g0 / g), 2.9 % at 100 nmi), and the 6-DOF's pendulum felt the specific force of its pivot
    without the rotating frame's accelerations at the mass (robustlv.sim.pendulum.mass_specific_force)."""
    case, vehicle, flight = flown
    dataset = case.slice(slice_name)
    matches = compare_poles(vehicle, flight.snapshots[dataset.flight.time_s], dataset)
    kinds = {m.kind for m in matches}
    assert "slosh" in kinds
    for m in matches:
        tolerance = rigid_tolerance if m.kind == "rigid" else slosh_tolerance
        assert m.relative_difference < tolerance, m
    if rigid_tolerance is not None:
        unstable = [m for m in matches if m.kind == "rigid" and m.linear.real > 0.5]
        assert unstable and unstable[0].six_dof.real > 0.5  # the max-Q aerodynamic instability is there in both
