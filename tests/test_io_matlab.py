"""MATLAB .mat (and JSON) state spaces: robustlv export writes them, load_state_space reads them and MATLAB users' own.

Round trips compare with the system built directly (python-control's
StateSpace from robustlv.control / robustlv.analysis). The MATLAB-layout file is
written with scipy.io the way MATLAB stores a cell array of strings
(``StateName = {'x1'; 'x2'}`` is an n x 1 object array of char arrays) and a
scalar ``D``; the SISO example's transfer function 1 / (s + 2) is checked
against its closed-form frequency response.
"""

import json

import control
import numpy as np
import pytest
import scipy.io
from test_analysis_toy import OMEGA, toy_build, toy_close_for
from test_uncertainty_ifl import mini_t10

import robustlv.cli.main as cli
from robustlv.analysis import analyse_slice, control_layer_close, performance_scaling
from robustlv.analysis.performance import LOAD_OUTPUT
from robustlv.control import slice_loops
from robustlv.control.plant import analysis_vehicle
from robustlv.data import load_case
from robustlv.errors import DatasetError
from robustlv.io import load_state_space, save_variables
from robustlv.io.exports import mu_variables
from robustlv.uncertainty import dataset_at, extract_ifl

CASE = "cases/classic_lv"


@pytest.fixture(scope="module")
def t80():
    return load_case(CASE).slice("T80")


def same_system(loaded, built):
    for key in "ABCD":
        np.testing.assert_allclose(getattr(loaded, key), getattr(built, key), rtol=1e-15, atol=0)
    assert loaded.state_labels == built.state_labels and loaded.input_labels == built.input_labels
    assert loaded.output_labels == built.output_labels


@pytest.mark.parametrize("suffix", ["mat", "json"])
def test_model_round_trip(t80, tmp_path, capsys, suffix):
    out = tmp_path / f"T80_model.{suffix}"
    assert cli.main(["export", CASE, "T80", "--what", "model", "--out", str(out)]) == 0
    assert f"wrote {out}" in capsys.readouterr().out
    same_system(load_state_space(out), analysis_vehicle(t80))


def test_mat_layout_is_what_matlab_ss_takes(t80, tmp_path):
    out = tmp_path / "loop.mat"
    assert cli.main(["export", CASE, "T80", "--what", "loop", "--axis", "pitch", "--format", "mat",
                     "--out", str(out)]) == 0
    raw = scipy.io.loadmat(out)
    loop = slice_loops(t80).broken_loop("pitch")
    assert raw["StateName"].dtype == object and raw["StateName"].shape == (loop.nstates, 1)
    assert [str(x[0]) for x in raw["InputName"].ravel()] == ["pitch"]
    assert [str(x[0]) for x in raw["OutputName"].ravel()] == ["pitch_loop"]
    assert raw["A"].shape == (loop.nstates, loop.nstates) and str(raw["Axis"][0]) == "pitch"
    same_system(load_state_space(out), loop)


def matlab_like(path, **changes):
    """A .mat as MATLAB writes ss data: n x 1 cells of char arrays, a scalar D. G(s) = 1 / (s + 2), 2 states."""
    def cell(names):
        out = np.empty((len(names), 1), dtype=object)
        for k, name in enumerate(names):
            out[k, 0] = np.array([name])
        return out

    variables = {"A": np.array([[-2.0, 0.0], [0.0, -5.0]]), "B": np.array([[1.0], [0.0]]),
                 "C": np.array([[1.0, 3.0]]), "D": 0.0, "StateName": cell(["x_fast", "x_slow"]),
                 "InputName": cell(["u"]), "OutputName": cell(["y"]), "Notes": "saved by MATLAB R2024b"}
    variables.update(changes)
    variables = {k: v for k, v in variables.items() if v is not None}
    scipy.io.savemat(path, variables)
    return path


def test_reads_a_matlab_users_file(tmp_path):
    system = load_state_space(matlab_like(tmp_path / "user.mat"))
    assert system.state_labels == ["x_fast", "x_slow"] and system.input_labels == ["u"]
    assert system.output_labels == ["y"] and system.D.shape == (1, 1)
    # the second state is not driven: G(jw) = 1 / (jw + 2)
    w = np.array([0.0, 1.0, 10.0])
    response = control.frequency_response(system, w).complex.ravel()
    np.testing.assert_allclose(response, 1.0 / (1j * w + 2.0), rtol=1e-12)
    # a char matrix of names (MATLAB ['u1';'u2'] style) reads too
    chars = load_state_space(matlab_like(tmp_path / "chars.mat", StateName=np.array(["x_fast", "x_slow"])))
    assert chars.state_labels == ["x_fast", "x_slow"]


@pytest.mark.parametrize("changes, where", [
    ({"StateName": None}, "StateName"),
    ({"B": np.ones((3, 1))}, "B"),
    ({"A": np.array([[1j, 0], [0, 1]])}, "A"),
    ({"A": np.array([[np.nan, 0], [0, 1]])}, "A"),
    ({"InputName": np.array([["u"], ["v"]], dtype=object)}, "InputName"),
    ({"StateName": np.array([[np.array(["x"])], [np.array(["x"])]], dtype=object)}, "StateName"),
])
def test_bad_mat_files_name_the_variable(tmp_path, changes, where):
    with pytest.raises(DatasetError) as error:
        load_state_space(matlab_like(tmp_path / "bad.mat", **changes))
    assert str(error.value).startswith(f"{tmp_path / 'bad.mat'}: {where}:")


def test_not_a_mat_file(tmp_path):
    junk = tmp_path / "junk.mat"
    junk.write_bytes(b"not a MATLAB file at all" * 10)
    with pytest.raises(DatasetError, match="junk.mat"):
        load_state_space(junk)
    with pytest.raises(DatasetError, match="no such file"):
        load_state_space(tmp_path / "missing.mat")


def test_bad_export_arguments_exit_2(tmp_path, capsys):
    for args in (["--what", "loop"], ["--what", "loop", "--axis", "lateral"], ["--what", "lft", "--axis", "roll"],
                 ["--what", "model", "--axis", "pitch"]):
        assert cli.main(["export", CASE, "T80", *args, "--out", str(tmp_path / "x.mat")]) == 2
        err = capsys.readouterr().err
        assert "--axis" in err and "Traceback" not in err
    assert cli.main(["export", CASE, "T999", "--what", "model", "--out", str(tmp_path / "x.mat")]) == 2
    assert "T999" in capsys.readouterr().err
    assert not (tmp_path / "x.mat").exists()


def upper_lft_response(system, frequency, structure, deltas):
    """Fu(M, Delta)(jw) = M22 + M21 Delta (I - M11 Delta)^-1 M12, Delta = diag(delta_i I_ki) then 0 on performance."""
    n_wires = sum(-int(k) for k, _ in structure[:-1])
    a, b, c, d = (np.asarray(getattr(system, key)) for key in "ABCD")
    m = c @ np.linalg.solve(1j * frequency * np.eye(a.shape[0]) - a, b) + d
    delta = np.diag(np.concatenate([np.full(-int(k), x) for (k, _), x in zip(structure[:-1], deltas)]))
    m11, m12, m21, m22 = m[:n_wires, :n_wires], m[:n_wires, n_wires:], m[n_wires:, :n_wires], m[n_wires:, n_wires:]
    return m22 + m21 @ delta @ np.linalg.solve(np.eye(n_wires) - m11 @ delta, m12)


def test_lft_closed_with_a_parameter_matches_the_rebuilt_vehicle(t80, tmp_path):
    """Independent: the rebuilt (non-LFT) vehicle at the end of cm_alpha's range, closed by the FCS, scaled like M.

    cm_alpha enters the model affinely, so the LFT is exact there: Fu(M, Delta) with delta = 1 on its block and
    0 elsewhere is the rebuilt vehicle's scaled gust-to-qalpha response.
    """
    out = tmp_path / "lft.mat"
    assert cli.main(["export", CASE, "T80", "--what", "lft", "--axis", "pitch", "--out", str(out)]) == 0
    raw = scipy.io.loadmat(out)
    system = load_state_space(out)
    structure = raw["BlockStructure"]
    names = [str(x[0]) for x in raw["BlockNames"].ravel()]
    parameters = raw["Parameters"][0]
    assert names[-1] == "performance" and list(structure[-1]) == [1, 1]
    assert [str(p["Name"][0]) for p in parameters] == names[:-1]
    assert -structure[:-1, 0].sum() == len(system.input_labels) - 1 and system.input_labels[-1] == "gust"
    assert system.output_labels[-1] == "qalpha" and all(structure[:-1, 1] == 0)
    k = names.index("cm_alpha")
    low, nominal, high = (float(parameters[k][key].ravel()[0]) for key in ("Low", "Nominal", "High"))
    assert low < nominal < high
    # wires of block k are the inputs wp_cm_alpha[1..]: the mussv rows follow the input order
    first = -int(structure[:k, 0].sum())
    assert system.input_labels[first].startswith("wp_cm_alpha[")
    uncertain = [p for p in extract_ifl(t80, t80.uncertainty_set, build=analysis_vehicle).parameters
                 if p.name == "cm_alpha"]
    rebuilt = control_layer_close(t80)(analysis_vehicle(dataset_at(t80, uncertain, {"cm_alpha": 1.0})))
    scaling = performance_scaling(t80)
    for w in (0.3, 2.0, 12.0):
        deltas = [1.0 if name == "cm_alpha" else 0.0 for name in names[:-1]]
        lft = upper_lft_response(system, w, structure, deltas)[0, 0]
        i, o = rebuilt.input_labels.index("gust"), rebuilt.output_labels.index(LOAD_OUTPUT["pitch"])
        physical = control.frequency_response(rebuilt, [w]).complex[o, i, 0]
        assert lft == pytest.approx(physical * scaling.gust_ft_s * scaling.output_factor, rel=1e-6)


@pytest.fixture(scope="module")
def toy_robustness():
    dataset = mini_t10()
    return analyse_slice(dataset, build=toy_build, close=toy_close_for(dataset), omega=OMEGA, samples=0)


@pytest.mark.parametrize("file_format", ["mat", "json"])
def test_mu_result_round_trip(toy_robustness, tmp_path, file_format):
    """The exported sweeps and worst cases are the analysis record's, field by field."""
    assert any(axis.rs_worst_case is not None for axis in toy_robustness.axes.values())
    path = save_variables(tmp_path / f"mu.{file_format}", mu_variables(toy_robustness), file_format)
    if file_format == "mat":
        raw = scipy.io.loadmat(path, squeeze_me=True, struct_as_record=False)
        get = getattr
    else:
        raw = json.loads(path.read_text())
        get = dict.__getitem__
    for name, axis in toy_robustness.axes.items():
        exported = raw[name]
        for key, curve, peak in (("NP", axis.nominal_performance, axis.np_peak),
                                 ("RS", axis.robust_stability, axis.rs_peak),
                                 ("RP", axis.robust_performance, axis.rp_peak)):
            sweep = get(exported, key)
            for field, values in (("Omega", curve.omega), ("Upper", curve.upper), ("Lower", curve.lower)):
                np.testing.assert_allclose(np.ravel(get(sweep, field)), values, rtol=1e-15, atol=0)
            assert float(get(sweep, "PeakUpper")) == pytest.approx(peak.upper, rel=1e-15)
            assert float(get(sweep, "PeakFrequency")) == pytest.approx(peak.frequency_rad_s, rel=1e-15)
        case = axis.rs_worst_case
        if case is not None:
            worst = get(exported, "RSWorstCase")
            records = np.atleast_1d(get(worst, "Parameters"))
            assert [str(get(r, "Name")) for r in records] == [p.name for p in case.parameters]
            np.testing.assert_allclose([float(np.ravel(get(r, "Value"))[0]) for r in records],
                                       [p.value[0] for p in case.parameters], rtol=1e-15)
