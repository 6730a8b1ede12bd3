"""``robustlv design``'s robustness lines: one task per axis of the design before and after the weights change.

Source: :func:`robustlv.analysis.analyse_slice` of both axes at once, an independent run of the whole analysis:
an axis analysed alone (``axes=``) gives the figures it has there, so the design command's per-axis tasks show
what the report and ``robustlv check`` show. On the bundled max-Q slice with its uncertainty set cut to three
parameters (mass, cm_alpha, cn_beta: pitch has the first two, lateral the first and the last), to keep the
four analyses to seconds.
"""

import shutil

import pytest
from conftest import CLASSIC_CASE

from robustlv.analysis import analyse_slice
from robustlv.cli.main import main
from robustlv.data import load_case
from robustlv.errors import RobustlvError

KEPT = {"mass", "cm_alpha", "cn_beta"}


@pytest.fixture(scope="module")
def max_q_case(tmp_path_factory):
    target = tmp_path_factory.mktemp("design") / "classic_lv"
    shutil.copytree(CLASSIC_CASE, target)
    for parameter in load_case(target).slice("T80").uncertainty_set.parameters:
        if parameter.name not in KEPT:
            assert main(["uncertainty", "remove", str(target), "T80", parameter.name]) == 0
    assert {p.name for p in load_case(target).slice("T80").uncertainty_set.parameters} == KEPT
    return target


def test_each_axis_line_is_the_figure_of_the_analysis_of_both_axes(max_q_case, capsys):
    capsys.readouterr()
    assert main(["design", str(max_q_case), "T80", "--weight", "q.alpha=3", "--workers", "1", "--no-cache"]) == 0
    out = capsys.readouterr().out.splitlines()
    before = out[out.index("robustness before:") + 1:out.index("robustness after:")]
    after = out[out.index("robustness after:") + 1:]
    both = analyse_slice(load_case(max_q_case).slice("T80"), samples=0, region=False, sensitivity=False)
    assert before == [f"  {axis}: RS mu {a.rs_peak.upper:.4g} at {a.rs_peak.frequency_rad_s:.3g} rad/s, "
                      f"RP mu {a.rp_peak.upper:.4g} at {a.rp_peak.frequency_rad_s:.3g} rad/s"
                      for axis, a in both.axes.items()]
    assert [line.split(":")[0] for line in after] == ["  pitch", "  lateral"] and after != before


def test_an_axis_alone_and_an_unknown_axis(max_q_case):
    dataset = load_case(max_q_case).slice("T80")
    alone = analyse_slice(dataset, samples=4, region=False, sensitivity=False, axes=("lateral",))
    assert list(alone.axes) == ["lateral"] and set(alone.sampling.radius) == {"mass", "cn_beta"}
    with pytest.raises(RobustlvError, match="found axes \\['roll'\\]; expected one or more of pitch, lateral"):
        analyse_slice(dataset, axes=("roll",))
