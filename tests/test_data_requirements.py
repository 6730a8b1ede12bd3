"""The ``[requirements]`` table of a design file and the ``qalpha_max_psf_rad`` load requirement.

Sources: the schema's defaults (the review figures the issue of record names: 6 dB / 30 deg rigid, 6 dB
gain-stabilised, 30 deg phase-stabilised, no Nichols zone entry, a disk-margin floor), the file as written,
and the load requirement's definition (allowed incidence = Q-alpha limit / Q-bar).
"""

import pytest
from conftest import CLASSIC_CASE

from robustlv.analysis import performance_scaling
from robustlv.data import load_case
from robustlv.data.design import MarginRequirements
from robustlv.errors import DatasetError


def test_defaults_are_the_review_figures(mini_case):
    r = load_case(mini_case).slice("T10").control_design.requirements
    assert r == MarginRequirements()
    assert (r.rigid_gain_db, r.rigid_phase_deg, r.mode_attenuation_db, r.mode_phase_deg) == (6.0, 30.0, 6.0, 30.0)
    assert not r.zone_entries_allowed and (r.zone_gain_db, r.zone_phase_deg) == (8.0, 40.0)
    assert r.disk_alpha_min > 0 and r.disk_skew == 0.0


def test_requirements_are_read_from_the_design_file(mini_case):
    path = mini_case / "design/T10.toml"
    path.write_text(path.read_text() + "\n[requirements]\nrigid_phase_deg = 35.0\ndisk_skew = 0.5\n")
    r = load_case(mini_case).slice("T10").control_design.requirements
    assert r.rigid_phase_deg == 35.0 and r.disk_skew == 0.5 and r.rigid_gain_db == 6.0


def test_an_unknown_requirement_is_named(mini_case):
    path = mini_case / "design/T10.toml"
    path.write_text(path.read_text() + "\n[requirements]\nrigid_phase = 35.0\n")
    with pytest.raises(DatasetError) as info:
        load_case(mini_case).slice("T10")
    assert "rigid_phase" in str(info.value) and "rigid_phase_deg" in str(info.value)


def test_t10_performance_is_a_load_requirement():
    """T10's design states a Q-alpha limit (35.1 psf rad, the max-Q design load); the performance channel divides
    Q alpha by it, i.e. allows 35.1 / Q-bar of incidence."""
    dataset = load_case(CLASSIC_CASE).slice("T10")
    fcs = dataset.control_design.fcs
    assert fcs.qalpha_max_psf_rad == pytest.approx(35.1)
    scaling = performance_scaling(dataset)
    assert scaling.incidence_max_rad == pytest.approx(35.1 / dataset.flight.qbar_psf)
    assert scaling.output_factor == pytest.approx(1 / 35.1)
