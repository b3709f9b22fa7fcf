"""Adapt user maps written as ``fn(x)``, ``fn(x, t)`` or ``fn(x, t, j)`` to one form."""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import Any

__all__ = ["arity", "as_ode_rhs", "as_xtj"]


def arity(fn: Callable[..., Any], name: str) -> int:
    """Return how many of ``(x, t, j)`` the callable ``fn`` accepts (1, 2 or 3).

    Parameters with defaults, keyword-only parameters and ``**kwargs`` are not
    counted; ``*args`` counts as accepting all three.

    Raises
    ------
    TypeError
        If ``fn`` is not callable or takes no positional argument or more than three.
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
            return 3
        if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) and p.default is p.empty:
            positional += 1
    if not 1 <= positional <= 3:
        raise TypeError(
            f"`{name}` must take (x), (x, t) or (x, t, j); it takes {positional} "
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


def as_ode_rhs(fn: Callable[..., Any], name: str) -> Callable[[int], Callable[[float, Any], Any]]:
    """``fn`` of ``x``, ``(x, t)`` or ``(x, t, j)`` as a maker of an ODE solver's
    ``fun(t, y)`` at jump count ``j``: each ``fun`` adds one call layer to ``fn``."""
    n = arity(fn, name)
    if n == 3:
        return lambda j: lambda t, y: fn(y, t, j)
    if n == 2:
        return lambda j: lambda t, y: fn(y, t)
    return lambda j: lambda t, y: fn(y)
