"""Regenerating classic_lv from its description reproduces the committed files byte for byte."""

import pathlib

import pytest

import robustlv
from robustlv.casegen.writer import write_case

CASE = pathlib.Path(__file__).parent.parent / "cases" / "classic_lv"


@pytest.fixture(scope="module")
def regenerated(tmp_path_factory):
    out = tmp_path_factory.mktemp("classic_lv")
    return out, write_case(CASE, out)


def test_regeneration_is_byte_identical(regenerated):
    out, written = regenerated
    assert len(written) > 40
    for path in written:
        relative = path.relative_to(out)
        assert (CASE / relative).read_bytes() == path.read_bytes(), f"{relative} differs from the committed file"
    assert not (out / "uncertainty").exists() and not (out / "design").exists()


def test_every_generated_file_names_its_source_and_version(regenerated):
    _, written = regenerated
    for path in written:
        head = path.read_text(encoding="utf-8").splitlines()[:3]
        assert any(f"robustlv {robustlv.__version__}" in line and "vehicle_description.toml" in line
                   for line in head), path.name


def test_no_stale_generated_files(regenerated):
    # Files in the generated folders that the generator no longer writes would be read by nobody and mislead.
    out, written = regenerated
    made = {p.relative_to(out) for p in written}
    for folder in ("slices", "stage1", "stage2", "structure", "modes"):
        for path in (CASE / folder).iterdir():
            assert path.relative_to(CASE) in made, f"{path.relative_to(CASE)} is not generated any more"
