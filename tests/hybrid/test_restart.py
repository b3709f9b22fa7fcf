"""The restart protocol of `hybrid._simulate`, one rule at a time (R1 to R7)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hybrid import (
    Everywhere,
    HybridSystem,
    Inequalities,
    TerminationCause,
    ZenoGuard,
    simulate,
)
from tests.hybrid.examples import (
    bouncing_ball,
    escaping_flow,
    overlap_system,
    timer,
)


# -- R1: classification of a point that starts a flow ------------------------------
def _lands_outside(offset: float) -> HybridSystem:
    """x' = 1 on C = {x >= 0} until x = 1, where the jump lands at -offset."""
    return HybridSystem(
        flow_map=lambda x: np.ones(1),
        jump_map=lambda x: np.array([-offset]),
        flow_set=Inequalities(lambda x: x[0]),
        jump_set=Inequalities(lambda x: x[0] - 1.0),
    )


def test_r1_a_jump_value_a_rounding_error_outside_c_still_flows():
    arc = simulate(_lands_outside(1e-13), [0.0], (0.0, 3.5), 10)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    np.testing.assert_allclose(arc.jump_times, [1.0, 2.0, 3.0], atol=1e-10)


def test_r1_beyond_boundary_tol_the_solution_ends():
    arc = simulate(_lands_outside(1e-13), [0.0], (0.0, 3.5), 10, boundary_tol=0.0)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert arc.n_jumps == 1
    arc = simulate(_lands_outside(1e-6), [0.0], (0.0, 3.5), 10)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D


# -- R2: decision by priority ------------------------------------------------------
def test_jump_priority_jumps_in_c_and_d_and_flow_priority_flows():
    system = overlap_system()
    jumped = simulate(system, [0.5], (0.0, 2.0), 100, priority="jump")
    assert jumped.j[1] == 1 and jumped.t[1] == 0.0
    np.testing.assert_allclose(jumped.x[1], [-0.5])
    flowed = simulate(system, [0.5], (0.0, 2.0), 100, priority="flow")
    assert flowed.n_jumps == 0
    np.testing.assert_allclose(flowed.x_final, [2.5], rtol=1e-9)


def test_flow_priority_jumps_when_it_cannot_flow():
    system = HybridSystem(
        flow_map=lambda x: np.ones(1),
        jump_map=lambda x: np.zeros(1),
        flow_set=Inequalities(lambda x: 1.0 - x[0]),
        jump_set=Inequalities(lambda x: x[0] - 0.5),
    )
    arc = simulate(system, [0.0], (0.0, 2.5), 10, priority="flow")
    np.testing.assert_allclose(arc.jump_times, [1.0, 2.0], atol=1e-10)


# -- R3: jumps, and immediate second jumps -----------------------------------------
def test_immediate_second_jump_is_not_missed():
    system = HybridSystem(
        flow_map=lambda x: np.ones(1),
        jump_map=lambda x: x - 0.4,
        flow_set=Everywhere(),
        jump_set=Inequalities(lambda x: x[0]),
    )
    arc = simulate(system, [1.0], (0.0, 0.1), 10)
    np.testing.assert_allclose(arc.jump_times, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(arc.x[3], [-0.2], atol=1e-15)
    np.testing.assert_allclose(arc.x_final, [-0.1], atol=1e-12)


# -- R4: flows watch only stops whose start is off the stop side -------------------
def test_flow_starting_on_the_boundary_moving_out_ends_at_once():
    arc = simulate(escaping_flow(), [1.0], (0.0, 5.0), 10)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert arc.t_final == pytest.approx(0.0, abs=1e-11)


def test_r4_no_retrigger_after_a_bounce_from_exactly_zero_height():
    # h+ = 0 with v+ > 0 lies on the boundary of D's first inequality: no extra jump
    arc = simulate(bouncing_ball(0.8), [0.0, 3.0], (0.0, 3.0), 100)
    flights = 2 * 3.0 * 0.8 ** np.arange(arc.n_jumps) / 9.81  # every bounce, none extra
    np.testing.assert_allclose(arc.jump_times, np.cumsum(flights), atol=1e-10)


def test_r4_timer_restarts_do_not_retrigger():
    arc = simulate(timer(0.1), [0.0], (0.0, 1.05), 1000)
    assert arc.n_jumps == 10
    np.testing.assert_allclose(np.diff(arc.jump_times), 0.1, atol=1e-11)


# -- R5: located stops are on the stop side ----------------------------------------
def test_bouncing_ball_pre_jump_states_are_on_the_stop_side():
    system = bouncing_ball(0.8)
    arc = simulate(system, [1.0, 0.0], (0.0, 100.0), 30)
    for i in arc.jump_indices:
        assert system.jump_set.margin(arc.x[i]) >= 0.0


def test_r5_an_exit_from_c_is_returned_outside_c():
    arc = simulate(escaping_flow(), [0.25], (0.0, 5.0), 10)
    assert escaping_flow().flow_set.margin(arc.x_final) < 0.0
    assert arc.t_final == pytest.approx(0.75, abs=1e-11)


# -- R6: Zeno ----------------------------------------------------------------------
def test_zeno_ball_is_stopped_at_the_analytic_zeno_time():
    e = 0.5
    arc = simulate(bouncing_ball(e), [1.0, 0.0], (0.0, 10.0), 100_000)
    assert arc.termination_cause is TerminationCause.ZENO_SUSPECTED
    t_zeno = math.sqrt(2.0 / 9.81) * (1 + e) / (1 - e)
    assert arc.t_final == pytest.approx(t_zeno, abs=1e-9)


def test_zeno_guard_is_configurable():
    arc = simulate(
        bouncing_ball(0.5), [1.0, 0.0], (0.0, 10.0), 100_000, zeno=ZenoGuard(max_jumps=10)
    )
    assert arc.termination_cause is TerminationCause.ZENO_SUSPECTED
    default = simulate(bouncing_ball(0.5), [1.0, 0.0], (0.0, 10.0), 100_000)
    assert arc.n_jumps < default.n_jumps


# -- R7: horizons ------------------------------------------------------------------
def test_j_span_with_start_counter():
    arc = simulate(timer(0.1), [0.0], (0.0, 10.0), (5, 8))
    assert arc.j[0] == 5 and arc.j_final == 8
    assert arc.termination_cause is TerminationCause.J_REACHED_END_OF_JSPAN


def test_r7_the_last_flow_interval_continues_until_t_end():
    arc = simulate(timer(0.1), [0.0], (0.0, 0.15), 1)
    assert arc.n_jumps == 1 and arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    assert arc.t_final == pytest.approx(0.15)


def test_r7_a_jump_due_at_j_end_ends_the_solution():
    arc = simulate(timer(0.1), [0.0], (0.0, 10.0), 3)
    assert arc.n_jumps == 3 and arc.termination_cause is TerminationCause.J_REACHED_END_OF_JSPAN
    assert arc.t_final == pytest.approx(0.4, abs=1e-10)


def test_r7_jumps_at_t_end_are_taken():
    system = HybridSystem(
        lambda x: np.zeros(1),
        lambda x: x + 1.0,
        Everywhere(),
        Inequalities(lambda x, t: t - 1.0 - x[0]),
    )
    arc = simulate(system, [0.0], (0.0, 1.0), 10)
    assert arc.n_jumps == 1 and arc.t_final == pytest.approx(1.0)


@pytest.mark.parametrize("period", [1e-3, 1e-4])
def test_r6_a_fast_sampler_at_a_unix_time_is_not_zeno(period):
    """Regression: the Zeno rule counted a flow shorter than 1e-12 |t| as instant, which
    at t = 1.7e9 is 1.7 ms: a 1 kHz timer ended ZENO_SUSPECTED after 100 samples."""
    t0 = 1.7e9
    arc = simulate(timer(period), [0.0], (t0, t0 + 250.5 * period), 1000)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    assert arc.n_jumps == 250


@settings(max_examples=40, deadline=None)
@given(
    t0=st.sampled_from([0.0, -4.0e4, 3.0e6, 1.7e9, -6.0e9]),
    flows=st.integers(20, 1000),  # flow length in float spacings of t0
    restitution=st.floats(0.2, 0.8),
)
def test_r6_flows_of_many_float_spacings_are_never_zeno_and_a_zeno_ball_is_at_any_t0(
    t0, flows, restitution
):
    """A timer whose period is ``flows`` float spacings of t0 (but at least 1 µs) runs
    120 periods (more than max_jumps) without ZENO_SUSPECTED; a ball still ends with it,
    at its Zeno time to the float resolution of t."""
    period = max(1e-6, flows * 10.0 * 4.0 * np.spacing(abs(t0)))
    arc = simulate(timer(period), [0.0], (t0, t0 + 120.5 * period), 1000)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    assert arc.n_jumps == 120
    ball = simulate(bouncing_ball(restitution), [1.0, 0.0], (t0, t0 + 60.0), 100_000)
    assert ball.termination_cause is TerminationCause.ZENO_SUSPECTED
    e = restitution
    t_zeno = math.sqrt(2.0 / 9.81) * (1 + e) / (1 - e)
    assert ball.t_final - t0 == pytest.approx(t_zeno, abs=1e-8 + 1e3 * np.spacing(abs(t0)))
