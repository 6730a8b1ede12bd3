"""The content-addressed result cache: keys that change exactly when a slice's inputs change, damaged entries
recomputed, and the report saying which slices came from the cache.

Keys are checked on a private copy of the mini case, edited one dependency at a
time; the end-to-end runs use its T10 slice (about half a second in this
process) and its T60 slice (no design: an outcome with an error, cached as well).
"""

import pathlib

import pytest

import robustlv
from robustlv.cli.main import main
from robustlv.data import load_case
from robustlv.report.run import slice_runs, slice_tasks
from robustlv.runner import ResultCache, content_key

POINTS = 10


def t10_key(case_folder, **options):
    return slice_tasks(load_case(case_folder), ["T10"], **{"with_pages": False, "points": POINTS, **options})[0].key


def edit(path, old, new):
    text = path.read_text()
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, 1))


def test_an_unrelated_edit_keeps_the_key(mini_case):
    before = t10_key(mini_case)
    edit(mini_case / "slices" / "T10.toml", 'title = "Shortly after lift-off"',
         '# a note on the slice\ntitle = "Shortly after lift-off"')
    edit(mini_case / "slices" / "T60.toml", "qbar_psf = 450.0", "qbar_psf = 460.0")
    edit(mini_case / "design" / "T10.toml", "[fcs]", "# a reviewer's note\n[fcs]")
    assert t10_key(mini_case) == before


@pytest.mark.parametrize("file, old, new", [
    ("slices/T10.toml", "qbar_psf = 55.0", "qbar_psf = 56.0"),  # the dataset
    ("stage1/base.toml", "cmq_per_rad = -20.0", "cmq_per_rad = -21.0"),  # a file it includes
    ("modes/T10_selected.toml", "frequency_rad_s = 19.0", "frequency_rad_s = 19.5"),  # its flex modes
    ("design/T10.toml", "theta = 1.0, q = 0.5", "theta = 2.0, q = 0.5"),  # its design
    ("uncertainty/T10.toml", "percent = 20.0", "percent = 25.0"),  # its uncertainty set
], ids=["dataset", "include", "flex", "design", "uncertainty"])
def test_an_edit_of_a_dependency_changes_the_key(mini_case, file, old, new):
    before = t10_key(mini_case)
    edit(mini_case / file, old, new)
    assert t10_key(mini_case) != before


def test_an_option_or_the_version_changes_the_key(mini_case, monkeypatch):
    before = t10_key(mini_case)
    assert t10_key(mini_case, scale_uncertainty=2.0) != before
    assert t10_key(mini_case, points=POINTS + 1) != before
    assert t10_key(mini_case, with_pages=True) != before
    assert t10_key(mini_case, axes=("pitch",)) != before
    monkeypatch.setattr(robustlv, "__version__", "99.0")
    assert t10_key(mini_case) != before


def test_keys_tell_types_and_values_apart():
    assert len({content_key(1), content_key(1.0), content_key("1"), content_key(True), content_key((1,)),
                content_key(-0.0), content_key(0.0), content_key({"a": 1}), content_key({"a": 2})}) == 9


def test_a_damaged_entry_is_never_used(tmp_path):
    cache = ResultCache(tmp_path / "cache")
    cache.prepare()
    assert (tmp_path / "cache" / ".gitignore").read_text().splitlines()[-1] == "*"
    key = content_key("value")
    cache.store(key, {"peak": 0.5})
    assert cache.load(key).value == {"peak": 0.5}
    data = cache.path(key).read_bytes()
    for damaged in (data[:-3], data[:-1] + bytes([data[-1] ^ 1]), b"garbage", b""):
        cache.path(key).write_bytes(damaged)
        lookup = cache.load(key)
        assert not lookup.found and lookup.damaged
    assert not cache.load(content_key("another")).damaged
    assert [p.name for p in cache.path(key).parent.iterdir()] == [cache.path(key).name]  # no temporary files


def test_report_runs_reuse_and_replace_entries(mini_case, tmp_path):
    case = load_case(mini_case)
    cache = ResultCache(tmp_path / "cache")
    options = {"with_pages": False, "points": POINTS, "workers": 1, "cache": cache}
    first = slice_runs(case, ["T10", "T60"], **options)
    assert [r.from_cache for r in first] == [False, False]
    again = slice_runs(case, ["T10", "T60"], **options)
    assert [r.from_cache for r in again] == [True, True]
    assert repr([r.value for r in again]) == repr([r.value for r in first])

    t10 = slice_tasks(case, ["T10"], with_pages=False, points=POINTS)[0]
    cache.path(t10.key).write_bytes(cache.path(t10.key).read_bytes()[:100])  # a truncated entry
    mended = slice_runs(case, ["T10", "T60"], **options)
    assert [(r.from_cache, r.replaced_damaged) for r in mended] == [(False, True), (True, False)]
    assert repr(mended[0].value) == repr(first[0].value) and cache.load(t10.key).found

    edit(mini_case / "design" / "T10.toml", "theta = 1.0, q = 0.5", "theta = 2.0, q = 0.5")
    edited = slice_runs(load_case(mini_case), ["T10", "T60"], **options)
    assert [r.from_cache for r in edited] == [False, True]


def test_cli_cache_folder_and_options(mini_case, tmp_path, capsys):
    out = tmp_path / "report"
    assert main(["report", str(mini_case), "--slices", "T10", "--out", str(out), "--points", "10",
                 "--no-cache"]) == 0
    assert not (mini_case / ".robustlv-cache").exists()
    pages = []
    for expect_cached in (False, True):
        assert main(["report", str(mini_case), "--slices", "T10", "--out", str(out), "--points", "10",
                     "--jobs", "1"]) == 0
        assert ("T10 from the cache" in capsys.readouterr().err) is expect_cached
        pages.append({p.name: p.read_bytes() for p in out.iterdir()})
    assert pages[0] == pages[1]  # a report read from the cache is the computed one, byte for byte
    assert (mini_case / ".robustlv-cache" / ".gitignore").is_file()
    elsewhere = tmp_path / "elsewhere"
    assert main(["check", str(mini_case), "--slices", "T10", "--points", "10", "--cache", str(elsewhere)]) == 1
    assert "from the cache" not in capsys.readouterr().out
    assert main(["check", str(mini_case), "--slices", "T10", "--points", "10", "--cache", str(elsewhere)]) == 1
    assert "T10 from the cache" in capsys.readouterr().out
    assert len(list(pathlib.Path(elsewhere).rglob("*.entry"))) == 1


def test_an_unwritable_cache_folder_is_one_paragraph(mini_case, tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    assert main(["check", str(mini_case), "--slices", "T10", "--points", "10", "--cache", str(blocker)]) == 2
    err = capsys.readouterr().err
    assert "cannot be written" in err and "--no-cache" in err and "Traceback" not in err


def test_design_runs_before_and_after_as_cached_tasks(mini_case, tmp_path, capsys):
    command = ["design", str(mini_case), "T10", "--weight", "q.alpha=3", "--cache", str(tmp_path / "cache")]
    outputs = []
    for _ in range(2):
        assert main(command + ["--workers", "1"]) == 0
        outputs.append(capsys.readouterr().out)
    assert outputs[0] == outputs[1] and "robustness before:" in outputs[0] and "robustness after:" in outputs[0]
    assert len(list((tmp_path / "cache").rglob("*.entry"))) == 4  # before and after, one task per axis
    assert main(["design", str(mini_case), "T10", "--cache", str(tmp_path / "cache"), "--workers", "1"]) == 0
    assert len(list((tmp_path / "cache").rglob("*.entry"))) == 4  # unchanged weights: "after" is "before"
