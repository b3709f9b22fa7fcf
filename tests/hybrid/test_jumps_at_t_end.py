"""Rule R7 at ``t_end``: a jump due within the event tolerance of ``t_end`` is taken,
under every method and both priorities.

Regression: a timer of period 0.25 run to ``t_end`` 0.5 / 0.75 / 1.0 jumped 1 / 2 / 4
times under RK45 (R7 says 2 / 3 / 4: jumps at ``t_end`` are part of the arc), and a
timer of period 1 from ``x0 = 1.5`` (jumps at 0, 1, 2, 3) to ``t_end = 3`` found 3 or
4 jumps depending on the method: whether the timer reached its period at ``t_end``
or a rounding error short of it decided.
"""

from __future__ import annotations

import numpy as np
import pytest

from hybrid import HybridSystem, Inequalities, Nowhere, TerminationCause, simulate
from tests.hybrid.examples import timer

METHODS = ("RK45", "RK23", "DOP853", "Radau", "BDF", "LSODA")
PRIORITIES = ("jump", "flow")


@pytest.mark.parametrize("priority", PRIORITIES)
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("t_end", [0.5, 0.75, 1.0])
def test_a_timer_jumps_at_t_end_n_periods_in(t_end, method, priority):
    arc = simulate(timer(0.25), [0.0], (0.0, t_end), 20, method=method, priority=priority)
    expected = 0.25 * np.arange(1, round(t_end / 0.25) + 1)
    np.testing.assert_allclose(arc.jump_times, expected, rtol=0, atol=1e-12)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    assert arc.t_final == t_end and arc.x_final[0] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("t0", [0.0, 1e6])
@pytest.mark.parametrize("priority", PRIORITIES)
@pytest.mark.parametrize("method", METHODS)
def test_a_timer_started_in_d_jumps_at_0_1_2_and_3(method, priority, t0):
    arc = simulate(timer(1.0), [1.5], (t0, t0 + 3.0), 20, method=method, priority=priority)
    np.testing.assert_allclose(arc.jump_times - t0, [0.0, 1.0, 2.0, 3.0], rtol=0, atol=1e-9)


@pytest.mark.parametrize("method", METHODS)
def test_a_jump_due_just_after_the_event_tolerance_is_not_taken(method):
    """The timer reaches its period 1e-9 after t_end: beyond the event tolerance."""
    arc = simulate(timer(0.25), [0.0], (0.0, 0.5 - 1e-9), 20, method=method)
    np.testing.assert_allclose(arc.jump_times, [0.25], rtol=0, atol=1e-12)


def test_leaving_c_just_after_t_end_with_no_jump_ends_at_t_end_not_outside():
    """x' = 1 on C = {x <= 1 + 1e-13}, D empty, to t_end = 1: C is left within the event
    tolerance after t_end, with no jump due there; the arc on [0, 1] is all flow."""
    system = HybridSystem(
        lambda x: np.ones(1), lambda x: x, Inequalities(lambda x: 1.0 + 1e-13 - x[0]), Nowhere()
    )
    for method in METHODS:
        arc = simulate(system, [0.0], (0.0, 1.0), 10, method=method)
        assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN, method
        assert arc.t_final == 1.0 and arc.n_jumps == 0
