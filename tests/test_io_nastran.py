"""Nastran SOL 103 outputs (.f06, punch, OP2) read against the closed form of a free-free Euler-Bernoulli beam.

The fixtures (tests/fixtures/nastran/make_beam.py) hold the modes of a
20-element finite-element beam written in the published Nastran layouts. The
independent answer is the continuous beam's closed form (Blevins, Formulas for
Natural Frequency and Mode Shape, table 8-1, free-free beam):

    cos(bL) cosh(bL) = 1,    omega = (bL)^2 sqrt(EI / (m L^4)),
    phi(x) = cosh(bx) + cos(bx) - s (sinh(bx) + sin(bx)),   s = (cosh bL - cos bL) / (sinh bL - sin bL),
    integral of m phi^2 dx = m L,

with the roots bL found here by brentq. Hermite-cubic elements converge as
h^4: 20 elements match the three lowest modes of each plane to 1e-4 in
frequency and 1e-3 (of the largest value) in shape and slope.
"""

import math
import pathlib

import numpy as np
import pytest
import scipy.optimize

import robustlv.cli.main as cli
from robustlv.data import load_case
from robustlv.errors import DatasetError
from robustlv.io import read_f06, read_nastran_modes, read_op2, read_punch
from robustlv.modes import scale_modes

FIXTURES = pathlib.Path(__file__).parent / "fixtures" / "nastran"
NOD = FIXTURES / "beam.nod"
LENGTH_IN, EI_XZ, EI_XY, MASS_PER_IN = 1200.0, 9.0e11, 9.0e11 * 1.44, 1.389
STATIONS_IN = (0.0, 240.0, 600.0, 1200.0)  # grid points 101, 105, 111, 121 of beam.nod


def roots(count):
    """bL of the first elastic free-free modes: cos x cosh x = 1 near (k + 1/2) pi."""
    return [scipy.optimize.brentq(lambda x: math.cos(x) * math.cosh(x) - 1, (k + 0.5) * math.pi - 0.5,
                                  (k + 0.5) * math.pi + 0.5) for k in range(1, count + 1)]


def closed_form(bl, length, mass_per_length, x):
    """Mass-normalised shape and slope phi / sqrt(m L), phi' / sqrt(m L) at stations ``x``."""
    b = bl / length
    s = (math.cosh(bl) - math.cos(bl)) / (math.sinh(bl) - math.sin(bl))
    x = np.asarray(x)
    shape = np.cosh(b * x) + np.cos(b * x) - s * (np.sinh(b * x) + np.sin(b * x))
    slope = b * (np.sinh(b * x) - np.sin(b * x) - s * (np.cosh(b * x) + np.cos(b * x)))
    norm = math.sqrt(mass_per_length * length)
    return shape / norm, slope / norm


def expected_modes():
    """(omega rad/s, plane) of the six lowest elastic modes, by frequency: 3 per plane."""
    out = []
    for ei, plane in ((EI_XZ, "xz"), (EI_XY, "xy")):
        out += [(bl**2 * math.sqrt(ei / (MASS_PER_IN * LENGTH_IN**4)), plane, bl) for bl in roots(3)]
    return sorted(out)


@pytest.mark.parametrize("suffix", ["f06", "pch", "op2"])
def test_modes_match_the_closed_form_beam(suffix):
    read = read_nastran_modes(FIXTURES / f"beam.{suffix}", NOD)
    assert read.rigid_body_modes == (1, 2, 3, 4)
    modal = read.modal
    assert modal.units == "nastran-in" and [n.node_id for n in modal.nodes] == [101, 105, 111, 121]
    for mode, (omega, plane, bl) in zip(modal.modes, expected_modes()):
        assert mode.frequency_rad_s == pytest.approx(omega, rel=1e-4)
        assert mode.generalized_mass == 1.0 and mode.damping == 0.005
        shape, slope = closed_form(bl, LENGTH_IN, MASS_PER_IN, STATIONS_IN)
        shapes, slopes = np.array(mode.shapes), np.array(mode.slopes)
        # Nastran's right-handed rotations: R2 = -dw/dx (w along z), R3 = +dv/dx (v along y)
        t, r, sign = (2, 1, -1.0) if plane == "xz" else (1, 2, 1.0)
        flip = np.sign(shapes[0, t] / shape[0])
        np.testing.assert_allclose(flip * shapes[:, t], shape, atol=1e-3 * abs(shape).max())
        np.testing.assert_allclose(flip * slopes[:, r], sign * slope, atol=1e-3 * abs(slope).max())
        assert np.all(shapes[:, [0, 3 - t]] == 0) and np.all(slopes[:, [0, 3 - r]] == 0)


def test_vehicle_units_match_the_closed_form_in_ft_and_slug():
    """After scale_modes (generalized mass x12, slopes x12): phi/sqrt(M) and phi'/sqrt(M) of the beam in ft, slug."""
    modal = scale_modes(read_nastran_modes(FIXTURES / "beam.f06", NOD).modal)
    length_ft, mass_slug_per_ft = LENGTH_IN / 12, MASS_PER_IN * 144  # lbf-s^2/in per in = 144 slug/ft
    omega, plane, bl = expected_modes()[0]
    mode = modal.modes[0]
    assert plane == "xz" and mode.generalized_mass == pytest.approx(12.0)
    shape, slope = closed_form(bl, length_ft, mass_slug_per_ft, np.array(STATIONS_IN) / 12)
    shapes, slopes = np.array(mode.shapes)[:, 2], np.array(mode.slopes)[:, 1]
    flip = np.sign(shapes[0] / shape[0])
    root = math.sqrt(mode.generalized_mass)
    np.testing.assert_allclose(flip * shapes / root, shape, atol=1e-3 * abs(shape).max())
    np.testing.assert_allclose(-flip * slopes / root, slope, atol=1e-3 * abs(slope).max())


def test_max_normalised_prints_carry_their_generalized_masses():
    """The .f06 and OP2 eigenvectors are NORM=MAX (largest component 1); the reader divides by sqrt(m)."""
    _, vectors = read_f06(FIXTURES / "beam.f06")
    _, binary = read_op2(FIXTURES / "beam.op2")
    _, punched = read_punch(FIXTURES / "beam.pch")
    for a, b, p in zip(vectors, binary, punched):
        assert max(abs(v) for row in a.grids.values() for v in row) == pytest.approx(1.0)
        assert a.generalized_mass == pytest.approx(b.generalized_mass, rel=1e-6) and p.generalized_mass == 1.0
        assert len(a.grids) == len(b.grids) == len(p.grids) == 21  # the page breaks of the .f06 included
        printed = np.array([a.grids[g] for g in sorted(a.grids)]) / math.sqrt(a.generalized_mass)
        mass_normalised = np.array([p.grids[g] for g in sorted(p.grids)])
        sign = np.sign(np.sum(printed * mass_normalised))  # an eigenvector's sign is arbitrary
        np.testing.assert_allclose(sign * printed, mass_normalised, atol=1e-6)


def bad_input(capsys, *args):
    assert cli.main(["modes", "list", *map(str, args)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    return err


def test_node_map_naming_a_missing_grid_point_exits_2(tmp_path, capsys):
    nod = tmp_path / "bad.nod"
    nod.write_text(NOD.read_text().replace("   111  ", "   199  "))
    for suffix in ("f06", "pch", "op2"):
        err = bad_input(capsys, "--mod", FIXTURES / f"beam.{suffix}", "--nod", nod)
        assert f"beam.{suffix}" in err and "grid point 199" in err and "LOX tank" in err


@pytest.mark.parametrize("suffix, keep", [("f06", 0.6), ("pch", 0.6), ("op2", 0.6), ("op2", 0.02)])
def test_truncated_file_exits_2_naming_it(tmp_path, capsys, suffix, keep):
    data = (FIXTURES / f"beam.{suffix}").read_bytes()
    cut = tmp_path / f"cut.{suffix}"
    cut.write_bytes(data[: int(keep * len(data))])
    err = bad_input(capsys, "--mod", cut, "--nod", NOD)
    assert str(cut) in err


def test_corrupt_and_empty_files_exit_2(tmp_path, capsys):
    noise = tmp_path / "noise.op2"
    noise.write_bytes(bytes(range(256)) * 4)
    assert "noise.op2" in bad_input(capsys, "--mod", noise, "--nod", NOD)
    text = tmp_path / "static.f06"
    text.write_text("1    A STATIC RUN\n  D I S P L A C E M E N T   V E C T O R\n")
    assert "R E A L   E I G E N V A L U E S" in bad_input(capsys, "--mod", text, "--nod", NOD)
    broken = tmp_path / "broken.f06"
    broken.write_text((FIXTURES / "beam.f06").read_text().replace("           105      G     0.0  ",
                                                                   "           105      G     *.*  ", 1))
    assert "grid point 105" in bad_input(capsys, "--mod", broken, "--nod", NOD)
    with pytest.raises(DatasetError, match="suffix"):
        read_nastran_modes(tmp_path / "modes.bdf", NOD)


def test_modes_commands_accept_nastran_outputs(capsys):
    assert cli.main(["modes", "list", "--mod", str(FIXTURES / "beam.op2"), "--nod", str(NOD),
                     "--damping", "0.01"]) == 0
    out = capsys.readouterr().out
    assert "8 modes at 4 nodes" in out and "rigid-body modes left out: 1, 2, 3, 4" in out and "0.0100" in out
    assert cli.main(["modes", "strength", "--mod", str(FIXTURES / "beam.f06"), "--nod", str(NOD),
                     "--map", str(FIXTURES / "beam_map.toml")]) == 0
    rows = capsys.readouterr().out.splitlines()[2:]
    # only the x-z plane modes (5, 7, 9, 11) move along z; the x-y ones have zero strength
    strengths = {int(r.split()[0]): float(r.split()[-1]) for r in rows}
    assert strengths[5] == 1.0 and strengths[6] == strengths[8] == 0.0 and strengths[7] > 0.0
    assert cli.main(["modes", "list", "--mod", str(pathlib.Path(__file__).parent / "fixtures" / "modal" / "beam5.mod"),
                     "--nod", str(pathlib.Path(__file__).parent / "fixtures" / "modal" / "beam5.nod"),
                     "--damping", "0.01"]) == 2


def test_select_writes_a_flex_set_from_a_punch_file(mini_case, capsys):
    """modes select --write from beam.pch: the slice's flex modes are the beam's two lowest x-z modes, in slug."""
    assert cli.main(["modes", "select", str(mini_case), "T10", "--mod", str(FIXTURES / "beam.pch"), "--nod", str(NOD),
                     "--map", str(FIXTURES / "beam_map.toml"), "--strongest", "2", "--write"]) == 0
    capsys.readouterr()
    modes = load_case(mini_case).slice("T10").flex_modes
    xz = [omega for omega, plane, _ in expected_modes() if plane == "xz"]
    assert [m.frequency_rad_s for m in modes] == pytest.approx(xz[:2], rel=1e-4)
    assert all(m.generalized_mass_slug == pytest.approx(12.0) and m.damping == 0.005 for m in modes)
