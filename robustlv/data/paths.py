"""Dotted field paths into records: read a value, or make a new record with it changed.

Syntax: attribute names joined by dots, each optionally followed by
selectors in brackets: ``aero.cm_alpha_per_rad``, ``mass.cg_ft[0]``,
``engines[E1].thrust_lbf`` (an array of tables selected by name, or by mode
number for ``flex_modes[2]``), ``flex_modes[1].points[imu].slope[1]`` (a table
by key), and ``engines[*].thrust_lbf`` (every element at once).
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import re
from collections.abc import Callable
from typing import Any

from robustlv.data.schema import key_field
from robustlv.errors import DatasetError

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[([^\]]+)\]|(\.)")


class PathError(ValueError):
    """A path that does not lead to a value; ``reason`` says where it stops."""


@functools.lru_cache(maxsize=4096)
def parse(path):
    """Tokens of a path: ("attr", name) and ("sel", text); a tuple, cached (a sweep moves the same few paths
    thousands of times)."""
    tokens, pos = [], 0
    while pos < len(path):
        m = _TOKEN.match(path, pos)
        if not m:
            raise PathError(f"cannot read '{path}' at character {pos + 1}")
        if m.group(1):
            tokens.append(("attr", m.group(1)))
        elif m.group(2):
            tokens.append(("sel", m.group(2).strip()))
        pos = m.end()
    if not tokens or tokens[0][0] != "attr":
        raise PathError(f"'{path}' does not start with a field name")
    return tuple(tokens)


@functools.lru_cache(maxsize=None)
def _fields(record_type):
    """Field name to ``dataclasses.Field`` of a record type."""
    return {f.name: f for f in dataclasses.fields(record_type)}


def _replaced(record, name, value):
    """``dataclasses.replace(record, name=value)``; for a record without ``__post_init__`` (nothing to re-run) and
    with a ``__dict__``, a copy of its fields with one changed, which costs a tenth of a new ``__init__``."""
    if hasattr(record, "__post_init__") or not hasattr(record, "__dict__"):
        return dataclasses.replace(record, **{name: value})
    new = object.__new__(type(record))
    new.__dict__.update(record.__dict__)
    object.__setattr__(new, name, value)
    return new


def _select(obj, sel, where):
    """Indices (or keys) of ``obj`` that selector ``sel`` picks."""
    if isinstance(obj, dict):
        keys = list(obj) if sel == "*" else [sel]
        for key in keys:
            if key not in obj:
                close = difflib.get_close_matches(key, list(obj), n=1)
                hint = f" (did you mean '{close[0]}'?)" if close else ""
                raise PathError(f"{where} has no entry '{key}'; it has {', '.join(obj)}{hint}")
        return keys
    if not isinstance(obj, tuple):
        raise PathError(f"{where} is not a list or table, so [{sel}] does not apply")
    if sel == "*":
        return list(range(len(obj)))
    if obj and dataclasses.is_dataclass(obj[0]):
        kf = key_field(type(obj[0]))
        labels = [str(getattr(item, kf)) for item in obj]
        if sel not in labels:
            close = difflib.get_close_matches(sel, labels, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise PathError(f"{where} has no element '{sel}'; it has {', '.join(labels)}{hint}")
        return [labels.index(sel)]
    if not sel.lstrip("-").isdigit() or not -len(obj) <= int(sel) < len(obj):
        raise PathError(f"{where}[{sel}] is out of range: it has {len(obj)} values")
    return [int(sel)]


def _apply(obj, tokens, fn, where, meta=None):
    """Apply ``fn(value, where, meta)`` at every value ``tokens`` reach; ``meta`` is the metadata of the record
    field that holds the value (its ``spec``: unit and range), shared by the elements of a sequence field."""
    if not tokens:
        return fn(obj, where, meta)
    kind, value = tokens[0]
    if kind == "attr":
        if not dataclasses.is_dataclass(obj):
            raise PathError(f"{where} is a value, not a table, so '.{value}' does not apply")
        fields = _fields(type(obj))
        if value not in fields:
            close = difflib.get_close_matches(value, list(fields), n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise PathError(f"{where or 'the dataset'} has no field '{value}'{hint}")
        inner = _apply(getattr(obj, value), tokens[1:], fn, f"{where}.{value}" if where else value,
                       fields[value].metadata)
        return _replaced(obj, value, inner)
    keys = _select(obj, value, where)
    if isinstance(obj, dict):
        out = dict(obj)
        for key in keys:
            out[key] = _apply(obj[key], tokens[1:], fn, f"{where}[{key}]", meta)
        return out
    items = list(obj)
    for index in keys:
        label = value if value != "*" else index
        items[index] = _apply(obj[index], tokens[1:], fn, f"{where}[{label}]", meta)
    return tuple(items)


def _collect(record, path, pick):
    """``[(concrete_path, pick(value, meta)), ...]`` over every value ``path`` reaches."""
    found = []

    def keep(value, where, meta):
        found.append((where, pick(value, meta)))
        return value

    _apply(record, parse(path), keep, "")
    return found


def get_values(record: Any, path: str) -> list[tuple[str, Any]]:
    """``[(concrete_path, value), ...]`` of every value ``path`` reaches (several with ``[*]``)."""
    return _collect(record, path, lambda value, meta: value)


def value_ranges(record, path):
    """``[(concrete_path, metadata), ...]``: the field metadata (``spec``: unit, low, high, ...) of every value
    ``path`` reaches, in the order of :func:`get_values`."""
    return _collect(record, path, lambda value, meta: dict(meta or {}))


def replace_values(record: Any, path: str, fn: Callable[[Any], Any]) -> Any:
    """A new record with every value at ``path`` replaced by ``fn(old_value)``."""
    return _apply(record, parse(path), lambda value, where, meta: fn(value), "")


def check_uncertainty_fields(dataset, uncertainty_set, file):
    """Refuse uncertain parameters whose ``field`` does not reach numbers of ``dataset``."""
    for parameter in uncertainty_set.parameters:
        key = f"parameters[{parameter.name}].field"
        try:
            values = get_values(dataset, parameter.field)
        except PathError as exc:
            raise DatasetError(file, key, f'"{parameter.field}" ({exc})',
                               f"a dotted path to a number of slice {dataset.name}") from None
        for where, value in values:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise DatasetError(file, key, f'"{parameter.field}", which reaches {where} = {value!r}',
                                   "a path that ends at a number")
            if parameter.percent is not None and value == 0:
                raise DatasetError(file, key, f'a percent variation of {where}, whose nominal value is 0',
                                   "an absolute variation for a field that is nominally zero")
