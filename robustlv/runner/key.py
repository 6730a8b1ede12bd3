"""Content keys: a SHA-256 digest of everything a task's value depends on.

A key is built from records, not from file bytes: a slice's dataset as loaded
(includes resolved, flex modes, uncertainty set and design read in), the
task's options and :func:`code_version`. An edit that changes none of these
(a comment, another slice's file) keeps the key; any edit that changes one of
them makes a new key.
"""

import dataclasses
import functools
import hashlib
import importlib.metadata
import pathlib

import numpy as np

import robustlv

NUMERICAL_LIBRARIES = ("numpy", "scipy", "control", "slycot", "cvxpy", "clarabel", "matplotlib")
"""Libraries whose releases can move the last digits of a result (their versions are part of every key)."""


@functools.cache
def _source_digest():
    package = pathlib.Path(robustlv.__file__).parent
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def _library_version(name):
    try:
        return importlib.metadata.version(name)
    except importlib.metadata.PackageNotFoundError:
        return "absent"


def code_version():
    """The code a result comes from: robustlv's version, a digest of its source files and the versions of the
    numerical libraries, e.g. ``robustlv 0.1.0+3f2a...; numpy 2.1.0; ...``.

    The source digest makes an edited checkout (same version number, other code) a different version.
    """
    libraries = "; ".join(f"{name} {_library_version(name)}" for name in NUMERICAL_LIBRARIES)
    return f"robustlv {robustlv.__version__}+{_source_digest()}; {libraries}"


def _feed(digest, value):
    """Add ``value`` to ``digest`` in a form that names its type, so that ``1``, ``1.0`` and ``"1"`` differ."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        digest.update(f"<{type(value).__module__}.{type(value).__qualname__}".encode())
        for field in dataclasses.fields(value):
            digest.update(f" {field.name}=".encode())
            _feed(digest, getattr(value, field.name))
        digest.update(b">")
    elif isinstance(value, dict):
        digest.update(b"{")
        for key in sorted(value, key=repr):
            _feed(digest, key)
            digest.update(b":")
            _feed(digest, value[key])
        digest.update(b"}")
    elif isinstance(value, (list, tuple)):
        digest.update(b"(")
        for item in value:
            _feed(digest, item)
            digest.update(b",")
        digest.update(b")")
    elif isinstance(value, np.ndarray):
        digest.update(f"array {value.dtype.str} {value.shape}:".encode() + np.ascontiguousarray(value).tobytes())
    elif isinstance(value, np.generic):
        _feed(digest, value.item())
    elif isinstance(value, float):
        digest.update(f"float {value.hex()}".encode())
    elif isinstance(value, (bool, int, str, type(None))):
        digest.update(f"{type(value).__name__} {value!r}".encode())
    elif isinstance(value, pathlib.PurePath):
        digest.update(f"path {value.as_posix()!r}".encode())
    else:
        raise TypeError(f"content_key: cannot key a {type(value).__qualname__}; expected records, containers, "
                        "numbers, strings or arrays")


def content_key(*parts):
    """The hex SHA-256 of ``parts`` (records, dicts, sequences, numbers, strings, arrays) and
    :func:`code_version`: equal keys mean equal inputs to the same code."""
    digest = hashlib.sha256()
    _feed(digest, (code_version(), *parts))
    return digest.hexdigest()
