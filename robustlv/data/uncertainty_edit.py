"""Safe edits of uncertainty-set files: validated against the slice before writing, comments kept.

Each function edits the file of one slice's uncertainty set through
:func:`robustlv.data.save.edit_file`: the new text must parse as an
:class:`UncertaintySet` whose fields all reach numbers of the slice, or
nothing is written.
"""

import difflib
import pathlib

import tomlkit

from robustlv.data.paths import check_uncertainty_fields, get_values
from robustlv.data.save import edit_file
from robustlv.data.schema import from_toml
from robustlv.data.uncertainty import UncertaintySet
from robustlv.errors import DatasetError

EDITABLE = ("name", "field", "percent", "absolute", "percent_minus", "absolute_minus", "note")


def uncertainty_file(dataset):
    """Path of the uncertainty-set file the slice names."""
    if not dataset.uncertainty:
        raise DatasetError(dataset.source, "uncertainty", "no uncertainty-set file",
                           'a key uncertainty = "../uncertainty/<slice>.toml" naming the set to edit')
    return (pathlib.Path(dataset.source).parent / dataset.uncertainty).resolve()


def _checker(dataset):
    def check(path, text):
        uset = from_toml(UncertaintySet, tomlkit.parse(text).unwrap(), file=path)
        check_uncertainty_fields(dataset, uset, path)
    return check


def _entries(document, path, name):
    entries = document.get("parameters")
    if entries is None:
        entries = tomlkit.aot()
        document["parameters"] = entries
    names = [str(e.get("name")) for e in entries]
    index = names.index(name) if name in names else None
    return entries, names, index


def _missing(path, name, names):
    close = difflib.get_close_matches(name, names, n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    return DatasetError(path, "parameters", f'no parameter "{name}"', f"one of {', '.join(names)}{hint}")


def add_parameter(dataset, values, *, dry_run=False):
    """Append a parameter (a dict of :class:`UncertainParameter` keys); return the diff."""
    path = uncertainty_file(dataset)
    unknown = set(values) - set(EDITABLE)
    if unknown:
        raise DatasetError(path, "parameters", f"keys {sorted(unknown)}", f"keys among {', '.join(EDITABLE)}")

    def change(document):
        entries, names, index = _entries(document, path, values.get("name"))
        if index is not None:
            raise DatasetError(path, f"parameters[{values['name']}]", "a parameter of that name already",
                               "a new name (use 'set' to change an existing parameter)")
        if len(entries):
            entries[-1].add(tomlkit.nl())  # a blank line between tables, as people write them
        table = tomlkit.table()
        for key in EDITABLE:
            if key in values:
                table[key] = values[key]
        entries.append(table)

    return edit_file(path, change, _checker(dataset), dry_run=dry_run)


def set_fields(dataset, name, values, *, dry_run=False):
    """Change keys of parameter ``name`` (a value of ``None`` removes the key); return the diff."""
    path = uncertainty_file(dataset)
    unknown = set(values) - set(EDITABLE)
    if unknown:
        raise DatasetError(path, f"parameters[{name}]", f"keys {sorted(unknown)}",
                           f"keys among {', '.join(EDITABLE)}")

    def change(document):
        entries, names, index = _entries(document, path, name)
        if index is None:
            raise _missing(path, name, names)
        for key, value in values.items():
            if value is None:
                entries[index].pop(key, None)
            else:
                entries[index][key] = value

    return edit_file(path, change, _checker(dataset), dry_run=dry_run)


def remove_parameter(dataset, name, *, dry_run=False):
    """Remove parameter ``name``; return the diff."""
    path = uncertainty_file(dataset)

    def change(document):
        entries, names, index = _entries(document, path, name)
        if index is None:
            raise _missing(path, name, names)
        del entries[index]

    return edit_file(path, change, _checker(dataset), dry_run=dry_run)


def parameter_rows(dataset):
    """``[(parameter, [(path, nominal, minus_value, plus_value)])]`` of the slice's set, for listing."""
    rows = []
    for parameter in dataset.uncertainty_set.parameters if dataset.uncertainty_set else ():
        values = []
        for where, nominal in get_values(dataset, parameter.field):
            values.append((where, nominal, parameter.value_at(nominal, -1.0), parameter.value_at(nominal, 1.0)))
        rows.append((parameter, values))
    return rows
