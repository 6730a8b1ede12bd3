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


@pytest.mark.parametrize("slice_name, rigid_tolerance, slosh_tolerance", [("T80", 0.03, 0.005), ("T350", None, 0.035)])
def test_rigid_and_slosh_poles_agree_with_the_linear_slice_model(flown, slice_name, rigid_tolerance,
                                                                 slosh_tolerance):
    """Source: robustlv.vehicle.build_model of the slice (an independent, linear derivation of the same physics).
    Tolerances, and their cause: the linear model freezes speed, dynamic pressure and thrust, linearises the
    aero tables at the slice's point-mass trajectory and has no Earth rotation, the 6-DOF flies its own state
    (2.5 % on the max-Q aerodynamic roots; 3.5 % on the stage-2 slosh frequencies: 3.06 % at T350, the LH2 mode
    4.238 rad/s against 4.371). That stage-2 difference is not the trajectory's: with stage 2 on closed-loop
    guidance the 6-DOF's axial acceleration (54.32 ft/s^2), mass (549.5 slug), CG and slosh masses at T350 are
    the slice's to four digits, and the figure is the one the open-loop pitch program gave; the two models'
    slosh-rigid coupling differs (the uncoupled frequency sqrt(A_x / l) is 4.054 rad/s, which coupling raises
    by 4.5 % in the 6-DOF and 7.8 % in the linear model), not yet traced to its term."""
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
