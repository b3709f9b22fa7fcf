"""Oracles for hybrid solutions, after the HyEQ Toolbox's test suite.

``check_hybrid_time_domain`` verifies that an arc lives on a hybrid time
domain and that each kind of step starts where the system allows it;
``check_solution`` verifies that the samples satisfy the dynamics. Both raise
``AssertionError`` with the offending sample index.
"""

from __future__ import annotations

import numpy as np

from hybrid import HybridArc, HybridSystem


def check_hybrid_time_domain(
    arc: HybridArc, system: HybridSystem, *, priority: str = "jump", set_tol: float = 1e-7
) -> None:
    """t and j never decrease; exactly one advances between samples; t advances
    only from points in C (and, under jump priority, not in D); j only from D.

    ``set_tol`` is the margin tolerance for points of C on the flow's ends
    (stored step ends may be a rounding error outside C).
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
        assert D.contains(x[i], t[i], j[i]), f"jump from sample {i} which is not in D"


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
