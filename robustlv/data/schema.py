"""Frozen dataclasses as dataset schemas: TOML tables in, validated records out.

A record class is a frozen dataclass whose fields are declared with
:func:`spec`, which carries the field's unit, its meaning and its allowed
range. :func:`from_toml` walks the class's type hints, so the dataclass *is*
the schema: the same declaration documents the file format, validates it and
types the record. Every problem is raised as a :class:`DatasetError` naming the
file, the key path, what was found and what was expected.

Supported field types: ``float``, ``int``, ``str``, ``bool``, ``tuple[float, float, float]``
(a 3-vector), ``tuple[T, ...]`` of scalars, of tuples (a grid) or of records (an
array of tables), ``dict[str, T]`` of scalars or records, a nested record, and
``T | None`` for optional fields.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import types
import typing
from collections.abc import Mapping
from typing import Any

from robustlv.errors import DatasetError

Vec3 = tuple[float, float, float]

_TYPE_WORDS = {float: "a number", int: "an integer", str: "a string", bool: "true or false"}


def spec(unit="", doc="", *, default=dataclasses.MISSING, low=None, high=None,
         low_open=False, high_open=False, toml=True):
    """Declare a record field.

    Parameters
    ----------
    unit : str
        Unit of the value (``"ft"``, ``"slug"``, ``"rad/s"``; ``"-"`` for none).
    doc : str
        One line on what the value is.
    default : optional
        Default when the key is absent; without it the key is required.
    low, high : float, optional
        Allowed range of a number (or of every number of a sequence).
    low_open, high_open : bool
        Whether the bounds themselves are excluded.
    toml : bool
        False for fields that the loader fills in (not read from the file).
    """
    metadata = dict(unit=unit, doc=doc, low=low, high=high, low_open=low_open,
                    high_open=high_open, toml=toml)
    if isinstance(default, (list, dict)):
        raise TypeError("use an immutable default (tuple) or a factory-free value")
    return dataclasses.field(default=default, metadata=metadata)


def key_field(cls):
    """Name of the field that identifies an element of an array of tables (``name`` or ``number``)."""
    names = [f.name for f in dataclasses.fields(cls)]
    for candidate in ("name", "number"):
        if candidate in names:
            return candidate
    return None


def element_key(prefix, index, item, cls):
    """Key path of one element of an array of tables: ``engines[E1]``, or ``engines[0]`` when unnamed."""
    kf = key_field(cls)
    label = item.get(kf) if (kf and isinstance(item, dict) and kf in item) else index
    return f"{prefix}[{label}]"


def _join(prefix, name):
    return f"{prefix}.{name}" if prefix else name


def _optional_inner(tp):
    args = typing.get_args(tp)
    if typing.get_origin(tp) in (typing.Union, types.UnionType) and type(None) in args:
        inner = [a for a in args if a is not type(None)]
        return inner[0]
    return None


def describe(tp):
    """Human words for a field type, used in 'expected ...' messages."""
    inner = _optional_inner(tp)
    if inner is not None:
        return describe(inner)
    if tp in _TYPE_WORDS:
        return _TYPE_WORDS[tp]
    if dataclasses.is_dataclass(tp):
        return f"a table ({tp.__name__})"
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            if dataclasses.is_dataclass(args[0]):
                return f"an array of tables ({args[0].__name__})"
            return f"a list of {describe(args[0]).removeprefix('a ').removeprefix('an ')}s"
        return f"a list of {len(args)} numbers"
    if origin is dict:
        return f"a table of {describe(args[1]).removeprefix('a ').removeprefix('an ')}s"
    return str(tp)


def _range_words(meta):
    parts = []
    if meta.get("low") is not None:
        parts.append(f"{'>' if meta['low_open'] else '>='} {meta['low']:g}")
    if meta.get("high") is not None:
        parts.append(f"{'<' if meta['high_open'] else '<='} {meta['high']:g}")
    unit = meta.get("unit") or ""
    words = " and ".join(parts)
    if unit and unit != "-":
        words = f"{words} ({unit})" if words else f"({unit})"
    return words


def _found(value):
    text = repr(value) if not isinstance(value, str) else f'"{value}"'
    return text if len(text) <= 60 else text[:57] + "..."


def _scalar(value, tp, meta, file, key):
    if tp is bool:
        if not isinstance(value, bool):
            raise DatasetError(file, key, _found(value), "true or false")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise DatasetError(file, key, _found(value), "a string")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise DatasetError(file, key, _found(value), "an integer " + _range_words(meta))
        number = value
    else:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise DatasetError(file, key, _found(value), ("a number " + _range_words(meta)).strip())
        number = float(value)
        if not math.isfinite(number):
            raise DatasetError(file, key, _found(value), ("a finite number " + _range_words(meta)).strip())
    allowed = out_of_range(number, meta)
    if allowed:
        raise DatasetError(file, key, _found(value), "a number " + allowed)
    return number


def out_of_range(number, meta):
    """The range a field's ``meta`` (its :func:`spec`) allows, in words, when ``number`` is outside it; else None."""
    low, high = meta.get("low"), meta.get("high")
    below = low is not None and (number <= low if meta["low_open"] else number < low)
    above = high is not None and (number >= high if meta["high_open"] else number > high)
    return _range_words(meta) if below or above else None


def convert(value, tp, meta, file, key):
    """Convert one TOML value to the field type ``tp``, validating as it goes."""
    inner = _optional_inner(tp)
    if inner is not None:
        return None if value is None else convert(value, inner, meta, file, key)
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise DatasetError(file, key, _found(value), describe(tp))
        return from_toml(tp, value, file=file, prefix=key)
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise DatasetError(file, key, _found(value), describe(tp))
        if len(args) == 2 and args[1] is Ellipsis:
            elem = args[0]
            if dataclasses.is_dataclass(elem):
                items = tuple(convert(v, elem, meta, file, element_key(key, i, v, elem))
                              for i, v in enumerate(value))
                kf = key_field(elem)
                if kf:
                    seen = set()
                    for item in items:
                        ident = getattr(item, kf)
                        if ident in seen:
                            raise DatasetError(file, f"{key}[{ident}]", f"{kf} {ident!r} twice",
                                               f"each {kf} once in {key}")
                        seen.add(ident)
                return items
            return tuple(convert(v, elem, meta, file, f"{key}[{i}]") for i, v in enumerate(value))
        if len(value) != len(args):
            raise DatasetError(file, key, f"{len(value)} values", describe(tp))
        return tuple(convert(v, a, meta, file, f"{key}[{i}]") for i, (v, a) in enumerate(zip(value, args)))
    if origin is dict:
        if not isinstance(value, dict):
            raise DatasetError(file, key, _found(value), describe(tp))
        return {k: convert(v, args[1], meta, file, f"{key}[{k}]") for k, v in value.items()}
    return _scalar(value, tp, meta, file, key)


def from_toml(cls: type[Any], data: Mapping[str, Any], *, file: str | os.PathLike[str], prefix: str = "") -> Any:
    """Build record ``cls`` from a TOML table, checking keys, types, ranges and the class's own rules.

    Unknown keys are errors with a did-you-mean; missing required keys name
    their unit and meaning. A class may define ``_problems(self)`` returning
    ``(key, found, expected)`` tuples for rules across fields.
    """
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    readable = {n for n, f in fields.items() if f.metadata.get("toml", True)}
    for name in data:
        if name not in readable:
            close = difflib.get_close_matches(name, sorted(readable), n=1, cutoff=0.6)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise DatasetError(file, _join(prefix, name), "an unknown key",
                               f"one of {', '.join(sorted(readable))}{hint}")
    values = {}
    for name in readable:
        f = fields[name]
        key = _join(prefix, name)
        if name in data:
            values[name] = convert(data[name], hints[name], f.metadata, file, key)
        elif f.default is dataclasses.MISSING:
            meta = f.metadata
            what = describe(hints[name])
            extra = _range_words(meta)
            doc = f": {meta['doc']}" if meta.get("doc") else ""
            raise DatasetError(file, key, "nothing", f"{what} {extra}{doc}".replace("  ", " "))
    record = cls(**values)
    check = getattr(record, "_problems", None)
    if check is not None:
        for sub, found, expected in check():
            raise DatasetError(file, _join(prefix, sub), found, expected)
    return record


def to_toml(record: object) -> dict[str, Any]:
    """Plain TOML-ready dict of a record (the inverse of :func:`from_toml`); ``None`` fields are left out."""
    out = {}
    for f in dataclasses.fields(record):
        if not f.metadata.get("toml", True):
            continue
        value = getattr(record, f.name)
        if value is None:
            continue
        out[f.name] = _plain(value)
    return out


def _plain(value):
    if dataclasses.is_dataclass(value):
        return to_toml(value)
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def field_unit(cls, name):
    """Unit declared for field ``name`` of record class ``cls``."""
    return {f.name: f for f in dataclasses.fields(cls)}[name].metadata.get("unit", "")
