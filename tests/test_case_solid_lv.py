"""The second bundled vehicle, solid_lv: a solid first stage with one nozzle and no slosh, a LOX/RP-1 upper stage,
loaded and analysed by the same code as classic_lv."""

import pathlib

import numpy as np
import pytest

from robustlv.analysis import analyse_slice
from robustlv.casegen.atmosphere import standard_atmosphere
from robustlv.casegen.description import read_description
from robustlv.casegen.solid_motor import motor_burn
from robustlv.cli.main import main
from robustlv.data import load_case

CASE = pathlib.Path(__file__).parent.parent / "cases" / "solid_lv"


@pytest.fixture(scope="module")
def case():
    return load_case(CASE)


def test_the_case_has_its_own_slices_one_engine_per_stage_and_slosh_only_in_stage_2(case):
    assert len(case.slices) >= 6
    stages = {name: d.stage for name, d in case.slices.items()}
    assert {1, 2} == set(stages.values()) and sum(s == 1 for s in stages.values()) >= 4
    for dataset in case.slices.values():
        assert [e.name for e in dataset.engines] == ["E1"]
        assert len(dataset.rcs_jets) == 4   # one nozzle cannot roll the vehicle
        expected = [] if dataset.stage == 1 else ["LOX", "RP1"]
        assert [s.name for s in dataset.slosh] == expected
        assert dataset.control_design is not None and dataset.uncertainty_set is not None


def test_stage_1_slices_carry_the_motor_thrust_at_their_time(case):
    # F = C_F p(t) A_t - p_atm(h) A_e: the motor's burn, recomputed here, at the slice's time and altitude
    description = read_description(CASE / "vehicle_description.toml")
    burn = motor_burn(description.stage1.motor)
    exit_area = description.stage1.engines.exit_area_ft2
    for dataset in case.slices.values():
        if dataset.stage != 1:
            continue
        ambient = standard_atmosphere(dataset.flight.altitude_ft).pressure_psf
        assert dataset.engines[0].thrust_lbf == pytest.approx(
            burn.vacuum_thrust_lbf(dataset.flight.time_s) - ambient * exit_area, rel=2e-5)


def test_the_6dof_flight_refuses_the_solid_stage_by_name(capsys):
    assert main(["simulate6dof", str(CASE), "--until", "1", "--out", "unused"]) == 2
    err = capsys.readouterr().err
    assert "stage1.motor" in err and "liquid stages only" in err and err.count("\n") == 1


def test_a_solid_stage_slice_is_analysed(case):
    # a coarse grid keeps the test short; the report sweeps the full grid (the case README gives its figures)
    result = analyse_slice(case.slice("liftoff"), omega=np.logspace(-1.0, 2.5, 12), samples=0, sensitivity=False)
    assert set(result.axes) == {"pitch", "lateral"}
    for axis in result.axes.values():
        assert axis.rs_peak.lower <= axis.rs_peak.upper * (1 + 1e-9)
        assert axis.rs_peak.upper < 1.0   # robust stability holds at lift-off (robustlv check: certified 0.374)
