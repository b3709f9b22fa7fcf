"""Rule R5's time resolution: sets that move with ``t``, or that a step passes through
and leaves, are not stepped over; a long step in which a set's component turned is
noted in ``HybridArc.warnings``.

Regressions: ``x' = 1`` reset to 0 on ``D = {x >= 2 + sin 3t}`` over 15 s: the
constant-rate flow's steps are long (its error estimate is zero), the threshold
turns inside them, and the first jumps were found at 2.82 instead of 1.30; a chord of
0.17 through a disc D of radius 0.1 was missed even with ``checks = 50``, the check
points being per solver step. The references are independent: the jump times are
the roots of ``t - t_k = threshold(t)`` found by ``scipy.optimize.brentq`` on a fine
scan, the disc's entry is ``5 - sqrt(r^2 - y0^2)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from hybrid import HybridSystem, Inequalities, simulate
from tests.hybrid.examples import timer

METHODS = ("RK45", "RK23", "DOP853")


def _chaser(threshold) -> HybridSystem:
    """``x' = 1`` on ``C = {x <= threshold(t)}``, reset to 0 on ``D = {x >= threshold(t)}``."""
    return HybridSystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Inequalities(lambda x, t: threshold(t) - x[0]),
        Inequalities(lambda x, t: x[0] - threshold(t)),
    )


def _reference_jumps(threshold, t_end: float, scan: float = 1e-4):
    """The jump times and, for each, how long ``x`` would stay in D and how fast it
    crosses into it (for the property's conditions)."""
    times, stays, slopes = [], [], []
    start = 0.0
    while True:
        grid = np.arange(start + scan, t_end + scan, scan)
        gap = grid - start - threshold(grid)
        inside = np.flatnonzero(gap >= 0.0)
        if inside.size == 0:
            return np.array(times), np.array(stays), np.array(slopes)
        i = inside[0]
        gap_at = lambda s, t0=start: s - t0 - threshold(s)  # noqa: E731
        root = brentq(gap_at, grid[i] - scan, grid[i], xtol=1e-14)
        outside = np.flatnonzero(gap[i:] < 0.0)
        stays.append(scan * outside[0] if outside.size else math.inf)
        slopes.append(abs(1.0 - (threshold(root + 1e-7) - threshold(root - 1e-7)) / 2e-7))
        times.append(root)
        start = root


def _sine(t):
    return 2.0 + np.sin(3.0 * t)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("priority", ["jump", "flow"])
def test_a_threshold_moving_with_t_is_not_stepped_over(priority, method):
    exact, _, _ = _reference_jumps(_sine, 15.0)
    assert exact[0] == pytest.approx(1.3039, abs=1e-4)
    arc = simulate(_chaser(_sine), [0.0], (0.0, 15.0), 100, priority=priority, method=method)
    np.testing.assert_allclose(arc.jump_times, exact, rtol=0, atol=1e-8)


def test_a_step_in_which_a_moving_set_turns_is_noted_in_the_warnings():
    arc = simulate(_chaser(_sine), [0.0], (0.0, 15.0), 100)
    assert any("changed direction" in w and "`resolution`" in w for w in arc.warnings)


def test_monotone_components_give_no_warning():
    arc = simulate(timer(0.25), [0.0], (0.0, 10.0), 100)
    assert arc.warnings == ()


@pytest.mark.parametrize("method", METHODS)
def test_a_short_chord_through_a_small_disc_is_found(method):
    """From (0, y0) at unit speed past a disc of radius 0.1 at (5, 0): a chord of 0.17."""
    radius, y0 = 0.1, math.sqrt(0.1**2 - 0.085**2)
    disc = Inequalities(lambda x: radius**2 - (x[0] - 5.0) ** 2 - x[1] ** 2)
    system = HybridSystem(
        lambda x: np.array([1.0, 0.0]), lambda x: np.array([x[0], 1.0]), ~disc | disc, disc
    )
    arc = simulate(system, [0.0, y0], (0.0, 10.0), 1, method=method)
    np.testing.assert_allclose(arc.jump_times, [5.0 - 0.085], rtol=0, atol=1e-9)


@pytest.mark.parametrize("resolution", [0.0, -1.0, math.inf, math.nan, "0.1"])
def test_resolution_must_be_a_positive_finite_time(resolution):
    with pytest.raises((ValueError, TypeError), match="`resolution`"):
        simulate(timer(0.25), [0.0], (0.0, 1.0), 10, resolution=resolution)


@settings(max_examples=30, deadline=None)
@given(
    a=st.floats(1.0, 3.0),
    b_fraction=st.floats(0.1, 0.9),
    omega=st.floats(0.5, 10.0),
    phase=st.floats(0.0, 2.0 * math.pi),
    priority=st.sampled_from(["jump", "flow"]),
    method=st.sampled_from(METHODS),
)
def test_property_moving_thresholds_resolved_by_the_resolution_are_never_skipped(
    a, b_fraction, omega, phase, priority, method
):
    """Random thresholds ``a + b sin(omega t + phase)`` (``b < a``, so each flow starts
    in C): every entry into D that stays longer than the default resolution (a
    thousandth of the 10 s span) and crosses transversally is found, at its time."""
    b = b_fraction * a

    def threshold(t):
        return a + b * np.sin(omega * t + phase)

    exact, stays, slopes = _reference_jumps(threshold, 10.0)
    assume(np.all(stays > 0.02) and np.all(slopes > 0.05))
    assume(exact.size == 0 or 10.0 - exact[-1] > 1e-3)
    arc = simulate(_chaser(threshold), [0.0], (0.0, 10.0), 200, priority=priority, method=method)
    np.testing.assert_allclose(arc.jump_times, exact, rtol=0, atol=1e-7)
