"""Meta-tests of the public API: every public callable documented, every parameter named."""

import enum
import importlib
import inspect
import typing

import pytest

import hybrid

MODULES = (
    "hybrid",
    "hybrid.batch",
    "hybrid.validate",
    "models.unicycle",
    "models.drive",
    "models.backends",
    "models.fields",
    "models.source_seeking",
    "models.seeker",
    "models.presets",
    "models.formation",
    "models.avoidance",
    "models.sensing",
    "models.bouncing_ball",
    "analysis.metrics",
    "analysis.output",
    "analysis.seeking",
    "analysis.avoidance",
    "analysis.scenarios",
    "analysis.scenarios.source_seeking",
    "analysis.scenarios.bouncing_ball",
    "analysis.scenarios.avoidance",
    "analysis.cli",
    "analysis.cli.run",
    "analysis.cli.listing",
    "analysis.cli.discretisation",
    "analysis.cli.gains",
    "analysis.gains",
    "analysis.studies",
    "analysis.cli.basin",
    "analysis.claims",
    "analysis.cli.reproduce",
    "analysis.robustness",
    "analysis.cli.falsify",
)


def _public_callables():
    for module_name in MODULES:
        module = importlib.import_module(module_name)
        for name in module.__all__:
            obj = getattr(module, name)
            if not callable(obj) or typing.get_origin(obj) is not None:
                continue  # constants, and type aliases such as Callable[[float], None]
            if isinstance(obj, type) and issubclass(obj, enum.Enum):
                continue
            yield pytest.param(obj, id=f"{module_name}.{name}")


@pytest.mark.parametrize("obj", list(_public_callables()))
def test_every_parameter_of_a_public_callable_is_documented(obj):
    doc = inspect.getdoc(obj) or ""
    assert doc, f"{obj.__qualname__} has no docstring"
    try:
        parameters = inspect.signature(obj).parameters
    except (TypeError, ValueError):  # pragma: no cover - builtins
        return
    undocumented = [p for p in parameters if p not in ("self", "args") and p not in doc]
    assert not undocumented, (
        f"{obj.__qualname__}: parameters {undocumented} are not in its docstring"
    )


def test_all_is_sorted_and_complete():
    assert list(hybrid.__all__) == sorted(hybrid.__all__, key=lambda n: (n[0].islower(), n))
    for name in hybrid.__all__:
        assert hasattr(hybrid, name)
