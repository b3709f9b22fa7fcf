"""Adapt user maps to one form: ``fn(x)``, ``fn(x, t)`` or ``fn(x, t, j)`` for systems,
``fn(x)``, ``fn(x, u)``, ``fn(x, u, t)`` or ``fn(x, u, t, j)`` for subsystems."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

__all__ = ["SUBSYSTEM_ARGUMENTS", "SYSTEM_ARGUMENTS", "arity", "as_ode_rhs", "as_xtj", "as_xutj"]

#: The arguments a system's maps and sets may take, in order.
SYSTEM_ARGUMENTS = ("x", "t", "j")
#: The arguments a subsystem's maps may take, in order (HyEQ's ``HybridSubsystem``).
SUBSYSTEM_ARGUMENTS = ("x", "u", "t", "j")


def _forms(arguments: tuple[str, ...]) -> str:
    forms = [f"({', '.join(arguments[:n])})" for n in range(1, len(arguments) + 1)]
    return ", ".join(forms[:-1]) + " or " + forms[-1]


def arity(fn: Callable[..., Any], name: str, arguments: tuple[str, ...] = SYSTEM_ARGUMENTS) -> int:
    """Return how many of ``arguments`` (default ``(x, t, j)``) the callable ``fn`` accepts.

    Parameters with defaults, keyword-only parameters and ``**kwargs`` are not
    counted; ``*args`` counts as accepting all of them.

    Raises
    ------
    TypeError
        If ``fn`` is not callable or takes no positional argument or more than
        ``len(arguments)``.
    """
    if not callable(fn):
        raise TypeError(f"`{name}` must be callable, got {fn!r} of type {type(fn).__name__}")
    try:
        parameters = inspect.signature(fn).parameters.values()
    except (TypeError, ValueError):  # builtins without a signature: assume fn(x)
        return 1
    positional = 0
    for p in parameters:
        if p.kind is p.VAR_POSITIONAL:
            return len(arguments)
        if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) and p.default is p.empty:
            positional += 1
    if not 1 <= positional <= len(arguments):
        raise TypeError(
            f"`{name}` must take {_forms(arguments)}; it takes {positional} "
            "required positional arguments"
        )
    return positional


def as_xtj(fn: Callable[..., Any], name: str) -> Callable[[Any, float, int], Any]:
    """Return ``fn`` as a function of ``(x, t, j)`` whatever of them it takes."""
    n = arity(fn, name)
    if n == 3:
        return fn
    if n == 2:
        return lambda x, t, j: fn(x, t)
    return lambda x, t, j: fn(x)


def as_xutj(fn: Callable[..., Any] | None, name: str) -> tuple[Callable[..., Any] | None, int]:
    """``fn`` as a function of ``(x, u, t=0, j=0)``, and how many of them it takes
    (``(None, 0)`` for ``None``)."""
    if fn is None:
        return None, 0
    n = arity(fn, name, SUBSYSTEM_ARGUMENTS)
    if n == 4:
        return (lambda x, u, t=0.0, j=0: fn(x, u, t, j)), 4
    if n == 3:
        return (lambda x, u, t=0.0, j=0: fn(x, u, t)), 3
    if n == 2:
        return (lambda x, u, t=0.0, j=0: fn(x, u)), 2
    return (lambda x, u, t=0.0, j=0: fn(x)), 1


def as_ode_rhs(fn: Callable[..., Any], name: str) -> Callable[[int], Callable[[float, Any], Any]]:
    """``fn`` of ``x``, ``(x, t)`` or ``(x, t, j)`` as a maker of an ODE solver's
    ``fun(t, y)`` at jump count ``j``: each ``fun`` adds one call layer to ``fn``."""
    n = arity(fn, name)
    if n == 3:
        return lambda j: lambda t, y: fn(y, t, j)
    if n == 2:
        return lambda j: lambda t, y: fn(y, t)
    return lambda j: lambda t, y: fn(y)
