"""Locating the instant a flow reaches the stop side of a guard.

The solver stops a flow when the state enters the jump set (jump priority) or
leaves the flow set. Given a step ``[a, b]`` whose start is not on the stop side
and whose end is, :func:`locate` shrinks the bracket until it is narrower than
the tolerance and returns its *stop-side* end, so the state handed to the jump
map (or to the termination check) is on the side of the guard that caused the
stop, never a hair short of it (see ``STYLE.md``: an interpolated event state a
hair on the wrong side re-triggers or stalls a naive restart).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = ["Guard", "locate"]

_EPS = float(np.finfo(float).eps)


class Guard:
    """A stop condition along a flow: ``stop(x, t)`` and an optional continuous ``value``.

    ``value`` (when given) is positive on the stop side and negative on the
    other, and guides the secant steps; without it :func:`locate` bisects.
    """

    __slots__ = ("stop", "value")

    def __init__(
        self,
        stop: Callable[[np.ndarray, float], bool],
        value: Callable[[np.ndarray, float], float] | None = None,
    ) -> None:
        self.stop = stop
        self.value = value


def locate(
    guard: Guard,
    interpolant: Callable[[float], np.ndarray],
    a: float,
    b: float,
    tol: float,
) -> tuple[float, np.ndarray]:
    """Return ``(t, x)`` on the stop side, within ``tol`` (in time) of the crossing.

    ``a`` must be off the stop side and ``b`` on it; if ``a`` is already on the
    stop side (a flow started on the boundary, moving out), ``a`` is returned.
    Uses the Illinois variant of regula falsi on ``guard.value`` where there is
    one, each point kept a few ulps inside the bracket, and a bisection step
    after two steps that did not halve the bracket, so the bracket at least
    halves every three evaluations; without a value it bisects.
    """
    xa = interpolant(a)
    if guard.stop(xa, a):
        return a, xa
    xb = interpolant(b)
    fa = fb = None
    if guard.value is not None:
        fa, fb = guard.value(xa, a), guard.value(xb, b)
    tol = max(tol, 4.0 * _EPS * max(abs(a), abs(b)))
    nudge = min(0.5 * tol, 2.0 * _EPS * max(abs(a), abs(b)))
    side = 0  # which end was kept by the last step (Illinois halving)
    slow = 0  # consecutive steps that did not halve the bracket
    while b - a > tol:
        width = b - a
        m = 0.5 * (a + b)
        if slow < 2 and fa is not None and fb is not None and math.isfinite(fa - fb) and fa != fb:
            s = b - fb * (b - a) / (fb - fa)
            if a <= s <= b:
                # a few ulps from either end, so a secant step that lands a hair
                # short of the crossing is followed by one just past it
                m = min(max(s, a + nudge), b - nudge)
        xm = interpolant(m)
        fm = guard.value(xm, m) if guard.value is not None else None
        if guard.stop(xm, m):
            b, xb, fb = m, xm, fm
            if side == 1 and fa is not None:
                fa *= 0.5
            side = 1
        else:
            a, fa = m, fm
            if side == -1 and fb is not None:
                fb *= 0.5
            side = -1
        slow = slow + 1 if b - a > 0.5 * width else 0
    return b, xb
