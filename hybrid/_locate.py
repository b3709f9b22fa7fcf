"""Finding where, inside one solver step, a flow first reaches the stop side of a set.

The solver stops a flow when the state enters the jump set D (jump priority)
or leaves the flow set C. Each is a :class:`Watch`. After every solver step,
:func:`first_stop` looks for the earliest stop inside the step, on the step's
interpolant (a function of the offset ``s`` from the step's start):

1. *Check points.* The stop condition is tested at the step's end and at
   ``checks`` evenly spaced interior points (the caller raises ``checks`` to
   keep them within its time resolution).
2. *Components.* For a set built from :class:`~hybrid.Inequalities`, every
   component that changes sign between the step's two ends is located on its
   own, and the set is tested just past that crossing, or for an entry into D
   within the watch's grazing tolerance there (:meth:`Watch.grazes`). So a
   bounded set that the step enters and leaves again (an interval, a box, a
   region between lines) is found even when neither end nor any check point
   lies in it, and so is a jump set of measure zero written with equality
   constraints (a point, a segment of a line) that the flow crosses.

The guarantee: an entry into D (an exit from C) is found whenever some
component of its inequalities changes sign between the step's ends and the
set holds (D: within the grazing tolerance) just past that crossing, or the
state is in D (outside C) at a check point. Nothing is missed when each
component is monotone along the step, as for affine components along
constant-rate flows; a component that crosses zero and crosses back within
one step, with the stay shorter than the spacing of the check points, can be
missed: raise ``checks`` or lower ``max_step``. :func:`turning` tells, from the
components at the check points, whether one turned inside a step.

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

__all__ = ["Stop", "Watch", "first_stop", "locate", "turning"]

_EPS = float(np.finfo(float).eps)

Interpolant = Callable[[float], np.ndarray]
#: ``test(x, t) -> (on the stop side, signed value or None, components or None)``
Test = Callable[[np.ndarray, float], tuple[bool, float | None, np.ndarray | None]]


class Watch:
    """A stop condition along a flow: the solver's view of "entering D" or "leaving C".

    Subclasses give :meth:`test` and :meth:`components`.
    """

    __slots__ = ()

    def test(self, x: np.ndarray, t: float) -> tuple[bool, float | None, np.ndarray | None]:
        """Whether ``x`` (at time ``t``) is on the stop side; a continuous signed value,
        positive on the stop side and negative on the other, which guides the secant
        steps (``None`` for a set without one: :func:`locate` then bisects); and the
        set's components when they came with it (else ``None``)."""
        raise NotImplementedError

    def components(self, x: np.ndarray, t: float) -> np.ndarray | None:
        """The 1-D array of the set's inequality components at ``x``, whose sign
        changes are located one by one (``None`` for a set without them)."""
        raise NotImplementedError

    def grazes(self, x: np.ndarray, t: float) -> bool:
        """Whether ``x``, just past a located component crossing, counts as on the stop
        side although :meth:`test` says no: on a set's boundary within a tolerance, so
        that a set of measure zero is not stepped over. Default: never."""
        return False


class Stop:
    """A located stop: watch ``index`` holds at offset ``b`` (state ``xb``) and not at
    ``a`` (state ``xa``), with ``b - a`` within the event tolerance."""

    __slots__ = ("a", "b", "index", "xa", "xb")

    def __init__(self, index: int, a: float, xa: np.ndarray, b: float, xb: np.ndarray) -> None:
        self.index, self.a, self.xa, self.b, self.xb = index, a, xa, b, xb


def locate(
    test: Test,
    interpolant: Interpolant,
    t0: float,
    a: float,
    b: float,
    tol: float,
    xa: np.ndarray | None = None,
    xb: np.ndarray | None = None,
    fa: float | None = None,
    fb: float | None = None,
) -> tuple[float, np.ndarray, float, np.ndarray]:
    """Shrink ``[a, b]`` (offsets from ``t0``; ``a`` off the stop side, ``b`` on it)
    to width ``tol``; return ``(a, x(a), b, x(b))``. States and test values at the ends
    that are known already may be passed (``xa``, ``xb``, ``fa``, ``fb``).

    Uses the Illinois variant of regula falsi on the test's signed value where
    there is one, each point kept a few ulps inside the bracket, and a bisection
    step after two steps that did not halve the bracket, so the bracket at least
    halves every three evaluations; without a value it bisects.
    """
    xa = interpolant(a) if xa is None else xa
    xb = interpolant(b) if xb is None else xb
    fa = test(xa, t0 + a)[1] if fa is None else fa
    fb = test(xb, t0 + b)[1] if fb is None else fb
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
        holds, fm, _ = test(xm, t0 + m)
        if holds:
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


def _component_test(watch: Watch, k: int, negative: bool) -> Test:
    """The test "component ``k`` has changed sign" (it started negative or not)."""

    def test(x, t):
        c = float(watch.components(x, t)[k])
        signed = c if negative else -c
        return (c < 0.0) != negative, signed, None

    return test


class _Step:
    """The check points of one step, their states computed once for all watches."""

    __slots__ = ("h", "interpolant", "offsets", "states", "x1")

    def __init__(self, interpolant: Interpolant, h: float, x1: np.ndarray, checks: int) -> None:
        self.interpolant, self.h, self.x1 = interpolant, h, x1
        self.offsets = [h * k / (checks + 1) for k in range(1, checks + 1)]
        self.states: list[np.ndarray] = []

    def state(self, i: int) -> np.ndarray:
        while len(self.states) <= i:
            self.states.append(self.interpolant(self.offsets[len(self.states)]))
        return self.states[i]


def _earliest_for(watch, step, t0, x0, c0, span, x_span, at_span, c_span, tol, trace=None):
    """The earliest stop of ``watch`` on ``[0, span]``; ``at_span`` is its test
    ``(holds, value)`` at ``span``. ``trace``, where given, collects the components at
    the check points passed (for :func:`turning`)."""
    previous, x_previous, c_previous, v_previous = 0.0, x0, c0, None
    found = None
    for i, s in enumerate(step.offsets):
        if s >= span:
            break
        xs = step.state(i)
        holds, v, cs = watch.test(xs, t0 + s)
        if holds:
            found = (s, xs, v)
            break
        if trace is not None:
            trace.append(watch.components(xs, t0 + s) if cs is None else cs)
        previous, x_previous, c_previous, v_previous = s, xs, cs, v
    if found is None and at_span[0]:
        found = (span, x_span, at_span[1])
    best = None
    if found is not None:
        s, xs, v = found
        best = locate(
            watch.test, step.interpolant, t0, previous, s, tol, x_previous, xs, v_previous, v
        )
        if previous == 0.0:
            return best  # nothing comes before the first check bracket's stop
        upper, x_upper = previous, x_previous
        if c_previous is None:
            c_previous = watch.components(x_previous, t0 + previous)
        c_upper = c_previous
    else:
        upper, x_upper, c_upper = span, x_span, c_span
    if c0 is None or c_upper is None:
        return best
    # a component that changes sign before the first check point on the stop side:
    # the set may be entered (and left again) between check points
    flips = [k for k, (a, b) in enumerate(zip(c0.tolist(), c_upper.tolist())) if (a < 0) != (b < 0)]
    for k in flips:
        test = _component_test(watch, k, bool(c0[k] < 0.0))
        a, xa, b, xb = locate(test, step.interpolant, t0, 0.0, upper, tol, x0, x_upper)
        if (best is None or b < best[2]) and (
            watch.test(xb, t0 + b)[0] or watch.grazes(xb, t0 + b)
        ):
            best = (a, xa, b, xb)
    return best


def first_stop(
    watches: list[Watch],
    interpolant: Interpolant,
    t0: float,
    h: float,
    x0: np.ndarray,
    x1: np.ndarray,
    start_components: list[np.ndarray | None],
    checks: int,
    tol: float,
    traces: list[list[np.ndarray | None]] | None = None,
) -> tuple[Stop | None, list[np.ndarray | None]]:
    """The earliest stop inside the step from offset 0 (state ``x0``) to ``h`` (``x1``),
    and each watch's components at the step's end (for the next step's start).

    ``start_components`` holds each watch's components at the start (``None`` for a
    watch without them). A later watch's stop replaces an earlier one's only when it
    comes more than ``2 tol`` before it (the earlier watch wins a tie). ``traces``,
    where given, receives for each watch searched before a stop was found its
    components at the start, at the check points and at the end (:func:`turning`).
    """
    step = _Step(interpolant, h, x1, checks)
    best: Stop | None = None
    end_components: list[np.ndarray | None] = []
    for index, watch in enumerate(watches):
        c0 = start_components[index]
        if best is None:
            holds, v, c1 = watch.test(x1, t0 + h)
            if c1 is None:
                c1 = watch.components(x1, t0 + h)
            end_components.append(c1)
            trace = None if traces is None else [c0]
            found = _earliest_for(watch, step, t0, x0, c0, h, x1, (holds, v), c1, tol, trace)
            if trace is not None:
                traces.append([*trace, c1])
        else:
            end_components.append(None)  # the flow stops in this step: no next step
            # a later watch comes first only if it holds before the earlier one's
            # bracket, whose left end (within tol of its stop) is known already
            holds, v, c_a = watch.test(best.xa, t0 + best.a)
            if c_a is None and c0 is not None:
                c_a = watch.components(best.xa, t0 + best.a)
            found = _earliest_for(watch, step, t0, x0, c0, best.a, best.xa, (holds, v), c_a, tol)
            if found is not None and found[2] > best.b - 2.0 * tol:
                found = None  # simultaneous within the tolerance: the earlier watch wins
        if found is not None:
            best = Stop(index, *found)
    return best, end_components


def turning(trace: list[np.ndarray | None]) -> int | None:
    """The first inequality component whose values along a step (``trace``: at its
    start, check points and end) change direction, beyond rounding; ``None`` when
    every component is monotone there (or the set has none)."""
    if any(c is None for c in trace) or len({c.shape for c in trace}) != 1:
        return None
    values = np.array(trace)
    if values.shape[0] < 3:
        return None
    steps = np.diff(values, axis=0)
    noise = 8.0 * _EPS * np.max(np.abs(values), axis=0)
    signs = np.where(np.abs(steps) > noise, np.sign(steps), 0.0)
    for k in range(values.shape[1]):
        moving = signs[:, k][signs[:, k] != 0.0]
        if moving.size > 1 and np.any(moving[1:] != moving[0]):
            return k
    return None
