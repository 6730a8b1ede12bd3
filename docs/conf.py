"""Sphinx configuration of the robustlv API reference (built from the numpydoc docstrings).

Build with ``sphinx-build -W --keep-going -n -b html docs docs/_build/html``: every
warning, including a cross-reference that does not resolve, fails the build.
"""

import importlib
import inspect
import pathlib
import pkgutil
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy.typing  # noqa: E402
from sphinx.util.typing import stringify_annotation  # noqa: E402

import robustlv  # noqa: E402

project = "robustlv"
copyright = "the robustlv developers, BSD-3-Clause"
version = release = robustlv.__version__

extensions = ["sphinx.ext.autodoc", "sphinx.ext.autosummary", "numpydoc"]

# One page per package (docs/api/<package>.rst, written at build time from _templates/package.rst), listing
# exactly what the package's __all__ exports.
autosummary_generate = True
autosummary_ignore_module_all = False
templates_path = ["_templates"]
exclude_patterns = ["_build"]

autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_preserve_defaults = True
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

# Nitpicky mode (-n) checks every reference. intersphinx cannot be used (the build must work offline, and
# fetching numpy's, SciPy's or python-control's objects.inv needs the network), so references to types and
# functions of other libraries and of the standard library cannot resolve; they are ignored here by library.
# Every reference to a robustlv object must still resolve.
nitpick_ignore_regex = [
    (r"py:.*", r"(numpy|scipy|control|distributed|dask|matplotlib|cvxpy|tomlkit)(\..+)?"),
    (r"py:.*", r"(pathlib|os|collections\.abc|typing|types)\..+"),
]

html_theme = "alabaster"
html_static_path = []

# The pages, and the Modules section of each: every submodule's docstring (its equations and sources), so
# that :mod:`robustlv.<package>.<module>` references resolve.
PAGES = ["robustlv", "robustlv.errors", "robustlv.data", "robustlv.vehicle", "robustlv.control",
         "robustlv.uncertainty", "robustlv.mu", "robustlv.analysis", "robustlv.modes", "robustlv.io",
         "robustlv.static", "robustlv.sim", "robustlv.sim6dof", "robustlv.runner",
         "robustlv.montecarlo"]


def _submodules(package):
    module = importlib.import_module(package)
    if not hasattr(module, "__path__") or package == "robustlv":
        return []
    # A module that its package shadows with a function of the same name (robustlv.mu.frequency_response)
    # is left out: the function is documented under that name.
    return sorted(f"{package}.{info.name}" for info in pkgutil.iter_modules(module.__path__)
                  if not info.name.startswith("_") and not inspect.isfunction(getattr(module, info.name, None)))


autosummary_context = {"submodules": {page: _submodules(page) for page in PAGES}}


def _public_names():
    """Each exported callable's documented name, keyed by the object: ``robustlv.control.plant.demand_model``
    is documented as ``robustlv.control.demand_model``, where its package exports it."""
    names = {}
    for page in PAGES:
        module = importlib.import_module(page)
        for name in getattr(module, "__all__", []):
            obj = getattr(module, name)
            if callable(obj):
                names.setdefault(id(obj), f"{page}.{name}")
    return names


PUBLIC_NAMES = _public_names()
_MISSING = object()


def _lookup(path):
    """The object a dotted ``robustlv`` path names (module, then attributes), or ``_MISSING``."""
    parts = path.split(".")
    for split in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:split]))
        except ImportError:
            continue
        for attribute in parts[split:]:
            obj = getattr(obj, attribute, _MISSING)
            if obj is _MISSING:
                return _MISSING
        return obj
    return _MISSING


def _documented_names(path):
    """The names under which the object at ``path`` may be documented: where its package exports it, or
    where it is defined (a method under its exported class)."""
    obj = _lookup(path)
    if obj is _MISSING:
        return []
    owner_path, _, last = path.rpartition(".")
    owner = _lookup(owner_path)
    names = []
    if callable(obj) and id(obj) in PUBLIC_NAMES:
        names.append(PUBLIC_NAMES[id(obj)])
    if inspect.isclass(owner) and id(owner) in PUBLIC_NAMES:
        names.append(f"{PUBLIC_NAMES[id(owner)]}.{last}")
    for page in PAGES:
        if last in getattr(importlib.import_module(page), "__all__", []) and \
                getattr(importlib.import_module(page), last) is obj:
            names.append(f"{page}.{last}")
    if hasattr(obj, "__module__") and hasattr(obj, "__qualname__"):
        names.append(f"{obj.__module__}.{obj.__qualname__}")
    return names


def _resolve_robustlv_reference(app, env, node, contnode):
    """Resolve a reference to a robustlv object written with the path of the module that defines it, or with
    a name imported into the module whose docstring holds it, to the name the object is documented under."""
    if node.get("refdomain") != "py":
        return None
    target = node.get("reftarget", "")
    context = [c for c in (node.get("py:module"), node.get("py:class")) if c]
    candidates = [target] if target.startswith("robustlv.") else []
    if node.get("py:module", "").startswith("robustlv"):
        candidates += [".".join(context + [target]), f"{node['py:module']}.{target}"]
    # The docstring's own object ("...: docstring of robustlv.control.lqr.design_control") and its modules.
    source = re.search(r"docstring of (robustlv[\w.]*)", node.source or "")
    if source:
        parts = source.group(1).split(".")
        candidates += [".".join(parts[:n] + [target]) for n in range(len(parts), 1, -1)]
    domain = env.get_domain("py")
    for candidate in candidates:
        for name in _documented_names(candidate):
            if name == target:
                continue
            found = domain.resolve_xref(env, node["refdoc"], app.builder, node["reftype"], name, node, contnode)
            if found is not None:
                return found
    return None


_ARRAY_LIKE = stringify_annotation(numpy.typing.ArrayLike, "smart")


def _name_array_like(app, what, name, obj, options, signature, return_annotation):
    """Show ``numpy.typing.ArrayLike`` by name rather than as the union of protocols numpy defines it as
    (``autodoc_type_aliases`` cannot do this for an alias inside a union)."""
    if signature is None and return_annotation is None:
        return None
    return tuple(None if text is None else text.replace(_ARRAY_LIKE, "~numpy.typing.ArrayLike")
                 for text in (signature, return_annotation))


def setup(app):
    app.connect("autodoc-process-signature", _name_array_like)
    app.connect("missing-reference", _resolve_robustlv_reference)
