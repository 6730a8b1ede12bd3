"""``robustlv montecarlo --6dof``: the frequency-domain draws flown through the 6-DOF, insertion and loads per sample.

Two samples of T80's pitch axis (a certificate handed in with ``--mu``, so no mu analysis runs), each flown for
2 s (``--until 2``): a whole flight costs tens of seconds. The flight parameters are checked against the draws
the frequency-domain samples used (the IFL map of each mapped field, :meth:`ParameterUncertainty.values_at`),
the percentiles against NumPy on the flights written; a flight map naming an unknown field exits 2 with one
paragraph before anything flies.
"""

import json

import numpy as np
import pytest
from conftest import CLASSIC_CASE

from robustlv.cli.main import main
from robustlv.data import load_case
from robustlv.montecarlo import run_montecarlo
from robustlv.montecarlo.flights import FLIGHT_FIGURES, FLIGHT_PERCENTILES
from robustlv.sim6dof import nominal_parameters
from robustlv.uncertainty import parameter_ranges

PITCH = ("mass", "cg_x", "iyy", "cm_alpha", "cz_alpha", "thrust")
UNTIL_S = 2.0


def mu_summary(path):
    """A report summary holding a pitch certificate for T80 that certifies a small region (radius 0.2)."""
    path.write_text(json.dumps({"slices": {"T80": {"error": None, "scale_uncertainty": 1.0, "axes": {
        "pitch": {"rs": {"upper": 5.0, "certified": "axis"}, "parameters": list(PITCH)}}}}}))
    return path


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    folder = tmp_path_factory.mktemp("mc6dof")
    run = run_montecarlo(CLASSIC_CASE, folder / "out", samples=2, slices=["T80"], seed=1, workers=1,
                         mu_summary=mu_summary(folder / "summary.json"), six_dof=True, until_s=UNTIL_S)
    return run, json.loads((folder / "out" / "montecarlo.json").read_text())


def test_the_flights_take_the_frequency_domain_draws(flown):
    """Each flight's cn_scale, cm_scale and stage-1 thrust are the nominal flight values times value(delta) /
    value(0) of cz_alpha, cm_alpha and the engines' thrust at the very deltas of the pitch samples."""
    run, written = flown
    entry = written["slices"]["T80"]["6dof"]
    assert entry["samples"] == 2 and entry["until_s"] == UNTIL_S
    assert {m["parameter"]: m["flight"] for m in entry["mapping"]} == {
        "cz_alpha": "aero.cn_scale", "cm_alpha": "aero.cm_scale", "thrust": "stage1.vacuum_thrust_lbf"}
    assert "qbar" in entry["not_flown"] and "mass" in entry["not_flown"]
    dataset = load_case(CLASSIC_CASE).slice("T80")
    ranges = {p.name: p for p in parameter_ranges(dataset, dataset.uncertainty_set)}
    nominal = nominal_parameters(load_case(CLASSIC_CASE))
    for flight, sample in zip(entry["flights"], run.samples[("T80", "pitch")]):
        assert flight["index"] == sample.index
        for name, path, base in (("cz_alpha", "aero.cn_scale", nominal.aero.cn_scale),
                                 ("cm_alpha", "aero.cm_scale", nominal.aero.cm_scale),
                                 ("thrust", "stage1.vacuum_thrust_lbf", nominal.stage1.vacuum_thrust_lbf)):
            p = ranges[name]
            expected = base * p.values_at(sample.deltas[name])[0] / p.nominal[0][1]
            assert flight["values"][path][0] == pytest.approx(expected, rel=1e-5)
        assert flight["end_s"] == pytest.approx(UNTIL_S, abs=0.05)
    first, second = entry["flights"]
    assert first["values"]["aero.cn_scale"] != second["values"]["aero.cn_scale"]


def test_flight_percentiles_and_worst_are_numpys(flown):
    """Percentiles (1, 5, 50, 95, 99; NumPy's method "lower") of every figure over the flights written, and the
    worst flight the one of largest max Q-alpha."""
    _, written = flown
    entry = written["slices"]["T80"]["6dof"]
    for figure in FLIGHT_FIGURES:
        values = [f[figure] for f in entry["flights"]]
        assert all(np.isfinite(values))
        expected = np.percentile(values, FLIGHT_PERCENTILES, method="lower")
        got = [entry["percentiles"][figure][str(p)] for p in FLIGHT_PERCENTILES]
        np.testing.assert_allclose(got, expected, rtol=1e-5)
    worst = max(entry["flights"], key=lambda f: f["max_qalpha_psf_deg"])
    assert entry["worst"]["index"] == worst["index"]


@pytest.mark.parametrize("entry, key, says", [
    ('field = "aero.cz_alpha_per_rad"\nflight = "aero.cx_scale"', "map[0].flight", "aero.cx_scale"),
    ('field = "aero.cq_per_rad"\nflight = "aero.cn_scale"', "map[0].field", "aero.cq_per_rad"),
])
def test_an_unknown_field_in_a_flight_map_exits_2_with_one_paragraph(tmp_path, capsys, entry, key, says):
    flight_map = tmp_path / "map.toml"
    flight_map.write_text(f"[[map]]\n{entry}\n")
    code = main(["montecarlo", str(CLASSIC_CASE), "--slices", "T80", "--samples", "2", "--mu",
                 str(mu_summary(tmp_path / "summary.json")), "--6dof", str(flight_map), "--until", "1",
                 "--workers", "1", "--no-cache", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert "\n" not in err and "Traceback" not in err
    assert str(flight_map) in err and key in err and says in err and "expected" in err
    assert not (tmp_path / "out" / "montecarlo.json").exists()


def test_until_without_6dof_exits_2_with_one_paragraph(tmp_path, capsys):
    code = main(["montecarlo", str(CLASSIC_CASE), "--slices", "T80", "--samples", "2", "--mu",
                 str(mu_summary(tmp_path / "summary.json")), "--until", "1", "--workers", "1", "--no-cache",
                 "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert code == 2 and "\n" not in err and "--until 1" in err and "--6dof" in err
