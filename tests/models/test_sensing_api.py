"""Every public callable of models.sensing documents all its parameters."""

import inspect

import pytest

import models.sensing as sensing


def _public():
    for name in sensing.__all__:
        obj = getattr(sensing, name)
        if callable(obj):
            yield pytest.param(obj, id=name)
            if isinstance(obj, type):
                for attr, member in vars(obj).items():
                    if callable(member) and not attr.startswith("_"):
                        yield pytest.param(member, id=f"{name}.{attr}")


@pytest.mark.parametrize("obj", list(_public()))
def test_every_parameter_is_documented(obj):
    doc = inspect.getdoc(obj) or ""
    assert doc, f"{obj.__qualname__} has no docstring"
    names = [p for p in inspect.signature(obj).parameters if p not in ("self", "args")]
    missing = [p for p in names if p not in doc]
    assert not missing, f"{obj.__qualname__}: {missing} not in its docstring"


def test_all_is_complete():  # its order is ruff's (RUF022)
    for name in sensing.__all__:
        assert hasattr(sensing, name)
