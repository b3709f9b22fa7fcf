"""Meta-tests of the public API: every name documented, every parameter described."""

import enum
import inspect

import pytest

import hybrid


def _public_callables():
    for name in hybrid.__all__:
        obj = getattr(hybrid, name)
        if callable(obj) and not (isinstance(obj, type) and issubclass(obj, enum.Enum)):
            yield name, obj


@pytest.mark.parametrize(("name", "obj"), list(_public_callables()))
def test_every_parameter_of_a_public_callable_is_documented(name, obj):
    doc = inspect.getdoc(obj) or ""
    assert doc, f"{name} has no docstring"
    try:
        parameters = inspect.signature(obj).parameters
    except (TypeError, ValueError):  # pragma: no cover - builtins
        return
    undocumented = [p for p in parameters if p not in ("self", "args") and p not in doc]
    assert not undocumented, f"{name}: parameters {undocumented} are not in its docstring"


def test_all_is_sorted_and_complete():
    assert list(hybrid.__all__) == sorted(hybrid.__all__, key=lambda n: (n[0].islower(), n))
    for name in hybrid.__all__:
        assert hasattr(hybrid, name)
