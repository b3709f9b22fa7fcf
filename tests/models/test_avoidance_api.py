"""The avoidance room's public API: one sorted list, every parameter documented."""

import inspect

import pytest

import models.avoidance as avoidance


def test_all_is_sorted_and_complete():
    names = list(avoidance.__all__)
    assert names == sorted(names, key=lambda n: (not n.isupper(), n[0].islower(), n))
    for name in names:
        assert hasattr(avoidance, name)
    public = {n for n in dir(avoidance) if not n.startswith("_")}
    assert public == set(names)


@pytest.mark.parametrize("name", [n for n in avoidance.__all__ if callable(getattr(avoidance, n))])
def test_every_parameter_of_a_public_callable_is_documented(name):
    obj = getattr(avoidance, name)
    doc = inspect.getdoc(obj) or ""
    assert doc, f"{name} has no docstring"
    try:
        parameters = inspect.signature(obj).parameters
    except (TypeError, ValueError):  # pragma: no cover - builtins
        return
    undocumented = [p for p in parameters if p != "self" and p not in doc]
    assert not undocumented, f"{name}: parameters {undocumented} are not in its docstring"
