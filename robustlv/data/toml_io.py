"""TOML files: reading with includes, atomic writing, comment-preserving edits.

A dataset may start with ``include = "base.toml"`` (or a list): the included
files are read first and the dataset's own keys override theirs. Tables merge
key by key; arrays of tables whose elements have a ``name`` (or ``number``)
merge element by element, so a slice can override the thrust of engine ``E1``
without repeating the engine. Included files must lie inside the case folder.
"""

from __future__ import annotations

import difflib
import os
import pathlib
import tempfile
import tomllib
from collections.abc import Callable

import tomlkit

from robustlv.errors import DatasetError


def read_toml(path):
    """Parse one TOML file, reporting a syntax error or a missing file as a :class:`DatasetError`."""
    path = pathlib.Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DatasetError(path, "", "no such file", "an existing TOML file") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError) as exc:
        raise DatasetError(path, "", f"a file that cannot be read ({exc.__class__.__name__})",
                           "a readable UTF-8 TOML file") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DatasetError(path, "", f"invalid TOML ({exc})", "a valid TOML file") from None


def _identity(item):
    if isinstance(item, dict):
        for key in ("name", "number"):
            if key in item:
                return (key, item[key])
    return None


def merge(base, override):
    """Deep merge of two TOML tables; ``override`` wins (see the module docstring for arrays of tables)."""
    out = dict(base)
    for key, value in override.items():
        old = out.get(key)
        if isinstance(old, dict) and isinstance(value, dict):
            out[key] = merge(old, value)
        elif (isinstance(old, list) and isinstance(value, list) and old and value
              and all(_identity(v) for v in old) and all(_identity(v) for v in value)):
            merged = list(old)
            index = {_identity(v): i for i, v in enumerate(merged)}
            for item in value:
                ident = _identity(item)
                if ident in index:
                    merged[index[ident]] = merge(merged[index[ident]], item)
                else:
                    merged.append(item)
            out[key] = merged
        else:
            out[key] = value
    return out


def inside(path, root):
    """Whether ``path`` lies inside folder ``root`` (after resolving links and ``..``)."""
    try:
        pathlib.Path(path).resolve().relative_to(pathlib.Path(root).resolve())
        return True
    except ValueError:
        return False


def read_with_includes(path, root, _chain=()):
    """Read ``path`` with its includes resolved, refusing cycles and files outside ``root``."""
    path = pathlib.Path(path).resolve()
    if path in _chain:
        cycle = " -> ".join(p.name for p in (*_chain, path))
        raise DatasetError(_chain[-1], "include", f"an include cycle ({cycle})", "includes that end")
    data = read_toml(path)
    includes = data.pop("include", [])
    if isinstance(includes, str):
        includes = [includes]
    if not isinstance(includes, list) or not all(isinstance(i, str) for i in includes):
        raise DatasetError(path, "include", repr(includes), "a file name or a list of file names")
    merged = {}
    for name in includes:
        target = path.parent / name
        if not inside(target, root):
            raise DatasetError(path, "include", f'"{name}", outside the case folder',
                               f"a file inside {pathlib.Path(root).resolve()}")
        merged = merge(merged, read_with_includes(target, root, (*_chain, path)))
    return merge(merged, data)


def referenced_file(owner, key, name, root):
    """Resolve a file named in a dataset (relative to it), refusing paths outside ``root``."""
    target = (pathlib.Path(owner).parent / name).resolve()
    if not inside(target, root):
        raise DatasetError(owner, key, f'"{name}", outside the case folder',
                           f"a file inside {pathlib.Path(root).resolve()}")
    if not target.is_file():
        candidates = [p.name for p in target.parent.glob("*.toml")] if target.parent.is_dir() else []
        close = difflib.get_close_matches(target.name, candidates, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise DatasetError(owner, key, f'"{name}", which does not exist', f"an existing file{hint}")
    return target


def write_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename, so a crash never leaves half a file."""
    path = pathlib.Path(path)
    if path.exists():
        mode = path.stat().st_mode & 0o777
    else:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def edit_toml(path: str | os.PathLike[str], change: Callable[[tomlkit.TOMLDocument], None],
              validate: Callable[[str], object]) -> str:
    """Apply ``change(document)`` to a TOML file's comment-preserving document and return the new text.

    ``validate(new_text)`` must raise if the edited file would be invalid; the
    file on disk is not touched here (see :func:`write_atomic`).
    """
    path = pathlib.Path(path)
    document = tomlkit.parse(path.read_text(encoding="utf-8"))
    change(document)
    text = tomlkit.dumps(document)
    validate(text)
    return text
