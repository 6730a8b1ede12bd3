"""Writing records and editing dataset files safely.

Both paths validate before they write and write atomically, so a file on
disk is always either the old one or a complete, valid new one.
"""

from __future__ import annotations

import difflib
import os
import pathlib
from collections.abc import Callable

import tomlkit

from robustlv.data.schema import from_toml, to_toml
from robustlv.data.toml_io import edit_toml, write_atomic


def dumps_record(record: object, header: str = "") -> str:
    """TOML text of ``record``; ``header`` lines become leading comments."""
    document = tomlkit.document()
    for line in header.splitlines():
        document.add(tomlkit.comment(line))
    for key, value in to_toml(record).items():
        document[key] = value
    return tomlkit.dumps(document)


def save_record(record: object, path: str | os.PathLike[str], header: str = "") -> None:
    """Write ``record`` to ``path`` (atomically); loading it again gives an equal record."""
    text = dumps_record(record, header)
    from_toml(type(record), tomlkit.parse(text).unwrap(), file=path)
    write_atomic(path, text)


def edit_file(path: str | os.PathLike[str], change: Callable[[tomlkit.TOMLDocument], None],
              check: Callable[[pathlib.Path, str], None], *, dry_run: bool = False) -> str:
    """Edit a TOML file in place, keeping its comments and layout.

    Parameters
    ----------
    path : path-like
        The file to edit.
    change : callable(tomlkit.TOMLDocument) -> None
        Makes the edit on the parsed document.
    check : callable(pathlib.Path, str) -> None
        Raises :class:`robustlv.errors.DatasetError` if the new text would be an
        invalid file; nothing is written then.
    dry_run : bool
        Return the diff without writing.

    Returns
    -------
    str
        Unified diff of the change (empty when nothing changed).
    """
    path = pathlib.Path(path)
    old = path.read_text(encoding="utf-8")
    new = edit_toml(path, change, lambda text: check(path, text))
    diff = "".join(difflib.unified_diff(old.splitlines(True), new.splitlines(True),
                                        fromfile=str(path), tofile=f"{path} (edited)"))
    if not dry_run and new != old:
        write_atomic(path, new)
    return diff
