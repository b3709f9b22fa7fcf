"""Oracles for hybrid solutions, after the HyEQ Toolbox's test suite.

``check_hybrid_time_domain`` verifies that an arc lives on a hybrid time
domain and that each kind of step starts where the system allows it;
``check_solution`` verifies that the samples satisfy the dynamics. Both raise
``AssertionError`` with the offending sample index. ``interval_reference`` is a
second, exact solver for constant-rate flows between interval sets.
"""

from __future__ import annotations

import math

import numpy as np

from hybrid import HybridArc, HybridSystem


def check_hybrid_time_domain(
    arc: HybridArc,
    system: HybridSystem,
    *,
    priority: str = "jump",
    set_tol: float = 1e-7,
    jump_tol: float | None = None,
) -> None:
    """t and j never decrease; exactly one advances between samples; t advances
    only from points in C (and, under jump priority, not in D); j only from D.

    ``set_tol`` is the margin tolerance for points of C on the flow's ends
    (stored step ends may be a rounding error outside C). ``jump_tol`` (default:
    exact membership) is the margin tolerance for points of D where jumps start: a
    jump set entered at a located crossing counts within ``boundary_tol`` of it.
    """
    t, j, x = arc.t, arc.j, arc.x
    dt, dj = np.diff(t), np.diff(j)
    assert np.all(dt >= 0), f"t decreases at sample {np.argmin(dt)}"
    assert np.all((dj == 0) | (dj == 1)), f"j changes by other than 0 or 1 at {np.argmax(dj)}"
    both = (dt > 0) & (dj > 0)
    assert not both.any(), f"t and j advance together at sample {np.argmax(both)}"
    C, D = system.flow_set, system.jump_set
    for i in np.flatnonzero(dt > 0):
        if C.has_margin:
            m = C.margin(x[i], t[i], j[i])
            assert m >= -set_tol, f"flow from sample {i} which is outside C (margin {m})"
        if priority == "jump":
            assert not D.contains(x[i], t[i], j[i]), (
                f"flow from sample {i} which is in D under jump priority"
            )
    for i in np.flatnonzero(dj > 0):
        if jump_tol is None or not D.has_margin:
            assert D.contains(x[i], t[i], j[i]), f"jump from sample {i} which is not in D"
        else:
            m = D.margin(x[i], t[i], j[i])
            assert m >= -jump_tol, f"jump from sample {i} which is not in D (margin {m})"


def check_solution(
    arc: HybridArc, system: HybridSystem, *, flow_rtol: float = 1e-3, jump_atol: float = 1e-8
) -> None:
    """During flows, the finite difference of x matches f (to ``flow_rtol`` of the
    step's scale, midpoint rule); at jumps, ``x+ = g(x)`` to ``jump_atol``."""
    t, j, x = arc.t, arc.j, arc.x
    for i in range(len(arc) - 1):
        if j[i + 1] == j[i] + 1:
            expected = np.asarray(system.g(x[i], t[i], j[i]), dtype=float)
            err = np.max(np.abs(x[i + 1] - expected))
            assert err <= jump_atol, f"x+ != g(x) at sample {i}: error {err}"
        elif t[i + 1] > t[i]:
            h = t[i + 1] - t[i]
            slope = (x[i + 1] - x[i]) / h
            f0 = np.asarray(system.f(x[i], t[i], j[i]), dtype=float)
            f1 = np.asarray(system.f(x[i + 1], t[i + 1], j[i]), dtype=float)
            scale = np.max(np.abs(f0)) + np.max(np.abs(f1)) + 1.0
            err = np.max(np.abs(slope - 0.5 * (f0 + f1)))
            assert err <= flow_rtol * scale, f"dx/dt != f(x) on step {i}: error {err}"


def interval_reference(
    c: tuple[float, float],
    d: tuple[float, float],
    reset: float,
    x0: tuple[float, float],
    t_span: tuple[float, float],
    j_span: tuple[int, int],
    priority: str,
    rng: np.random.Generator | None = None,
) -> tuple[list[tuple[float, int, float]], str, float]:
    """An exact, independent solver for ``p' = v, v' = 0`` on ``C = [c0, c1]``, ``D = [d0,
    d1]`` with ``(p, v)+ = (reset, -v)``: crossing times are ``(bound - p) / v``.

    It follows the HyEQ solution concept and the rules of ``docs/semantics.md`` with
    exact set membership (no ``boundary_tol``): jump priority jumps in D and flows
    until D is entered or C left; flow priority flows while it can and jumps at the
    last point of C if it is in D, else from the first point outside if that is; random
    priority draws ``rng.random() < 0.5`` (jump) at every point of C ∩ D where a flow
    starts or a flow enters D, and a flow chosen there runs under the flow rule.

    Under jump or flow priority a jump to a state ``(p, v)`` already visited at the
    same instant ends the solution (rule R9, cause ``"cycle"``), that jump included.

    Returns the jumps as ``(t, j, p before the jump)``, the cause (``"t_end"``,
    ``"j_end"``, ``"outside"`` or ``"cycle"``) and the final time. Events are assumed not to fall
    exactly on ``t_end`` (choose the span off them).
    """
    (c0, c1), (d0, d1) = c, d
    p, v = x0
    t, t_end = t_span
    j, j_end = j_span
    jumps: list[tuple[float, int, float]] = []

    def in_c(q):
        return c0 <= q <= c1

    def in_d(q):
        return d0 <= q <= d1

    def decide(inside_c, inside_d):
        if priority == "jump":
            return inside_d, False
        if priority == "flow" or not (inside_c and inside_d):
            return inside_d and not inside_c, priority == "flow"
        jump = bool(rng.random() < 0.5)
        return jump, not jump

    inside_c, inside_d = in_c(p), in_d(p)
    visited: set[tuple[float, float]] = set()  # the states visited by jumps at instant t
    instant = None
    while True:
        jump, flow_only = decide(inside_c, inside_d)
        if jump:
            if j >= j_end:
                return jumps, "j_end", t
            if t != instant:
                instant, visited = t, {(p, v)}
            jumps.append((t, j, p))
            p, v, j = reset, -v, j + 1
            if priority != "random" and (p, v) in visited:
                return jumps, "cycle", t
            visited.add((p, v))
            inside_c, inside_d = in_c(p), in_d(p)
            continue
        if not inside_c:
            return jumps, "outside", t
        if t >= t_end:
            return jumps, "t_end", t
        leave = math.inf if v == 0 else ((c1 - p) / v if v > 0 else (c0 - p) / v)
        enter = math.inf
        if not flow_only and not inside_d:
            if v > 0 and p < d0:
                enter = (d0 - p) / v
            elif v < 0 and p > d1:
                enter = (d1 - p) / v
        s = min(leave, enter)
        if t_end - t < s:
            p, t = p + v * (t_end - t), t_end
            inside_c, inside_d = True, in_d(p)
            continue
        t = t + s
        if enter <= leave:  # entered D (entering D wins a tie with leaving C)
            p = d0 if v > 0 else d1  # the bound reached, exactly
            inside_c, inside_d = in_c(p), True
        elif in_d(p := c1 if v > 0 else c0) or in_d(p + math.copysign(1e-9, v)):
            inside_c, inside_d = False, True  # the last point of C, or just past it, is in D
        else:
            return jumps, "outside", t
