"""Writing a selected flex-mode set and pointing a slice's dataset at it.

Two files change: the flex-mode set (a new file, or one robustlv wrote
before) and the slice dataset's ``[flex] modes_file`` / ``n_modes``, edited
comment-preservingly. Before anything is written, the whole case is loaded
from a scratch copy holding both new files, so a selection that the case
would refuse (a location the slice needs, a count it cannot use) leaves the
files on disk untouched.
"""

from __future__ import annotations

import difflib
import os
import pathlib
import shutil
import tempfile

import tomlkit

from robustlv.data.case import Case, load_case
from robustlv.data.save import dumps_record, edit_file
from robustlv.data.toml_io import inside, write_atomic
from robustlv.data.vehicle import FlexModeSet
from robustlv.errors import DatasetError

MARK = "Written by robustlv modes select."


def default_target(case: Case, slice_name: str, out_dir: str | os.PathLike[str] | None = None) -> pathlib.Path:
    """Where the set of ``slice_name`` goes: ``<out_dir>/<slice>_modes.toml``.

    Without ``out_dir``: the folder of the slice's current flex-mode set, else
    ``<case>/modes``.
    """
    dataset = case.slice(slice_name)
    if out_dir is None:
        if dataset.flex.modes_file:
            out_dir = (pathlib.Path(dataset.source).parent / dataset.flex.modes_file).resolve().parent
        else:
            out_dir = case.root / "modes"
    return pathlib.Path(out_dir).resolve() / f"{slice_name}_modes.toml"


def _check_target(case, slice_name, target):
    if not inside(target, case.root):
        raise DatasetError(target, "", "a flex-mode set outside the case folder",
                           f"a file inside {case.root} (the slice's modes_file must lie in the case)")
    if not target.exists():
        return
    others = [name for name, d in case.slices.items() if name != slice_name and d.flex.modes_file
              and (pathlib.Path(d.source).parent / d.flex.modes_file).resolve() == target]
    if others:
        raise DatasetError(target, "", f"a flex-mode set that slices {', '.join(others)} also use",
                           "a file of this slice alone (choose another folder with --out)")
    if MARK not in target.read_text(encoding="utf-8"):
        raise DatasetError(target, "", "an existing file that robustlv modes select did not write",
                           "a new file or one written by robustlv modes select (choose another folder "
                           "with --out, or move the file away)")


def _flex_change(slice_file, target, count):
    relative = pathlib.Path(os.path.relpath(target, slice_file.parent)).as_posix()

    def change(document):
        if "flex" not in document:
            document["flex"] = tomlkit.table()
        document["flex"]["modes_file"] = relative
        document["flex"]["n_modes"] = count
    return change


def _validate(case, slice_file, slice_text, target, set_text):
    """Load the case from a scratch copy (TOML files only) that holds the new slice and set files."""
    with tempfile.TemporaryDirectory(prefix="robustlv-modes-") as scratch:
        copy = pathlib.Path(scratch) / case.root.name

        def other_files(folder, names):
            return [n for n in names if (pathlib.Path(folder) / n).is_file() and not n.endswith(".toml")]

        shutil.copytree(case.root, copy, ignore=other_files)
        for real, text in ((target, set_text), (slice_file, slice_text)):
            path = copy / pathlib.Path(real).relative_to(case.root)
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text, encoding="utf-8")
        try:
            load_case(copy)
        except DatasetError as exc:
            file = exc.file.replace(str(copy), str(case.root))
            raise DatasetError(file, exc.key, exc.found, exc.expected) from None


def write_selection(case: Case, slice_name: str, mode_set: FlexModeSet, target: str | os.PathLike[str], *,
                    header: str = "", dry_run: bool = False) -> str:
    """Write ``mode_set`` to ``target`` and point slice ``slice_name`` at it (``n_modes`` = all its modes).

    Parameters
    ----------
    case : Case
        The loaded case (see :func:`robustlv.data.load_case`).
    slice_name : str
        The slice whose ``[flex]`` table is set.
    mode_set : FlexModeSet
        The selected modes, in vehicle units, at the slice's locations.
    target : path-like
        File of the set, inside the case folder; an existing file is replaced
        only if robustlv modes select wrote it and no other slice uses it.
    header : str
        Comment lines at the top of the set file.
    dry_run : bool
        Return the diffs and write nothing.

    Returns
    -------
    str
        Unified diffs of the set file and of the slice dataset.
    """
    target = pathlib.Path(target).resolve()
    _check_target(case, slice_name, target)
    slice_file = pathlib.Path(case.slice_files[slice_name]).resolve()
    set_text = dumps_record(mode_set, "\n".join([MARK, *header.splitlines()]))
    old_set = target.read_text(encoding="utf-8") if target.exists() else ""
    set_diff = "".join(difflib.unified_diff(old_set.splitlines(True), set_text.splitlines(True),
                                            fromfile=str(target) if old_set else "/dev/null",
                                            tofile=f"{target} (new)"))
    slice_diff = edit_file(slice_file, _flex_change(slice_file, target, len(mode_set.modes)),
                           lambda path, text: _validate(case, slice_file, text, target, set_text), dry_run=True)
    if not dry_run:
        target.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(target, set_text)
        edit_file(slice_file, _flex_change(slice_file, target, len(mode_set.modes)), lambda path, text: None)
    return set_diff + slice_diff
