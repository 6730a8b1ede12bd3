"""Every callable a package exports in ``__all__`` has complete type hints, and they name real types.

"Callable" covers functions, and for exported classes their constructor (a dataclass's
generated ``__init__`` takes its annotations from the fields) and their public methods and
properties. A hint must also evaluate (``typing.get_type_hints``), so that a misspelt or
unimported name in a postponed annotation is caught here rather than by a reader.
"""

import dataclasses
import functools
import importlib
import inspect
import typing

import pytest
from conftest import ROOT

import robustlv


def public_packages():
    """``robustlv`` and each of its subpackages whose ``__init__.py`` defines ``__all__``."""
    names = ["robustlv"]
    for init in sorted((ROOT / "robustlv").glob("*/__init__.py")):
        if "__all__" in init.read_text():
            names.append(f"robustlv.{init.parent.name}")
    return names


def exported_callables(package):
    """``(qualified name, function, skip_first)`` for every callable ``package.__all__`` exports."""
    module = importlib.import_module(package)
    for name in module.__all__:
        obj = getattr(module, name)
        if inspect.isfunction(obj):
            yield f"{package}.{name}", obj, False
        elif inspect.isclass(obj):
            init = obj.__dict__.get("__init__")
            if init is not None and not dataclasses.is_dataclass(obj):
                yield f"{package}.{name}.__init__", init, True
            for attribute, value in obj.__dict__.items():
                if attribute.startswith("_"):
                    continue
                if isinstance(value, staticmethod):
                    yield f"{package}.{name}.{attribute}", value.__func__, False
                elif isinstance(value, classmethod):
                    yield f"{package}.{name}.{attribute}", value.__func__, True
                elif isinstance(value, property):
                    yield f"{package}.{name}.{attribute}", value.fget, True
                elif isinstance(value, functools.cached_property):
                    yield f"{package}.{name}.{attribute}", value.func, True
                elif inspect.isfunction(value):
                    yield f"{package}.{name}.{attribute}", value, True


def missing_hints(function, skip_first):
    """Names of the parameters without an annotation, and ``"return"`` if the return has none."""
    signature = inspect.signature(function)
    parameters = list(signature.parameters.values())[1 if skip_first else 0:]
    missing = [p.name for p in parameters if p.annotation is inspect.Parameter.empty]
    if signature.return_annotation is inspect.Signature.empty:
        missing.append("return")
    return missing


def unresolved_hints(function):
    """The error of evaluating the function's annotations, or None when they all name real objects."""
    try:
        typing.get_type_hints(function, localns={"robustlv": robustlv})
    except Exception as error:  # noqa: BLE001 - any failure to evaluate is the finding
        return f"{type(error).__name__}: {error}"
    return None


def test_the_packages_with_an_all_are_found():
    packages = public_packages()
    assert len(packages) == 14
    for package in packages:
        assert list(exported_callables(package)), f"{package} exports no callable"


@pytest.mark.parametrize("package", public_packages())
def test_every_exported_callable_is_fully_annotated(package):
    gaps = {name: missing for name, function, skip in exported_callables(package)
            if (missing := missing_hints(function, skip))}
    assert not gaps, f"{package}: parameters or returns without a type hint: {gaps}"


@pytest.mark.parametrize("package", public_packages())
def test_every_exported_annotation_evaluates(package):
    errors = {name: error for name, function, _ in exported_callables(package)
              if (error := unresolved_hints(function))}
    assert not errors, f"{package}: type hints that do not evaluate: {errors}"


def test_the_checks_catch_a_missing_and_a_misspelt_hint():
    def bare(x, y: int = 0):
        return x + y

    def misspelt(x: "NoSuchType") -> int:  # noqa: F821
        return 0

    assert missing_hints(bare, False) == ["x", "return"]
    assert missing_hints(misspelt, False) == []
    assert unresolved_hints(misspelt) is not None
