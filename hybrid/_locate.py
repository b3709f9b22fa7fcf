"""Finding where, inside one solver step, a flow first reaches the stop side of a set.

The solver stops a flow when the state enters the jump set D (jump priority)
or leaves the flow set C. Each is a :class:`Watch`. After every solver step,
:func:`first_stop` looks for the earliest stop inside the step, on the step's
interpolant (a function of the offset ``s`` from the step's start):

1. *Check points.* The stop condition is tested at the step's end and at
   ``checks`` evenly spaced interior points.
2. *Components.* For a set built from :class:`~hybrid.Inequalities`, every
   component that changes sign between the step's two ends is located on its
   own, and the set is tested just past that crossing. So a bounded set that
   the step enters and leaves again (an interval, a box, a region between
   lines) is found even when neither end nor any check point lies in it.

The guarantee: an entry into D (an exit from C) is found whenever some
component of its inequalities changes sign between the step's ends and the
set holds just past that crossing, or the state is in D (outside C) at a check
point. Nothing is missed when each component is monotone along the step, as
for affine components along constant-rate flows; a component that crosses
zero and crosses back within one step, with the stay shorter than the spacing
of the check points, can be missed: raise ``checks`` or lower ``max_step``.

:func:`locate` then shrinks the bracket to the event tolerance and returns its
two ends: the last point off the stop side and the first on it. The state
handed on is on the side of the guard that caused the stop, never a hair short
of it (an interpolated event state a hair on the wrong side re-triggers or
stalls a naive restart).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = ["Stop", "Watch", "first_stop", "locate"]

_EPS = float(np.finfo(float).eps)

Interpolant = Callable[[float], np.ndarray]


class Watch:
    """A stop condition along a flow.

    ``stop(x, t)`` says whether ``x`` is on the stop side; ``value(x, t)`` (when
    given) is a continuous function positive on the stop side and negative on
    the other, which guides the secant steps (without it :func:`locate`
    bisects); ``components(x, t)`` (when given) returns the 1-D array of the
    set's inequality components, whose sign changes are located one by one.
    """

    __slots__ = ("components", "stop", "value")

    def __init__(
        self,
        stop: Callable[[np.ndarray, float], bool],
        value: Callable[[np.ndarray, float], float] | None = None,
        components: Callable[[np.ndarray, float], np.ndarray] | None = None,
    ) -> None:
        self.stop, self.value, self.components = stop, value, components


class Stop:
    """A located stop: watch ``index`` holds at offset ``b`` (state ``xb``) and not at
    ``a`` (state ``xa``), with ``b - a`` within the event tolerance."""

    __slots__ = ("a", "b", "index", "xa", "xb")

    def __init__(self, index: int, a: float, xa: np.ndarray, b: float, xb: np.ndarray) -> None:
        self.index, self.a, self.xa, self.b, self.xb = index, a, xa, b, xb


def locate(
    stop: Callable[[np.ndarray, float], bool],
    value: Callable[[np.ndarray, float], float] | None,
    interpolant: Interpolant,
    t0: float,
    a: float,
    b: float,
    tol: float,
    xa: np.ndarray | None = None,
    xb: np.ndarray | None = None,
) -> tuple[float, np.ndarray, float, np.ndarray]:
    """Shrink ``[a, b]`` (offsets from ``t0``; ``a`` off the stop side, ``b`` on it)
    to width ``tol``; return ``(a, x(a), b, x(b))``.

    Uses the Illinois variant of regula falsi on ``value`` where there is one,
    each point kept a few ulps inside the bracket, and a bisection step after
    two steps that did not halve the bracket, so the bracket at least halves
    every three evaluations; without a value it bisects.
    """
    xa = interpolant(a) if xa is None else xa
    xb = interpolant(b) if xb is None else xb
    fa = fb = None
    if value is not None:
        fa, fb = value(xa, t0 + a), value(xb, t0 + b)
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
        fm = value(xm, t0 + m) if value is not None else None
        if stop(xm, t0 + m):
            b, xb, fb = m, xm, fm
            if side == 1 and fa is not None:
                fa *= 0.5
            side = 1
        else:
            a, xa, fa = m, xm, fm
            if side == -1 and fb is not None:
                fb *= 0.5
            side = -1
        slow = slow + 1 if b - a > 0.5 * width else 0
    return a, xa, b, xb


def _component_crossing(watch, k, c0k, interpolant, t0, h, tol, x0, x1):
    """Locate where component ``k`` of ``watch`` (``c0k`` at the start) changes sign."""
    negative = c0k < 0.0

    def flipped(x, t):
        return bool((watch.components(x, t)[k] < 0.0) != negative)

    def signed(x, t):
        c = float(watch.components(x, t)[k])
        return c if negative else -c

    return locate(flipped, signed, interpolant, t0, 0.0, h, tol, x0, x1)


def first_stop(
    watches: list[Watch],
    interpolant: Interpolant,
    t0: float,
    h: float,
    x0: np.ndarray,
    x1: np.ndarray,
    start_components: list[np.ndarray | None],
    end_components: list[np.ndarray | None],
    checks: int,
    tol: float,
) -> Stop | None:
    """The earliest stop inside the step from offset 0 (state ``x0``) to ``h`` (``x1``).

    ``start_components``/``end_components`` hold each watch's components at the
    two ends (``None`` for a watch without them). Of stops within ``2 tol`` of
    the earliest, the first watch in the list is kept.
    """
    offsets = [h * k / (checks + 1) for k in range(1, checks + 1)]
    states: list[np.ndarray] = []
    stops: list[Stop] = []
    for index, watch in enumerate(watches):
        upper, found = h, None
        previous, x_previous = 0.0, x0
        for i in range(checks + 1):
            if i == checks:
                s, xs = h, x1
            else:
                s = offsets[i]
                if i == len(states):
                    states.append(interpolant(s))
                xs = states[i]
            if watch.stop(xs, t0 + s):
                found, upper = (previous, x_previous, s, xs), s
                break
            previous, x_previous = s, xs
        if found is not None:
            a, xa, b, xb = found
            a, xa, b, xb = locate(watch.stop, watch.value, interpolant, t0, a, b, tol, xa, xb)
            stops.append(Stop(index, a, xa, b, xb))
        c0, c1 = start_components[index], end_components[index]
        if c0 is None or c1 is None:
            continue
        for k in np.flatnonzero((c0 < 0.0) != (c1 < 0.0)):
            a, xa, b, xb = _component_crossing(
                watch, int(k), float(c0[k]), interpolant, t0, h, tol, x0, x1
            )
            if b < upper and watch.stop(xb, t0 + b):
                stops.append(Stop(index, a, xa, b, xb))
    if not stops:
        return None
    earliest = min(stop.b for stop in stops)
    return min(
        (stop for stop in stops if stop.b <= earliest + 2.0 * tol),
        key=lambda stop: (stop.index, stop.b),
    )
