"""Scenario files, the scenario runner and ``robustlv simulate`` (CSV and PNG), with errors as one paragraph."""

import argparse
import dataclasses

import numpy as np
import pytest

from robustlv.cli import simulate_cmd
from robustlv.data import load_case
from robustlv.errors import DatasetError
from robustlv.sim import read_csv, run_scenario
from robustlv.sim.run import scenario_inputs
from robustlv.sim.scenario import BUILT_IN, load_scenario


def _parse(argv):
    parser = argparse.ArgumentParser(prog="robustlv")
    simulate_cmd.add_parser(parser.add_subparsers())
    return parser.parse_args(["simulate", *argv])


def test_scenario_file_fields_and_tables(tmp_path):
    """Source: the format documented in robustlv.sim.scenario, read back field by field."""
    path = tmp_path / "spin.toml"
    path.write_text('title = "spin"\nduration_s = 4\ncommands_deg = [5, 5, -5]\nactuators = "nonlinear"\n'
                    'slosh = "pendulum"\n[slosh_damping]\nLOX = 0.01\n[pendulum.LOX]\nspin_deg_s = 200.0\n')
    s = load_scenario(str(path))
    assert (s.name, s.duration_s, s.commands_deg, s.actuators) == ("spin", 4.0, (5.0, 5.0, -5.0), "nonlinear")
    assert s.slosh_damping == {"LOX": 0.01} and s.pendulum == {"LOX": {"spin_deg_s": 200.0}}


@pytest.mark.parametrize("text, message", [
    ("durations_s = 3\n", 'did you mean "duration_s"'),
    ('slosh = "pendulums"\n', "one of"),
    ("commands_deg = [1, 2]\n", "three numbers"),
    ("[pendulum.LOX]\nspin_deg = 1.0\n", 'did you mean "spin_deg_s"'),
])
def test_bad_scenario_files_are_one_paragraph_errors(tmp_path, text, message):
    """Source: project rule (a clear error naming what was found and what was expected)."""
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(DatasetError, match=message) as info:
        load_scenario(str(path))
    assert "\n" not in str(info.value)


def test_unknown_scenario_name_suggests_a_built_in():
    with pytest.raises(DatasetError, match='did you mean "slosh-t350"'):
        load_scenario("slosh-t35")
    assert set(BUILT_IN) == {"step", "gust", "random-gust", "rcs-roll", "slosh-t350"}


def test_simulate_command_writes_csv_and_plot(tmp_path, capsys):
    """Source: the time history written as CSV and read back equal to its printed peak; a 1 deg pitch step reaches
    about 1 deg (integral action of the T180 design)."""
    args = _parse(["cases/classic_lv", "T180", "--scenario", "step", "--duration", "4", "--out", str(tmp_path)])
    assert args.run(args) == 0
    history = read_csv(tmp_path / "T180_step.csv")
    assert (tmp_path / "T180_step.png").stat().st_size > 10_000
    assert history.time_s[-1] == pytest.approx(4.0)
    assert {"theta", "psi", "dy_1", "dz_1", "phi_cmd"} <= set(history.names)
    assert np.degrees(history["theta"][-1]) == pytest.approx(1.0, abs=0.3)
    out = capsys.readouterr().out
    peak = float(next(line.split()[1] for line in out.splitlines() if line.startswith("theta ")))
    assert peak == pytest.approx(np.degrees(np.max(np.abs(history["theta"]))), rel=1e-3)


def test_random_gust_scenario_is_seeded():
    """Source: the seed rule of robustlv.sim.gusts (numpy default_rng): the same scenario gives the same history,
    another seed another gust; T180 with non-linear actuators, 1 s."""
    dataset = load_case("cases/classic_lv").slice("T180")
    scenario = dataclasses.replace(BUILT_IN["random-gust"], duration_s=1.0, output_step_s=0.02, flex=False)
    one, two = run_scenario(dataset, scenario), run_scenario(dataset, scenario)
    other = scenario_inputs(dataset, dataclasses.replace(scenario, seed=2), one.time_s)["gust"]
    assert np.array_equal(one.values, two.values)
    assert np.std(one["gust"]) > 1.0 and not np.allclose(one["gust"], other)
