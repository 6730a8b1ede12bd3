"""Regenerating a bundled case (classic_lv, solid_lv) from its description reproduces the committed files,
on any machine.

The generator writes every float rounded to 6 significant digits (``robustlv.casegen.toml_text``), so a
regeneration on another CPU may differ from the committed text only where a value lies within a few ulps
of a rounding boundary. The test therefore compares each file in two parts: the text with its numbers
masked must be identical byte for byte (keys, order, names, layout, comments), and every number must
agree with the committed one to the precision it was written at: one unit in the 6th significant digit
for a value, one unit in the last written digit for a number inside a descriptive string or comment
(written with a fixed number of decimals, e.g. the Q-bar of a slice title).
"""

import math
import pathlib
import re

import pytest

import robustlv
from robustlv.casegen.toml_text import SIGNIFICANT_DIGITS, number
from robustlv.casegen.writer import write_case

CASES = pathlib.Path(__file__).parent.parent / "cases"

# A number standing alone: not part of a name (T80, stage1, fill053) or a dotted version (0.1.0).
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?(?![\w.])")
QUOTED = re.compile(r'"(?:[^"\\]|\\.)*"')


def _tokens(text):
    """(masked text, [(number text, is descriptive)]) of a file: numbers outside strings and comments are
    values, those inside are descriptive text."""
    masked, numbers = [], []
    for line in text.splitlines():
        spans = [(0, len(line))] if line.lstrip().startswith("#") else [m.span() for m in QUOTED.finditer(line)]

        def mask(match, spans=spans):
            numbers.append((match.group(), any(a <= match.start() < b for a, b in spans)))
            return "<n>"

        masked.append(NUMBER.sub(mask, line))
    return "\n".join(masked), numbers


def _last_digit_unit(token):
    mantissa, _, exponent = token.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def _agree(committed, regenerated, descriptive):
    a, b = float(committed), float(regenerated)
    if descriptive:
        return abs(a - b) <= 1.0001 * max(_last_digit_unit(committed), _last_digit_unit(regenerated))
    largest = max(abs(a), abs(b))
    if largest == 0.0:
        return True
    unit = 10.0 ** (math.floor(math.log10(largest)) - (SIGNIFICANT_DIGITS - 1))
    return abs(a - b) <= 1.0001 * unit


@pytest.fixture(scope="module", params=["classic_lv", "solid_lv"])
def regenerated(request, tmp_path_factory):
    case = CASES / request.param
    out = tmp_path_factory.mktemp(request.param)
    return case, out, write_case(case, out)


def test_regeneration_reproduces_the_committed_case(regenerated):
    case, out, written = regenerated
    assert len(written) > 40
    for path in written:
        relative = path.relative_to(out)
        committed_text, committed_numbers = _tokens((case / relative).read_text(encoding="utf-8"))
        new_text, new_numbers = _tokens(path.read_text(encoding="utf-8"))
        assert committed_text == new_text, f"{relative}: the text around the numbers differs from the committed file"
        for (old, descriptive), (new, _) in zip(committed_numbers, new_numbers):
            assert _agree(old, new, descriptive), f"{relative}: {new} regenerated against {old} committed"
    assert not (out / "uncertainty").exists() and not (out / "design").exists()


def test_written_numbers_carry_six_significant_digits():
    # The precision the comparison above relies on.
    assert number(516.237965) == number(516.237962) == "516.238"
    assert number(2.0) == "2.0" and number(1.23456789e-7) == "1.23457e-07" and number(-0.0) == "0.0"


def test_agreement_is_one_unit_in_the_written_precision():
    assert _agree("516.238", "516.237", False) and not _agree("516.238", "516.236", False)
    assert _agree("4.2", "4.20001", False) and not _agree("4.2", "4.3", False)
    assert _agree("516.2", "516.3", True) and not _agree("516.2", "516.4", True)
    masked, numbers = _tokens('title = "T80, Q-bar 516.2 psf"\nx = [1.5, -2e-05]\n# 12 modes, robustlv 0.1.0')
    assert masked == 'title = "T80, Q-bar <n> psf"\nx = [<n>, <n>]\n# <n> modes, robustlv 0.1.0'
    assert numbers == [("516.2", True), ("1.5", False), ("-2e-05", False), ("12", True)]


def test_every_generated_file_names_its_source_and_version(regenerated):
    _, _, written = regenerated
    for path in written:
        head = path.read_text(encoding="utf-8").splitlines()[:3]
        assert any(f"robustlv {robustlv.__version__}" in line and "vehicle_description.toml" in line
                   for line in head), path.name


def test_no_stale_generated_files(regenerated):
    # Files in the generated folders that the generator no longer writes would be read by nobody and mislead.
    case, out, written = regenerated
    made = {p.relative_to(out) for p in written}
    for folder in ("slices", "stage1", "stage2", "structure", "modes"):
        for path in (case / folder).iterdir():
            assert path.relative_to(case) in made, f"{path.relative_to(case)} is not generated any more"
