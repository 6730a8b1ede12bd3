"""``robustlv montecarlo``: draws inside the ranges, samples reproducible by seed and independent of batches and
workers, percentiles against NumPy on the drawn samples, a wrong mu certificate reported as a bug, bad input.

The samples run on the pitch axis of the bundled case's T350 (stage 2, about 0.1 s a sample; its pitch mu is
18.9, so some samples of the stated ranges are unstable). The certificates are handed in as a report's
``summary.json`` written by the test (``--mu``), so no mu analysis runs here.
"""

import json
import re

import numpy as np
import pytest
from conftest import CLASSIC_CASE

from robustlv.cli.main import main
from robustlv.data import UncertainParameter, load_case
from robustlv.errors import DatasetError
from robustlv.montecarlo import FIGURES, SampleOutcome, run_montecarlo, sample_batch
from robustlv.montecarlo.certificates import from_slice_result, from_summary
from robustlv.montecarlo.draws import delta_of_offset, draw_delta
from robustlv.montecarlo.statistics import certificate_check, margin_percentiles, worst_sample
from robustlv.report.montecarlo_section import load_montecarlo, montecarlo_section
from robustlv.report.run import SliceResult
from robustlv.report.verdict import Check
from robustlv.runner import Task, run_tasks
from robustlv.uncertainty import parameter_ranges

SLICE = "T350"
PITCH = ("mass", "cg_x", "iyy", "cm_alpha", "cz_alpha", "thrust", "lox_mass", "lox_damping")
"""Part of T350's pitch parameters: with the LOX damping, enough to make samples of ranges scaled by 3 unstable."""


@pytest.fixture(scope="module")
def t350():
    return load_case(CLASSIC_CASE).slice(SLICE)


def mu_summary(path, rs_upper, scale=1.0, certified="axis"):
    """A report summary holding one pitch certificate for T350."""
    path.write_text(json.dumps({"slices": {SLICE: {"error": None, "scale_uncertainty": scale, "axes": {
        "pitch": {"rs": {"upper": rs_upper, "certified": certified}, "parameters": list(PITCH)}}}}}))
    return path


# --- draws ---------------------------------------------------------------------------------------------------

def test_uniform_draws_are_uniform_in_physical_units(t350):
    """An asymmetric range (+20 % / -10 %): the bilinear map's inverse puts the value at nominal + x exactly,
    x running linearly from -down to +up with the uniform number (checked against the map's own values)."""
    spec = UncertainParameter(name="cm_alpha", field="aero.cm_alpha_per_rad", percent=20.0, percent_minus=10.0)
    (parameter,) = parameter_ranges(t350, type(t350.uncertainty_set)(parameters=(spec,)))
    nominal, up, down = parameter.nominal[0][1], parameter.plus[0], parameter.minus[0]
    for u in np.linspace(0.0, 0.999, 7):
        delta = draw_delta(spec, parameter, u)
        assert -1.0 <= delta <= 1.0
        assert parameter.values_at(delta)[0] == pytest.approx(nominal - down + u * (up + down), rel=1e-12)
    assert delta_of_offset(up, up, down) == pytest.approx(1.0)
    assert delta_of_offset(-down, up, down) == pytest.approx(-1.0)


def test_normal_draws_have_their_sigma(t350):
    """sigma = 0.2 of a symmetric range: truncation at 5 sigma is negligible, so 20,000 draws have a standard
    deviation of 0.2 (of the range) within 2 %, a mean within 0.01, and none outside the range."""
    spec = UncertainParameter(name="qbar", field="flight.qbar_psf", percent=10.0, distribution="normal", sigma=0.2)
    (parameter,) = parameter_ranges(t350, type(t350.uncertainty_set)(parameters=(spec,)))
    deltas = np.array([draw_delta(spec, parameter, u) for u in np.random.default_rng(5).random(20000)])
    assert abs(deltas.mean()) < 0.01 and deltas.std() == pytest.approx(0.2, rel=0.02)
    assert np.abs(deltas).max() <= 1.0


@pytest.mark.parametrize("text, key, found, expected", [
    ('distribution = "gaussian"', "distribution", '"gaussian"', '"uniform" or "normal"'),
    ('distribution = "normal"', "sigma", 'nothing with distribution = "normal"', "standard deviation"),
    ("sigma = 0.3", "sigma", "sigma = 0.3 without a normal distribution", 'distribution = "normal"'),
], ids=["unknown", "normal-without-sigma", "sigma-without-normal"])
def test_a_bad_distribution_is_refused_in_the_data_layer(mini_case, text, key, found, expected):
    path = mini_case / "uncertainty" / "T10.toml"
    path.write_text(path.read_text().replace('percent = 20.0\n', f'percent = 20.0\n{text}\n', 1))
    with pytest.raises(DatasetError) as info:
        load_case(mini_case)
    err = info.value
    assert err.file.endswith("T10.toml") and err.key == f"parameters[cm_alpha].{key}"
    assert found in err.found and expected in err.expected


# --- samples -------------------------------------------------------------------------------------------------

def test_samples_are_reproducible_by_seed_and_independent_of_batches(t350):
    whole = sample_batch(t350, "pitch", PITCH, 7, 1.0, 0, 4)
    assert whole == sample_batch(t350, "pitch", PITCH, 7, 1.0, 0, 2) + sample_batch(t350, "pitch", PITCH, 7, 1.0, 2, 4)
    assert [s.index for s in whole] == [0, 1, 2, 3] and set(whole[0].deltas) == set(PITCH)
    other = sample_batch(t350, "pitch", PITCH, 8, 1.0, 0, 1)
    assert other[0].deltas != whole[0].deltas


def test_samples_are_identical_in_process_and_on_two_workers(t350):
    """The same batches run in this process and on a local cluster of two worker processes: equal to the last
    digit (compared by repr)."""
    tasks = [Task(label=f"batch {k}", function=sample_batch, args=(t350, "pitch", PITCH, 3, 1.0, 2 * k, 2 * k + 2),
                  key=f"key {k}") for k in range(2)]
    serial = [o.value for o in run_tasks(tasks, workers=1)]
    parallel = [o.value for o in run_tasks(tasks, workers=2)]
    assert repr(parallel) == repr(serial)


# --- statistics ----------------------------------------------------------------------------------------------

def outcome(index, max_pole_real, deltas, alpha=0.5):
    return SampleOutcome(index=index, deltas=deltas, max_pole_real=max_pole_real, gain_low_db=-6.0,
                         gain_high_db=10.0, phase_deg=40.0, disk_alpha=alpha, disk_phase_deg=25.0)


def test_a_wrong_certificate_is_a_bug_and_a_right_one_is_not():
    """One unstable sample at |delta|_inf = 0.5: mu_u = 0.8 claims every |delta| <= 1.25 stable (wrong);
    mu_u = 2.5 only |delta| <= 0.4 (the unstable sample is outside: no contradiction)."""
    samples = [outcome(0, -0.1, {"a": 0.9, "b": 0.1}), outcome(1, 0.02, {"a": -0.5, "b": 0.3}),
               outcome(2, -0.2, {"a": 0.2, "b": -0.3})]
    wrong = certificate_check(samples, 0.8)
    assert wrong.bug and wrong.inside == 3 and [s.index for s in wrong.contradicting] == [1]
    assert wrong.certifies_robust_stability
    right = certificate_check(samples, 2.5)
    assert not right.bug and right.inside == 1 and not right.certifies_robust_stability
    assert certificate_check(samples, None) is None and certificate_check(samples, 0.0) is None
    assert worst_sample(samples).index == 1
    assert worst_sample([samples[0], outcome(3, -0.1, {"a": 0.0}, alpha=0.2)]).index == 3


def test_percentiles_are_numpys_and_order_statistics():
    """The margin met by 99/95/50 % of the samples: NumPy's percentile (method "lower") and, independently,
    the order statistic floor(p (n - 1) / 100) of the sorted values (from the top for gain_low_db)."""
    values = np.random.default_rng(2).normal(size=37)
    got = margin_percentiles(values, "phase_deg")
    ranked = np.sort(values)
    for p in (1, 5, 50):
        assert got[str(p)] == np.percentile(values, p, method="lower") == ranked[int(np.floor(p * 36 / 100))]
    low = margin_percentiles(values, "gain_low_db")
    assert [low[str(p)] for p in (1, 5, 50)] == [ranked[::-1][int(np.floor(p * 36 / 100))] for p in (1, 5, 50)]


def test_certificates_are_read_from_a_slice_result():
    """Only a bound certified on the whole frequency axis is a certificate; a grid-only bound certifies nothing."""
    checks = (Check(slice="T1", axis="pitch", criterion="rs", upper=0.731, lower=0.7, freq_rad_s=2.0, limit=1.0),
              Check(slice="T1", axis="pitch", criterion="np", upper=0.2, lower=0.2, freq_rad_s=2.0, limit=1.0),
              Check(slice="T1", axis="lateral", criterion="rs", upper=0.5, lower=0.4, freq_rad_s=2.0, limit=1.0,
                    certified="grid"))
    result = SliceResult(name="T1", checks=checks, html=None, error=None,
                         summary={"axes": {"pitch": {"parameters": ["mass", "qbar"]},
                                           "lateral": {"parameters": ["izz"]}}})
    pitch, lateral = from_slice_result(result)
    assert pitch.axis == "pitch" and pitch.parameters == ("mass", "qbar") and pitch.rs_upper == 0.731
    assert lateral.parameters == ("izz",) and lateral.rs_upper is None


def test_a_grid_only_bound_in_a_summary_is_no_certificate(tmp_path):
    (entry,) = from_summary(mu_summary(tmp_path / "summary.json", 0.5, certified="grid"), [SLICE], 1.0)
    (pitch,) = entry.axes
    assert pitch.rs_upper is None and pitch.parameters == PITCH
    (entry,) = from_summary(mu_summary(tmp_path / "summary.json", 0.5), [SLICE], 1.0)
    assert entry.axes[0].rs_upper == pytest.approx(0.5, rel=2e-5) and entry.axes[0].rs_upper > 0.5


# --- the command ---------------------------------------------------------------------------------------------

def test_montecarlo_json_percentiles_against_numpy_on_the_drawn_samples(tmp_path):
    run = run_montecarlo(CLASSIC_CASE, tmp_path / "mc", samples=6, slices=[SLICE], seed=1, workers=1,
                         mu_summary=mu_summary(tmp_path / "summary.json", 18.9))
    written = json.loads((tmp_path / "mc" / "montecarlo.json").read_text())
    assert written == json.loads(json.dumps(run.summary))
    entry = written["slices"][SLICE]["axes"]["pitch"]
    samples = run.samples[(SLICE, "pitch")]
    stable = [s for s in samples if s.stable]
    assert entry["samples"] == 6 and entry["unstable"] == 6 - len(stable) and entry["parameters"] == list(PITCH)
    for figure in FIGURES:
        values = np.array([s.figure(figure) for s in stable])
        expected = (-np.percentile(-values, (1, 5, 50), method="lower") if figure == "gain_low_db"
                    else np.percentile(values, (1, 5, 50), method="lower"))
        got = [entry["percentiles"][figure][k] for k in ("1", "5", "50")]
        np.testing.assert_allclose(got, expected, rtol=1e-5)
    certificate = entry["certificate"]
    assert certificate["radius"] == pytest.approx(1 / 18.9, rel=1e-4) and not certificate["bug"]
    assert set(entry["worst"]["parameters"]) == set(PITCH)
    assert {p.name for p in tmp_path.joinpath("mc").iterdir()} >= {"T350_pitch_histograms.png",
                                                                    "T350_pitch_scatter.png"}


def test_a_deliberately_wrong_certificate_is_reported_as_a_bug(tmp_path, capsys):
    """mu_u = 0.5 of the ranges scaled by 3 claims every sample stable; T350's pitch (mu 0.93 at the stated ranges,
    so unstable beyond about 1.1 of them) has unstable ones there."""
    code = main(["montecarlo", str(CLASSIC_CASE), "--slices", SLICE, "--samples", "6", "--seed", "0",
                 "--scale-uncertainty", "3", "--workers", "1", "--no-cache", "--out", str(tmp_path / "mc"),
                 "--mu", str(mu_summary(tmp_path / "summary.json", 0.5, scale=3.0))])
    err = capsys.readouterr().err
    certificate = json.loads((tmp_path / "mc" / "montecarlo.json").read_text())["slices"][SLICE]["axes"]["pitch"][
        "certificate"]
    assert code == 1 and certificate["bug"] and certificate["inside"] == 6 and certificate["inside_unstable"] >= 1
    assert re.search(r"BUG: T350 pitch: \d+ of 6 samples inside the region \|delta\| <= 2 ", err)
    page = montecarlo_section(load_montecarlo(tmp_path / "mc" / "montecarlo.json", 3.0)[SLICE], {"pitch": 18.9})
    assert "Monte Carlo dispersions beside mu" in page and "18.9" in page
    assert re.search(r'<td class="fail">BUG: \d+ of 6 inside unstable</td>', page)


def test_the_report_refuses_a_montecarlo_file_of_another_scale(tmp_path):
    path = tmp_path / "montecarlo.json"
    path.write_text(json.dumps({"samples": 5, "scale_uncertainty": 2.0, "slices": {}}))
    with pytest.raises(DatasetError, match="scale_uncertainty: found 2.0; expected 1"):
        load_montecarlo(path, 1.0)
    path.write_text("{")
    with pytest.raises(DatasetError, match="not JSON"):
        load_montecarlo(path, 1.0)


def one_paragraph(err):
    lines = [line for line in err.strip().splitlines() if line.strip()]
    return len(lines) == 1 and "Traceback" not in err


@pytest.mark.parametrize("extra, says", [
    (["--samples", "0"], "--samples 0: found no samples to draw"),
    (["--samples", "2", "--scheduler", "tcp://127.0.0.1:9"], "--scheduler tcp://127.0.0.1:9: found no Dask"),
], ids=["no-samples", "unreachable-scheduler"])
def test_bad_input_exits_2_with_one_paragraph(mini_case, tmp_path, capsys, extra, says):
    code = main(["montecarlo", str(mini_case), "--no-cache", "--out", str(tmp_path / "mc"), *extra])
    err = capsys.readouterr().err
    assert code == 2 and one_paragraph(err) and says in err


def test_an_unknown_distribution_exits_2_with_one_paragraph(mini_case, tmp_path, capsys):
    path = mini_case / "uncertainty" / "T10.toml"
    path.write_text(path.read_text().replace('percent = 20.0\n', 'percent = 20.0\ndistribution = "lognormal"\n', 1))
    code = main(["montecarlo", str(mini_case), "--samples", "5", "--no-cache", "--out", str(tmp_path / "mc")])
    err = capsys.readouterr().err
    assert code == 2 and one_paragraph(err)
    assert 'parameters[cm_alpha].distribution: found "lognormal"; expected "uniform" or "normal"' in err


def test_a_certificate_at_another_scale_is_refused(tmp_path, capsys):
    code = main(["montecarlo", str(CLASSIC_CASE), "--slices", SLICE, "--samples", "2", "--workers", "1",
                 "--no-cache", "--scale-uncertainty", "2", "--out", str(tmp_path / "mc"),
                 "--mu", str(mu_summary(tmp_path / "summary.json", 18.9))])
    err = capsys.readouterr().err
    assert code == 2 and one_paragraph(err) and "scale_uncertainty: found 1.0; expected 2" in err


def test_a_montecarlo_entry_travels_with_its_slice_page_task():
    """``report --montecarlo``: each slice's entry is an argument of its page task (so its key changes with
    it); a task without pages, or a report without the option, carries nothing more."""
    from robustlv.report.run import slice_tasks

    case = load_case(CLASSIC_CASE)
    entry = {"error": None, "axes": {}, "seed": 1}
    plain, = slice_tasks(case, [SLICE])
    shown, = slice_tasks(case, [SLICE], montecarlo={SLICE: entry})
    assert shown.args[:-1] == plain.args and shown.args[-1] == entry and shown.key != plain.key
    no_page, = slice_tasks(case, [SLICE], with_pages=False, montecarlo={SLICE: entry})
    assert len(no_page.args) == len(plain.args)


@pytest.mark.slow
def test_the_report_shows_the_montecarlo_beside_mu(tmp_path):
    """The whole path on T420 (10 frequencies): montecarlo with its own mu analysis, then the report's page."""
    assert main(["montecarlo", str(CLASSIC_CASE), "--slices", "T420", "--samples", "4", "--workers", "1",
                 "--points", "10", "--cache", str(tmp_path / "cache"), "--out", str(tmp_path / "mc")]) == 0
    assert main(["report", str(CLASSIC_CASE), "--slices", "T420", "--workers", "1", "--points", "10",
                 "--cache", str(tmp_path / "cache"), "--montecarlo", str(tmp_path / "mc" / "montecarlo.json"),
                 "--out", str(tmp_path / "report")]) == 0
    page = (tmp_path / "report" / "T420.html").read_text()
    assert "Monte Carlo dispersions beside mu" in page and "held on" in page
