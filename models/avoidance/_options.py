"""Options shared by the avoidance laws (private)."""

from __future__ import annotations

__all__ = ["EVALUATION_POINTS", "check_choice"]

#: Where a closed loop evaluates a barrier: at the signal sensor or at the robot's centre.
EVALUATION_POINTS = ("sensor", "centre")


def check_choice(name: str, value, allowed: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``allowed``; raise naming the parameter otherwise."""
    if value not in allowed:
        raise ValueError(f"`{name}` must be one of {allowed}, got {value!r}")
    return value
