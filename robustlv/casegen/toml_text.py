"""Deterministic TOML text: fixed float formatting, keys in the order given.

Floats are written rounded to :data:`SIGNIFICANT_DIGITS` = 6 significant digits
(``{:.6g}``, always with a decimal point or an exponent). Rounding, not the last
bits of a floating-point library, then decides the text: two machines whose
results differ by a few ulps write the same digits, except for a value that
falls within those ulps of a rounding boundary, which differs by one unit in
the 6th digit (a relative 1e-5 at most). Six digits are more than any figure of
a case needs (the reference's figures have three or four).
"""

import math

SIGNIFICANT_DIGITS = 6


def number(value):
    """A float as TOML text rounded to :data:`SIGNIFICANT_DIGITS` significant digits."""
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"cannot write the non-finite number {value} to a dataset")
    if value == 0.0:
        return "0.0"
    text = f"{value:.{SIGNIFICANT_DIGITS}g}"
    return text if any(c in text for c in ".en") else text + ".0"


def value_text(value):
    """TOML text of a scalar, list or inline table."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return number(value)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        return f'"{escaped}"'
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {value_text(v)}" for k, v in value.items()) + " }"
    return "[" + ", ".join(value_text(v) for v in value) + "]"


def _is_table(value):
    return isinstance(value, dict) and not getattr(value, "inline", False)


def _is_table_array(value):
    return isinstance(value, list) and value and all(_is_table(v) for v in value)


class Inline(dict):
    """A dict written as an inline table ``{ a = 1, b = 2 }``."""

    inline = True


def document(data, header=""):
    """TOML text of nested dicts: scalars first, then tables, then arrays of tables, recursively.

    ``header`` lines are written as comments at the top.
    """
    lines = [f"# {line}" if line else "#" for line in header.splitlines()]
    _emit(data, "", lines)
    return "\n".join(lines).strip("\n") + "\n"


def _emit(data, prefix, lines):
    for key, value in data.items():
        if not _is_table(value) and not _is_table_array(value):
            lines.append(f"{key} = {value_text(value)}")
    for key, value in data.items():
        name = f"{prefix}{key}"
        if _is_table(value):
            lines.extend(["", f"[{name}]"])
            _emit(value, name + ".", lines)
        elif _is_table_array(value):
            for item in value:
                lines.extend(["", f"[[{name}]]"])
                _emit(item, name + ".", lines)
