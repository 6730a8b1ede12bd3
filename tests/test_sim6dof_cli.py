"""``robustlv simulate6dof``: the outputs and summary keys, and bad dispersion files refused before anything runs."""

import json

import pytest
from conftest import CLASSIC_CASE

from robustlv.cli.main import main
from robustlv.sim6dof.summary import INSERTION_KEYS


@pytest.fixture(scope="module")
def case_with_orbit():
    """classic_lv, which carries its launch site and target orbit."""
    return CLASSIC_CASE


def test_short_flight_writes_history_plots_and_the_summary_keys(case_with_orbit, tmp_path):
    """Source: the issue's interface: summary.json keys insertion, target (same keys), events, max_qalpha_psf_deg,
    max_gimbal_deg, realtime_factor; the target's perigee velocity by vis-viva, sqrt(mu/r) for a circular orbit."""
    out = tmp_path / "flight"
    assert main(["simulate6dof", str(case_with_orbit), "--until", "3", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary) == {"insertion", "target", "events", "max_qalpha_psf_deg", "max_gimbal_deg",
                            "realtime_factor"}
    assert set(summary["insertion"]) == set(INSERTION_KEYS) == set(summary["target"])
    r = 6378137.0 / 0.3048 + 100 * 1852 / 0.3048
    assert summary["target"]["inertial_velocity_ft_s"] == pytest.approx((3.986004418e14 / 0.3048 ** 3 / r) ** 0.5)
    assert summary["events"] == {"lift_off": 0.0}
    for name in ("history.csv", "flight_path.png", "pitch_inclination.png", "gimbals.png", "loads.png", "slosh.png",
                 "rcs.png"):
        assert (out / name).is_file()


@pytest.mark.parametrize("body, words", [
    ('[[parameters]]\nname = "t"\nfield = "stage1.vacum_thrust_lbf"\npercent = 1.0\n', "vacuum_thrust_lbf"),
    ('[[parameters]]\nname = "ca"\nfield = "aero.ca_scale"\nabsolute = 2.0\n', "valid range"),
    ('[[parameters]]\nname = "t"\nfield = "stage1.isp_vacuum_s"\n', "exactly one"),
])
def test_bad_dispersion_file_is_refused_with_exit_2_and_nothing_written(case_with_orbit, tmp_path, capsys, body,
                                                                        words):
    """Source: the issue's bad-input rule: an unknown field (with a did-you-mean) or a range leaving the field's
    valid range (ca_scale >= 0: 1 - 2 < 0) is refused before anything runs, exit 2, one paragraph."""
    file = tmp_path / "disp.toml"
    file.write_text(body)
    out = tmp_path / "never"
    assert main(["simulate6dof", str(case_with_orbit), "--dispersions", str(file), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and str(file) in err and "Traceback" not in err and err.count("\n") == 1
    assert not out.exists()
