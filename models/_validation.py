"""Argument checks shared by the model dataclasses (private)."""

from __future__ import annotations

import math
import numbers

__all__ = ["check_nonnegative", "check_point", "check_positive", "check_real"]


def check_real(name: str, value) -> float:
    """Return ``value`` as a float; raise if it is not a finite real number."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(
            f"{name} must be a real number, got {value!r} of type {type(value).__name__}"
        )
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return value


def check_positive(name: str, value) -> float:
    """Return ``value`` as a float; raise unless it is finite and > 0."""
    value = check_real(name, value)
    if value <= 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return value


def check_nonnegative(name: str, value) -> float:
    """Return ``value`` as a float; raise unless it is finite and >= 0."""
    value = check_real(name, value)
    if value < 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return value


def check_point(name: str, value) -> tuple[float, float]:
    """Return ``value`` as an ``(x, y)`` tuple of finite floats."""
    try:
        x, y = value
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair (x, y), got {value!r}") from None
    return (check_real(f"{name}[0]", x), check_real(f"{name}[1]", y))
