"""The bundled case classic_lv reproduces the figures marked (assert) in REFERENCE-FIGURES.md.

Source of every number: shared/design/REFERENCE-FIGURES.md (the reference document's
worked example of a classic two-stage launch vehicle); each test names its row.
"""

import math
import pathlib

import numpy as np
import pytest

import robustlv
from robustlv.casegen.modal_files import read_mod

CASE = pathlib.Path(__file__).parent.parent / "cases" / "classic_lv"
STAGE1 = ["T10", "T30", "T60", "T80", "T100", "T120", "T140", "T166"]
STAGE2 = ["T180", "T280", "T350", "T420", "T490"]


@pytest.fixture(scope="module")
def case():
    return robustlv.load_case(CASE)


def test_slices_and_stages(case):
    assert case.slice_names == STAGE1 + STAGE2
    assert [case.slice(n).stage for n in case.slice_names] == [1] * 8 + [2] * 5


@pytest.mark.parametrize("name", STAGE1)
def test_stage1_has_8_tvc_engines_and_a_fixed_centre_engine(case, name):
    # Vehicle: "9: 8 peripheral gimballing in pitch and yaw (TVC), 1 centre fixed (no gimbal, no throttle)"
    s = case.slice(name)
    assert len(s.engines) == 9
    tvc = [e for e in s.engines if e.gimbal_pitch and e.gimbal_yaw]
    fixed = [e for e in s.engines if not (e.gimbal_pitch or e.gimbal_yaw)]
    assert len(tvc) == 8 and len(fixed) == 1
    assert not fixed[0].throttle and np.hypot(*fixed[0].position_ft[1:]) == 0.0
    assert all(np.hypot(*e.position_ft[1:]) > 0 for e in tvc)


def test_stage1_tvc_thrust_at_t10(case):
    # Vehicle: "stage-1 TVC thrust per engine at T=10 s: 22,803 lbf, 1 %"
    for engine in case.slice("T10").tvc_engines:
        assert engine.thrust_lbf == pytest.approx(22803.0, rel=0.01)


@pytest.mark.parametrize("name", STAGE2)
def test_stage2_main_engine(case, name):
    # Vehicle: "stage-2 main engine: one TVC engine, 29,750-30,000 lbf, gimbals in pitch and yaw, 1 %"
    s = case.slice(name)
    assert len(s.engines) == 1
    engine = s.engines[0]
    assert engine.gimbal_pitch and engine.gimbal_yaw
    assert 29750.0 * 0.99 <= engine.thrust_lbf <= 30000.0 * 1.01


@pytest.mark.parametrize("name", STAGE2)
def test_stage2_rcs_layout(case, name):
    # Vehicle: "4 bidirectional thrusters, +-3 lbf each, tangential, roll control; + nozzles of
    # left/right along -z, of top/bottom along -y" (reference document section 3.1)
    jets = case.slice(name).rcs_jets
    assert len(jets) == 4
    for jet in jets:
        assert jet.bidirectional and jet.thrust_lbf == 3.0
        _, y, z = jet.position_ft
        side = abs(y) > abs(z)
        expected = (0.0, 0.0, -1.0) if side else (0.0, -1.0, 0.0)
        assert tuple(jet.force_direction) == expected
        roll_arm = np.cross(jet.position_ft, jet.force_direction)[0]
        assert abs(roll_arm) == pytest.approx(np.hypot(y, z))
    quadrants = sorted((round(float(np.sign(j.position_ft[1]))), round(float(np.sign(j.position_ft[2]))))
                       for j in jets)
    assert quadrants == [(-1, 0), (0, -1), (0, 1), (1, 0)]


@pytest.mark.parametrize("name", STAGE1 + STAGE2)
def test_pitch_equals_yaw(case, name):
    # Vehicle: "cross-section cylindrical: pitch and yaw dynamics identical"
    s = case.slice(name)
    assert s.mass.iyy_slug_ft2 == s.mass.izz_slug_ft2
    assert s.aero.cz_alpha_per_rad == s.aero.cy_beta_per_rad
    assert s.aero.cm_alpha_per_rad == -s.aero.cn_beta_per_rad
    assert s.aero.cmq_per_rad == s.aero.cnr_per_rad
    for mode_pitch, mode_yaw in zip(s.used_flex_modes[::2], s.used_flex_modes[1::2]):
        assert mode_pitch.frequency_rad_s == mode_yaw.frequency_rad_s
        imu_p, imu_y = mode_pitch.points["imu"], mode_yaw.points["imu"]
        assert imu_p.shape[2] == imu_y.shape[1] and imu_p.slope[1] == -imu_y.slope[2]


QBAR = {"T30": (90.0, 0.05), "T60": (416.0, 0.05), "T80": (530.0, 0.05), "T100": (360.0, 0.05),
        "T120": (155.0, 0.05), "T140": (47.0, 0.10), "T166": (6.0, 0.20)}


@pytest.mark.parametrize("name", sorted(QBAR))
def test_qbar_at_the_stage1_slices(case, name):
    # Trajectory, stage 1: Q-bar at the time slices
    value, tol = QBAR[name]
    assert case.slice(name).flight.qbar_psf == pytest.approx(value, rel=tol)


def test_max_q_of_stage1(case):
    # Trajectory, stage 1: "T80 (max-Q) 530, the maximum of stage 1; max-Q within 75-85 s"
    trajectory = case.stage(1).trajectory
    k = int(np.argmax(trajectory.qbar_psf))
    assert 75.0 <= trajectory.time_s[k] <= 85.0
    assert trajectory.qbar_psf[k] == pytest.approx(530.0, rel=0.05)
    assert max(case.slice(n).flight.qbar_psf for n in STAGE1) == case.slice("T80").flight.qbar_psf


def test_stage2_disturbance_torques(case):
    # Static analysis: "stage-2 external disturbance torques: 1,000 ft-lb pitch and yaw, 10 ft-lb roll"
    assert case.stage(2).trajectory.disturbance_torque_ft_lbf == (10.0, 1000.0, 1000.0)


def _time_to_double(s):
    m_alpha = s.flight.qbar_psf * s.aero.ref_area_ft2 * s.aero.ref_length_ft * s.aero.cm_alpha_per_rad \
        / s.mass.iyy_slug_ft2
    return math.log(2.0) / math.sqrt(m_alpha)


def test_stage2_qbar_is_largest_at_its_start_and_small(case):
    # Trajectory: stage-2 Q-bar "largest at its start and small: ... about 0.5 psf" (within a factor of 2)
    qbar = case.stage(2).trajectory.qbar_psf
    assert max(qbar) == qbar[0] and 0.25 <= qbar[0] <= 1.0
    assert case.slice("T180").flight.qbar_psf == pytest.approx(qbar[0], rel=1e-4)


def test_time_to_double(case):
    # Static analysis: "min T2 = 0.5 s, at max-Q"; stage 2: "T2 about 4 s after separation"
    t2 = {n: _time_to_double(case.slice(n)) for n in STAGE1}
    assert min(t2, key=t2.get) == "T80" and t2["T80"] == pytest.approx(0.5, rel=0.05)
    assert _time_to_double(case.slice("T180")) == pytest.approx(4.0, rel=0.15)


def test_slosh_frequency_and_reference_damping(case):
    # Slosh and flexibility: 1-g frequency 3.11 / 3.12 rad/s; damping per slice (T280: "LOX 0.002 unstable,
    # 0.03 stabilises": the case carries the baffled 0.03 that the reference's final T280 analysis uses)
    for name in STAGE1 + STAGE2:
        for slosh in case.slice(name).slosh:
            assert slosh.frequency_1g_rad_s == (3.11 if name in STAGE1 else 3.12)
    damping = {("T10", "LH2"): 0.001, ("T10", "LOX"): 0.005, ("T30", "LOX"): 0.015, ("T30", "LH2"): 0.01,
               ("T60", "LOX"): 0.018, ("T100", "LOX"): 0.015, ("T120", "LOX"): 0.01, ("T140", "LOX"): 0.01,
               ("T280", "LOX"): 0.03, ("T420", "LOX"): 0.02, ("T490", "LOX"): 0.001, ("T490", "LH2"): 0.001}
    for (name, tank), zeta in damping.items():
        assert {s.name: s.damping for s in case.slice(name).slosh}[tank] == zeta


def test_stage2_t180_modal_file_has_12_modes_at_8_nodes(case):
    # Slosh and flexibility: "modal data, stage 2 T180: 12 modes at 8 nodes; zeta = 0.005 for all"
    files = sorted((CASE / "structure").glob("stage2_T180_*.mod"))
    assert len(files) == 1
    frames = read_mod(files[0].read_text(encoding="utf-8"))
    assert len(frames) == 12 and all(len(f.translations) == 8 for f in frames)
    assert all(f.damping == 0.005 for f in frames)


def test_engine_rocking_mode_near_50_rad_s(case):
    # Slosh and flexibility: "engine mounting / rocking mode about 48.5-50 rad/s" (max-Q set)
    frequencies = [m.frequency_rad_s for m in case.slice("T80").flex_modes]
    assert any(48.0 <= w <= 50.5 for w in frequencies)


def test_stage_separation_and_fairing_jettison(case):
    # Vehicle: "stage separation ~ 170 s" (reference section 2.2.8: separation where Q-bar is about 6 psf),
    # stage 2 ignites after a coast at T180, its first slice; "fairing separation t = 206 s (step in XCG)"
    stage1, stage2 = case.stage(1).trajectory, case.stage(2).trajectory
    assert stage1.time_s[-1] == pytest.approx(170.0, abs=1.0)
    assert stage2.time_s[0] == pytest.approx(180.0, abs=0.01) and stage2.thrust_lbf[0] > 29000.0
    t = np.array(stage2.time_s)
    m = np.array(stage2.mass_slug)
    k = int(np.searchsorted(t, 206.0))
    drop = m[k - 1] - m[k]
    flow = m[k - 2] - m[k - 1]
    assert t[k] == 206.0 and drop > 10.0 * flow
    masses = np.array(case.stage(2).mass_table.mass_slug)
    cg = np.array(case.stage(2).mass_table.cg_x_ft)
    step = int(np.argmax(-np.diff(masses)))
    # the fairing mass; each side a difference of masses written to 6 digits (0.01 slug at 1,000 slug)
    assert masses[step] - masses[step + 1] == pytest.approx(drop - flow, abs=0.03)
    assert cg[step + 1] < cg[step] - 0.5  # the CG jumps aft when the fairing leaves
