"""The event-driven solver against analytic solutions and HyEQ semantics."""

import numpy as np
import pytest

from hybrid import (
    Everywhere,
    HybridSystem,
    Indicator,
    Inequalities,
    Nowhere,
    TerminationCause,
    simulate,
)
from tests.hybrid.examples import (
    ball_jump_times,
    bouncing_ball,
    escaping_flow,
    sampled_integrator,
    timer,
)
from tests.hybrid.oracles import check_hybrid_time_domain, check_solution


@pytest.mark.parametrize("priority", ["jump", "flow"])
def test_bouncing_ball_first_30_jump_times_match_analytic(priority):
    arc = simulate(bouncing_ball(0.8), [1.0, 0.0], (0.0, 100.0), 30, priority=priority)
    assert arc.termination_cause is TerminationCause.J_REACHED_END_OF_JSPAN
    assert arc.n_jumps == 30
    np.testing.assert_allclose(arc.jump_times, ball_jump_times(30), rtol=0, atol=1e-8)
    check_hybrid_time_domain(arc, bouncing_ball(0.8), priority=priority)
    check_solution(arc, bouncing_ball(0.8))


def test_timer_jumps_every_period_with_no_retrigger():
    period = 0.1
    arc = simulate(timer(period), [0.0], (0.0, 1.05), 1000)
    np.testing.assert_allclose(arc.jump_times, period * np.arange(1, 11), atol=1e-11)
    np.testing.assert_allclose(arc.flow_lengths[:-1], period, atol=1e-11)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN


def test_sampled_integrator_matches_the_exact_recursion():
    period, gain = 0.1, 2.0
    arc = simulate(sampled_integrator(period, gain), [1.0, -gain, 0.0], (0.0, 1.0 - 1e-6), 100)
    z_at_samples = arc.x[arc.jump_indices + 1, 0]
    expected = (1 - gain * period) ** np.arange(1, len(z_at_samples) + 1)
    np.testing.assert_allclose(z_at_samples, expected, rtol=1e-9)


def test_leaving_c_with_d_empty_ends_the_solution_at_the_exit():
    arc = simulate(escaping_flow(), [0.25], (0.0, 5.0), 10)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert arc.t_final == pytest.approx(0.75, abs=1e-11)
    assert arc.x_final[0] > 1.0


def test_initial_state_outside_c_and_d_ends_immediately():
    arc = simulate(escaping_flow(), [2.0], (0.0, 5.0), 10)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert len(arc) == 1


def test_indicator_sets_are_located_by_bisection():
    period = 0.1
    system = HybridSystem(
        flow_map=lambda x: np.ones(1),
        jump_map=lambda x: np.zeros(1),
        flow_set=Indicator(lambda x: x[0] <= period),
        jump_set=lambda x: x[0] >= period,
    )
    arc = simulate(system, [0.0], (0.0, 0.55), 100, event_tol=1e-12)
    np.testing.assert_allclose(arc.jump_times, period * np.arange(1, 6), atol=1e-11)


def test_time_varying_sets_take_t():
    system = HybridSystem(
        flow_map=lambda x: np.zeros(1),
        jump_map=lambda x: x + 1.0,
        flow_set=Everywhere(),
        jump_set=Inequalities(lambda x, t: t - 0.3 - x[0]),
    )
    arc = simulate(system, [0.0], (0.0, 2.0), 10)
    np.testing.assert_allclose(arc.jump_times, [0.3, 1.3], atol=1e-11)


def test_j_dependent_maps_take_j():
    system = HybridSystem(
        flow_map=lambda x, t, j: np.array([float(j + 1)]),
        jump_map=lambda x, t, j: np.zeros(1),
        flow_set=Inequalities(lambda x: 1.0 - x[0]),
        jump_set=Inequalities(lambda x: x[0] - 1.0),
    )
    arc = simulate(system, [0.0], (0.0, 1.9), 10)
    np.testing.assert_allclose(arc.jump_times, [1.0, 1.5, 1.5 + 1 / 3], atol=1e-10)


@pytest.mark.parametrize(
    ("value", "cause"),
    [(np.nan, TerminationCause.STATE_IS_NAN), (np.inf, TerminationCause.STATE_IS_INFINITE)],
)
def test_a_non_finite_state_from_a_jump_is_reported(value, cause):
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: np.array([value]),
        Everywhere(),
        Inequalities(lambda x: x[0] - 1.0),
    )
    arc = simulate(system, [0.0], (0.0, 5.0), 10)
    assert arc.termination_cause is cause
    assert arc.t_final == pytest.approx(1.0, abs=1e-10)


def test_nan_in_a_closed_form_flow_is_reported():
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: x,
        Everywhere(),
        Nowhere(),
        flow_solution=lambda x, t, j, dt: x + dt if x[0] + dt < 1 else x * np.nan,
    )
    arc = simulate(system, [0.0], (0.0, 5.0), 10, max_step=0.3)
    assert arc.termination_cause is TerminationCause.STATE_IS_NAN
    assert arc.t_final == pytest.approx(1.2)


def test_nan_rate_that_stops_the_ode_solver_is_reported_as_nan():
    system = HybridSystem(lambda x: np.array([np.nan]), lambda x: x, Everywhere(), Nowhere())
    arc = simulate(system, [0.0], (0.0, 5.0), 10)
    assert arc.termination_cause is TerminationCause.STATE_IS_NAN
    assert "flow map returned [nan]" in arc.message


def test_solver_failure_is_reported_with_its_message():
    blow_up = HybridSystem(lambda x: x**2, lambda x: x, Everywhere(), Nowhere())
    with np.errstate(over="ignore", invalid="ignore"):
        arc = simulate(blow_up, [1.0], (0.0, 2.0), 10)
    assert arc.termination_cause in (
        TerminationCause.SOLVER_FAILED,
        TerminationCause.STATE_IS_INFINITE,
    )
    assert arc.t_final == pytest.approx(1.0, abs=1e-3)
    if arc.termination_cause is TerminationCause.SOLVER_FAILED:
        assert "step size" in arc.message


def test_t_span_of_zero_length_returns_the_initial_point():
    arc = simulate(timer(0.1), [0.05], (1.0, 1.0), 10)
    assert len(arc) == 1 and arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN


def test_closed_form_flow_solution_is_used():
    calls = []

    def phi(x, t, j, dt):
        calls.append(dt)
        return x + dt

    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Inequalities(lambda x: 0.1 - x[0]),
        Inequalities(lambda x: x[0] - 0.1),
        flow_solution=phi,
    )
    arc = simulate(system, [0.0], (0.0, 0.35), 10)
    np.testing.assert_allclose(arc.jump_times, [0.1, 0.2, 0.3], atol=1e-12)
    assert calls


def test_other_scipy_methods_work():
    for method in ("RK23", "DOP853", "Radau", "BDF", "LSODA"):
        arc = simulate(
            bouncing_ball(0.8), [1.0, 0.0], (0.0, 3.0), 5, method=method, rtol=1e-10, atol=1e-12
        )
        np.testing.assert_allclose(arc.jump_times, ball_jump_times(5), atol=1e-7)


def test_user_exceptions_propagate_unchanged():
    class Boom(Exception):
        pass

    def f(x):
        raise Boom("from the flow map")

    with pytest.raises(Boom, match="from the flow map"):
        simulate(HybridSystem(f, lambda x: x, Everywhere(), Nowhere()), [0.0], (0, 1), 1)


def test_the_jump_map_is_called_once_per_jump_and_never_to_check_it():
    """A jump map may draw random numbers (a controller's measurement noise): calling it
    ahead of the solution to check its shape would use up the first draws."""
    calls = []

    def reset(x):
        calls.append(float(x[0]))
        return np.zeros(1)

    system = HybridSystem(
        lambda x: np.ones(1),
        reset,
        Inequalities(lambda x: 0.1 - x[0]),
        Inequalities(lambda x: x[0] - 0.1),
    )
    arc = simulate(system, [0.1], (0.0, 0.35), 10)  # starts in D: jumps at once
    assert arc.n_jumps == len(calls) == 4
