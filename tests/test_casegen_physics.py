"""casegen's slosh, mass-property and modal-file routines against independent results."""

import math
import pathlib

import numpy as np
import pytest

import robustlv
from robustlv.casegen.mass_properties import MassItem, mass_state
from robustlv.casegen.modal_files import read_mod
from robustlv.casegen.slosh import XI_1, slosh_mass_fraction, slosh_mass_height_ft

CASE = pathlib.Path(__file__).parent.parent / "cases" / "classic_lv"


def test_slosh_fraction_limits():
    # Abramson (NASA SP-106, 1966), flat-bottomed cylinder: deep tanks m1/m -> 2 R / (xi (xi^2-1) h);
    # the Bessel root xi_1 = 1.8412 is the first zero of J1'.
    assert slosh_mass_fraction(50.0, 2.0) == pytest.approx(2.0 * 2.0 / (XI_1 * (XI_1 ** 2 - 1.0) * 50.0), rel=1e-9)
    # Shallow tanks: tanh(x) ~ x gives m1/m -> 2 / (xi^2 - 1) = 0.8445
    assert slosh_mass_fraction(1e-4, 6.0) == pytest.approx(2.0 / (XI_1 ** 2 - 1.0), rel=1e-6)
    # Deep tanks: the sloshing mass sits 2R/xi below the free surface; shallow: at the bottom.
    assert 0.5 * 60.0 - slosh_mass_height_ft(60.0, 3.0) == pytest.approx(2 * 3.0 / XI_1, rel=1e-9)
    assert slosh_mass_height_ft(1e-3, 6.0) == pytest.approx(-0.5e-3, rel=1e-6)


def test_mass_state_against_brute_force_discretisation():
    # Parallel-axis sums against 20,000 point masses per item (with the items' own radial inertia added).
    items = [MassItem("a", 10.0, -2.0, -12.0, 40.0, 20.0), MassItem("b", 3.0, -30.0, -30.0, 0.0, 0.0),
             MassItem("c", 7.0, -5.0, -9.0, 14.0, 7.0)]
    state = mass_state(items)
    xs, ms = [], []
    for item in items:
        n = 20000
        edges = np.linspace(item.x_aft_ft, item.x_forward_ft, n + 1)
        xs.append(0.5 * (edges[1:] + edges[:-1]))
        ms.append(np.full(n, item.mass_slug / n))
    x, m = np.concatenate(xs), np.concatenate(ms)
    cg = np.sum(m * x) / np.sum(m)
    iyy = np.sum(m * (x - cg) ** 2) + sum(i.it_slug_ft2 for i in items)
    assert state.mass_slug == pytest.approx(20.0)
    assert state.cg_x_ft == pytest.approx(cg, rel=1e-12)
    assert state.iyy_slug_ft2 == pytest.approx(iyy, rel=1e-7)
    assert state.ixx_slug_ft2 == pytest.approx(54.0)


def test_selected_flex_set_is_the_modal_file_in_vehicle_units():
    # modes/T180.toml against structure/stage2_T180_*.mod and .nod: generalized mass x 12 (lb-s^2/in -> slug),
    # rotations x 12 (rad/in -> rad/ft), translations unchanged; the IMU reads the IMU node.
    s = robustlv.load_case(CASE).slice("T180")
    mod = sorted((CASE / "structure").glob("stage2_T180_*.mod"))[0]
    frames = {f.number: f for f in read_mod(mod.read_text(encoding="utf-8"))}
    nodes = [line for line in mod.with_suffix(".nod").read_text(encoding="utf-8").splitlines()
             if not line.startswith("#")]
    imu = next(k for k, line in enumerate(nodes) if '"IMU"' in line)
    # Nastran mass normalisation (reference figures: generalized mass 1, in lb-s^2/in): 12 slug in vehicle units
    assert {f.generalized_mass_lb_s2_in for f in frames.values()} == {1.0}
    for mode in s.flex_modes:
        frame = frames[mode.number]
        # both files hold 6 significant digits (robustlv.casegen.toml_text), in different units
        assert mode.generalized_mass_slug == pytest.approx(12.0 * frame.generalized_mass_lb_s2_in, rel=2e-5)
        assert mode.frequency_rad_s == pytest.approx(frame.frequency_rad_s, rel=2e-5)
        np.testing.assert_allclose(mode.points["imu"].slope, 12.0 * np.array(frame.rotations_per_in[imu]),
                                   rtol=2e-5, atol=1e-12)
        np.testing.assert_allclose(mode.points["imu"].shape, frame.translations[imu], rtol=2e-5, atol=1e-12)
    assert math.isclose(s.flex_modes[0].damping, 0.005)


def test_tangent_ogive_volume_and_planform_against_closed_forms():
    # Tangent ogive of length L, base radius R, arc radius rho = (R^2 + L^2) / (2 R):
    # V = pi (rho^2 L - L^3 / 3 - (rho - R) rho^2 asin(L / rho)), planform A = rho^2 asin(L / rho) - (rho - R) L
    # (integrals of pi y^2 and 2 y with y = sqrt(rho^2 - (L - x)^2) + R - rho; sqrt(rho^2 - L^2) = rho - R).
    from robustlv.casegen.aero import (
        BodyGeometry,
        nose_centre_of_pressure_ft,
        nose_volume_ft3,
        planform,
    )

    length, radius = 22.0, 6.25
    rho = (radius ** 2 + length ** 2) / (2.0 * radius)
    volume = math.pi * (rho ** 2 * length - length ** 3 / 3.0 - (rho - radius) * rho ** 2 * math.asin(length / rho))
    area = rho ** 2 * math.asin(length / rho) - (rho - radius) * length
    body = BodyGeometry(length_ft=length, diameter_ft=2.0 * radius, nose_length_ft=length)
    assert nose_volume_ft3(body) == pytest.approx(volume, rel=1e-6)
    assert planform(body)[0] == pytest.approx(area, rel=1e-6)
    # slender-body centre of pressure l - V / S_base
    assert nose_centre_of_pressure_ft(body) == pytest.approx(length - volume / (math.pi * radius ** 2), rel=1e-6)


def _cylinder_frequency_1g(height_ft, radius_ft):
    # Abramson (NASA SP-106, 1966), first antisymmetric mode of a flat-bottomed cylinder at 1 g.
    return math.sqrt(XI_1 * 9.80665 / 0.3048 / radius_ft * math.tanh(XI_1 * height_ft / radius_ft))


def test_t350_pendulum_is_three_quarters_of_the_tank_radius_at_the_tanks_own_frequency():
    # Non-linear slosh (T350): "pendulum length about 3/4 of tank radius"; slosh frequency 3.12 rad/s at 1 g.
    # The pendulum of the case's frequency, l = g0 / w^2, against the tank it swings in; and the cylinder's own
    # first mode at the LOX depth of T350 (h = m / (rho pi R^2) of the liquid) against the case's 3.12 rad/s.
    from robustlv.casegen.description import read_description
    from robustlv.casegen.mass_properties import liquid_height_ft, tank_loads
    from robustlv.casegen.trajectory import (
        point_at,
        remaining_fraction,
        simulate_ascent,
    )
    description = read_description(CASE / "vehicle_description.toml")
    lox = {t.name: t for t in description.stage2.tanks}["LOX"]
    t350 = robustlv.load_case(CASE).slice("T350")
    slosh = {s.name: s for s in t350.slosh}["LOX"]
    length = 9.80665 / 0.3048 / slosh.frequency_1g_rad_s ** 2
    assert slosh.tank_radius_ft == lox.radius_ft
    assert length / lox.radius_ft == pytest.approx(0.75, abs=0.05)
    ascent = simulate_ascent(description)
    fill = remaining_fraction(description, point_at([p for p in ascent if p.stage == 2], 350.0))
    height = liquid_height_ft(description, lox, tank_loads(description, 2, fill)["LOX"])
    assert _cylinder_frequency_1g(height, lox.radius_ft) == pytest.approx(slosh.frequency_1g_rad_s, rel=0.03)
