"""The orbit of a burnout state, the target orbit, and the insertion that ``robustlv summary --json`` reports.

Independent checks: the elements from (r, V, gamma) against the eccentricity vector of the state in
Cartesian form, e = ((V^2 - mu/r) r_vec - (r_vec . v_vec) v_vec) / mu (Vallado, Fundamentals of
Astrodynamics and Applications, algorithm 9), and the circular speed sqrt(mu / r).
"""

import json
import math
import pathlib

import numpy as np
import pytest

from robustlv.casegen.orbit import (
    EARTH_EQUATORIAL_RADIUS_FT,
    EARTH_MU_FT3_S2,
    FT_PER_NMI,
    inclination_deg,
    orbit_of_state,
    perigee_velocity_ft_s,
)
from robustlv.cli.main import main

CASE = pathlib.Path(__file__).parent.parent / "cases" / "classic_lv"
KEYS = {"altitude_ft", "inertial_velocity_ft_s", "flight_path_deg", "perigee_nmi", "apogee_nmi", "inclination_deg"}


def _elements_by_eccentricity_vector(altitude_ft, velocity_ft_s, gamma_deg):
    r = EARTH_EQUATORIAL_RADIUS_FT + altitude_ft
    g = math.radians(gamma_deg)
    r_vec = np.array([r, 0.0, 0.0])
    v_vec = velocity_ft_s * np.array([math.sin(g), math.cos(g), 0.0])
    e_vec = ((velocity_ft_s ** 2 - EARTH_MU_FT3_S2 / r) * r_vec - r_vec.dot(v_vec) * v_vec) / EARTH_MU_FT3_S2
    e = np.linalg.norm(e_vec)
    p = np.linalg.norm(np.cross(r_vec, v_vec)) ** 2 / EARTH_MU_FT3_S2
    return ((p / (1 + e) - EARTH_EQUATORIAL_RADIUS_FT) / FT_PER_NMI,
            (p / (1 - e) - EARTH_EQUATORIAL_RADIUS_FT) / FT_PER_NMI)


def test_circular_speed_gives_a_circular_orbit():
    h = 100.0 * FT_PER_NMI
    v = math.sqrt(EARTH_MU_FT3_S2 / (EARTH_EQUATORIAL_RADIUS_FT + h))
    assert perigee_velocity_ft_s(100.0, 100.0) == pytest.approx(v, rel=1e-12)
    orbit = orbit_of_state(h, v, 0.0, 28.5)
    assert orbit.perigee_nmi == pytest.approx(100.0, abs=1e-6) and orbit.apogee_nmi == pytest.approx(100.0, abs=1e-6)


@pytest.mark.parametrize("altitude_ft, velocity_ft_s, gamma_deg", [(600000.0, 25700.0, 0.3), (550000.0, 25300.0, -1.2),
                                                                     (620000.0, 26500.0, 2.0)])
def test_elements_against_the_eccentricity_vector(altitude_ft, velocity_ft_s, gamma_deg):
    orbit = orbit_of_state(altitude_ft, velocity_ft_s, gamma_deg, 0.0)
    perigee, apogee = _elements_by_eccentricity_vector(altitude_ft, velocity_ft_s, gamma_deg)
    assert orbit.perigee_nmi == pytest.approx(perigee, abs=1e-6) and orbit.apogee_nmi == pytest.approx(apogee, abs=1e-6)


def test_perigee_speed_by_vis_viva_returns_the_apogee():
    v = perigee_velocity_ft_s(100.0, 300.0)
    orbit = orbit_of_state(100.0 * FT_PER_NMI, v, 0.0, 0.0)
    assert orbit.perigee_nmi == pytest.approx(100.0, abs=1e-6) and orbit.apogee_nmi == pytest.approx(300.0, abs=1e-6)


def test_inclination_of_a_planar_ascent():
    assert inclination_deg(28.5, 90.0) == pytest.approx(28.5)
    assert inclination_deg(28.5, 0.0) == pytest.approx(90.0)
    # cos i = cos(lat) sin(Az): 34.7 deg north along azimuth 135 deg
    assert inclination_deg(34.7, 135.0) == pytest.approx(math.degrees(math.acos(math.cos(math.radians(34.7))
                                                                                * math.sqrt(0.5))))


def test_an_escape_state_is_refused():
    with pytest.raises(ValueError, match="not on a closed orbit"):
        orbit_of_state(600000.0, 40000.0, 0.0, 0.0)


def test_summary_json_reports_the_insertion_into_the_target_orbit(capsys):
    # Trajectory: "stage 2 ends with orbit insertion", 100 nmi circular at the launch site's latitude
    assert main(["summary", str(CASE), "--json"]) == 0
    insertion = json.loads(capsys.readouterr().out)["insertion"]
    target = insertion["target"]
    assert set(insertion) == KEYS | {"target"} and set(target) == KEYS
    assert target["perigee_nmi"] == target["apogee_nmi"] == 100.0 and target["flight_path_deg"] == 0.0
    assert target["inclination_deg"] == pytest.approx(28.5) and insertion["inclination_deg"] == pytest.approx(28.5)
    assert insertion["perigee_nmi"] == pytest.approx(100.0, abs=1.0)
    assert insertion["apogee_nmi"] == pytest.approx(100.0, abs=1.0)
    assert insertion["altitude_ft"] == pytest.approx(target["altitude_ft"], abs=2000.0)
    assert insertion["inertial_velocity_ft_s"] == pytest.approx(target["inertial_velocity_ft_s"], abs=5.0)
    assert abs(insertion["flight_path_deg"]) < 0.05


def test_summary_without_an_orbit_has_no_insertion(mini_case, capsys):
    assert main(["summary", str(mini_case), "--json"]) == 0
    assert "insertion" not in json.loads(capsys.readouterr().out)


def test_an_orbit_plane_the_planar_ascent_cannot_reach_is_a_clear_error(tmp_path):
    from robustlv.casegen.description import read_description
    from robustlv.errors import DatasetError
    text = (CASE / "vehicle_description.toml").read_text(encoding="utf-8")
    assert "\ninclination_deg = 28.5 " in text
    path = tmp_path / "vehicle_description.toml"
    path.write_text(text.replace("\ninclination_deg = 28.5 ", "\ninclination_deg = 51.6 "), encoding="utf-8")
    with pytest.raises(DatasetError, match=r"orbit\.inclination_deg.*51\.6.*28\.50 deg"):
        read_description(path)
