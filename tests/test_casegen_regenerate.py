"""Regenerating classic_lv from its description reproduces the committed files byte for byte."""

import pathlib

from robustlv.casegen.writer import write_case

CASE = pathlib.Path(__file__).parent.parent / "cases" / "classic_lv"


def test_regeneration_is_byte_identical(tmp_path):
    written = write_case(CASE, tmp_path)
    assert len(written) > 40
    for path in written:
        relative = path.relative_to(tmp_path)
        assert (CASE / relative).read_bytes() == path.read_bytes(), f"{relative} differs from the committed file"
    assert not (tmp_path / "uncertainty").exists() and not (tmp_path / "design").exists()


def test_every_generated_file_names_its_source_and_version(tmp_path):
    import robustlv

    for path in write_case(CASE, tmp_path):
        head = path.read_text(encoding="utf-8").splitlines()[:3]
        assert any(f"robustlv {robustlv.__version__}" in line and "vehicle_description.toml" in line
                   for line in head), path.name
