"""The solver at set boundaries: bounded jump sets, shared exit boundaries, Zeno with
boolean sets, large absolute times, honest causes and misread sets.

Each case is a regression test of a seen failure, with the analytic answer, under
both priorities and with ``max_step`` unbounded and small; the property tests draw
random bounded interval jump sets and constant or linear flows.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from hybrid import (
    Everywhere,
    HybridSystem,
    Indicator,
    Inequalities,
    Nowhere,
    TerminationCause,
    simulate,
)
from tests.hybrid.examples import GRAVITY, ball_jump_times, bouncing_ball

MAX_STEPS = (math.inf, 0.01)


def aperiodic_timer(t1: float, t2: float, plant: bool) -> HybridSystem:
    """HyEQ's aperiodic-sampling timer: tau' = 1 on C = [0, t2], jump to 0 on D = [t1, t2];
    with ``plant``, x' = -x beside it (unchanged by jumps)."""
    if plant:
        f = lambda x: np.array([1.0, -x[1]])  # noqa: E731
        g = lambda x: np.array([0.0, x[1]])  # noqa: E731
    else:
        f = lambda x: np.ones(1)  # noqa: E731
        g = lambda x: np.zeros(1)  # noqa: E731
    return HybridSystem(
        f,
        g,
        Inequalities(lambda x: np.array([x[0], t2 - x[0]])),
        Inequalities(lambda x: np.array([x[0] - t1, t2 - x[0]])),
    )


@pytest.mark.parametrize("plant", [False, True])
@pytest.mark.parametrize("max_step", MAX_STEPS)
@pytest.mark.parametrize(("priority", "period"), [("jump", 0.2), ("flow", 0.3)])
def test_aperiodic_timer_jumps_where_each_priority_says(plant, max_step, priority, period):
    x0 = [0.0, 1.0] if plant else [0.0]
    arc = simulate(
        aperiodic_timer(0.2, 0.3, plant), x0, (0.0, 1.05), 100, priority=priority,
        max_step=max_step,
    )  # fmt: skip
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    expected = period * np.arange(1, int(1.05 / period) + 1)
    np.testing.assert_allclose(arc.jump_times, expected, rtol=0, atol=1e-9)
    if plant:  # the plant flows on undisturbed: x(t) = exp(-t)
        np.testing.assert_allclose(arc.x[:, 1], np.exp(-arc.t), rtol=1e-5)


@pytest.mark.parametrize("max_step", MAX_STEPS)
def test_flow_priority_jumps_at_the_last_point_of_c_when_it_is_in_d(max_step):
    """x' = 1, C = [0, 2], D = [1, 2], g = 0: the exit boundary x = 2 is in D."""
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Inequalities(lambda x: np.array([x[0], 2.0 - x[0]])),
        Inequalities(lambda x: np.array([x[0] - 1.0, 2.0 - x[0]])),
    )
    arc = simulate(system, [0.0], (0.0, 5.0), 10, priority="flow", max_step=max_step)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    np.testing.assert_allclose(arc.jump_times, [2.0, 4.0], atol=1e-9)
    pre = arc.x[arc.jump_indices, 0]
    assert np.all(pre <= 2.0) and np.allclose(pre, 2.0, atol=1e-9)  # in C, on its boundary


@pytest.mark.parametrize("priority", ["jump", "flow"])
def test_a_flow_leaving_c_into_d_jumps_from_the_first_point_outside(priority):
    """C = [0, 2] and D = [2 + 1e-13, 3]: the last point of C is not in D, the first
    point past it is (within the event tolerance)."""
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Inequalities(lambda x: 2.0 - x[0]),
        Inequalities(lambda x: np.array([x[0] - 2.0, 3.0 - x[0]])),
    )
    arc = simulate(system, [0.0], (0.0, 3.0), 10, priority=priority)
    np.testing.assert_allclose(arc.jump_times, [2.0], atol=1e-9)


@pytest.mark.parametrize("max_step", MAX_STEPS)
def test_a_bounded_jump_set_is_not_stepped_over(max_step):
    """x' = 1 from 0; D = [1, 1.001] sends x back to 0: a jump every 1 s, although an
    unbounded step has both ends outside D."""
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Everywhere(),
        Inequalities(lambda x: np.array([x[0] - 1.0, 1.001 - x[0]])),
    )
    arc = simulate(system, [0.0], (0.0, 10.5), 100, max_step=max_step)
    np.testing.assert_allclose(arc.jump_times, np.arange(1.0, 11.0), atol=1e-9)


def _line_through_disc(radius: float) -> HybridSystem:
    """(x, y)' = (1, 0) from the origin; D is the disc of ``radius`` about (5, 0.1), one
    quadratic component that is negative at both ends of a step across it."""
    return HybridSystem(
        lambda x: np.array([1.0, 0.0]),
        lambda x: np.array([x[0] + 2 * radius, x[1]]),
        Everywhere(),
        Inequalities(lambda x: radius**2 - (x[0] - 5.0) ** 2 - (x[1] - 0.1) ** 2),
    )


@pytest.mark.parametrize(
    ("radius", "options"),
    [(1.5, {}), (0.3, {"max_step": 0.25}), (0.3, {"checks": 20})],
)
def test_a_disc_crossed_inside_one_step_is_found(radius, options):
    """Found by the check points when the chord is longer than their spacing (the first
    case: default options), else with ``max_step`` or ``checks`` to match (the remedy
    the guarantee in hybrid._locate names)."""
    arc = simulate(_line_through_disc(radius), [0.0, 0.0], (0.0, 10.0), 5, **options)
    entry = 5.0 - math.sqrt(radius**2 - 0.1**2)
    np.testing.assert_allclose(arc.jump_times, [entry], atol=1e-9)


def test_zeno_with_a_boolean_jump_set_is_found_at_the_zeno_time():
    e = 0.5
    ball = HybridSystem(
        lambda x: np.array([x[1], -GRAVITY]),
        lambda x: np.array([x[0], -e * x[1]]),
        Inequalities(lambda x: x[0]),
        Indicator(lambda x: bool(x[0] <= 0.0 and x[1] <= 0.0)),
    )
    arc = simulate(ball, [1.0, 0.0], (0.0, 10.0), 10_000)
    assert arc.termination_cause is TerminationCause.ZENO_SUSPECTED
    assert arc.n_jumps < 1_000
    t_zeno = math.sqrt(2.0 / GRAVITY) * (1 + e) / (1 - e)
    assert arc.t_final == pytest.approx(t_zeno, abs=1e-8)


@pytest.mark.parametrize("t0", [1.7e9, -3.0e7, 1.0e6])
def test_large_absolute_times_give_the_same_bounces(t0):
    arc = simulate(bouncing_ball(0.8), [1.0, 0.0], (t0, t0 + 10.0), 30)
    assert arc.termination_cause is TerminationCause.J_REACHED_END_OF_JSPAN
    spacing = np.spacing(abs(t0))
    np.testing.assert_allclose(
        arc.jump_times - t0, ball_jump_times(30), rtol=0, atol=1e-8 + 4 * spacing
    )
    assert np.all(np.abs(arc.x[arc.jump_indices, 0]) < 1e-9)


@pytest.mark.parametrize("event_tol", [math.inf, math.nan, 10.0])
def test_event_tol_must_be_finite_and_shorter_than_the_span(event_tol):
    with pytest.raises(ValueError, match="`event_tol` must be"):
        simulate(bouncing_ball(), [1.0, 0.0], (0.0, 5.0), 3, event_tol=event_tol)


@pytest.mark.parametrize(
    ("value", "cause", "text"),
    [
        (math.nan, TerminationCause.STATE_IS_NAN, "returned [nan] at t=0.5"),
        (math.inf, TerminationCause.STATE_IS_INFINITE, "returned [inf] at t=0.5"),
    ],
)
def test_a_non_finite_rate_mid_run_is_its_own_cause(value, cause, text):
    system = HybridSystem(
        lambda x, t: np.array([value if t >= 0.5 else 1.0]), lambda x: x, Everywhere(), Nowhere()
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # and no warning per rejected step
        arc = simulate(system, [0.0], (0.0, 2.0), 10)
    assert arc.termination_cause is cause
    assert text in arc.message
    assert arc.t_final < 0.5 and np.all(np.isfinite(arc.x))


def test_finite_escape_is_reported_as_an_infinite_state():
    """x' = x^2 from 1 escapes at t = 1."""
    system = HybridSystem(lambda x: x**2, lambda x: x, Everywhere(), Nowhere())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        arc = simulate(system, [1.0], (0.0, 2.0), 10)
    assert arc.termination_cause is TerminationCause.STATE_IS_INFINITE
    assert "finite escape" in arc.message
    assert arc.t_final == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize(
    ("flow_set", "match"),
    [
        (lambda x: x[0], r"`flow_set`: Indicator\(.*returned .*float.*must return a bool"),
        (Indicator(lambda x: None), r"`flow_set`: Indicator\(.*returned None"),
        (Inequalities(lambda x: x[0] > 0), r"`flow_set`: Inequalities\(.*returned .*bool"),
        (Inequalities(lambda x: math.nan), r"`flow_set`: Inequalities\(.*returned nan"),
        (Inequalities(lambda x: np.array([x[0], math.nan])), r"`flow_set`: .*must not be NaN"),
        (Inequalities(lambda x: "up"), r"`flow_set`: Inequalities\(.*returned 'up'"),
    ],
)
def test_sets_that_do_not_return_membership_values_are_errors(flow_set, match):
    system = HybridSystem(lambda x: np.array([x[1], -GRAVITY]), lambda x: x, flow_set, Nowhere())
    with pytest.raises(TypeError, match=match):
        simulate(system, [1.0, 0.0], (0.0, 3.0), 10)


def test_a_set_that_goes_bad_mid_run_is_named():
    jump_set = Inequalities(lambda x: np.array([-x[0], math.nan if x[0] < 0.5 else -x[1]]))
    system = HybridSystem(lambda x: np.array([-1.0, 0.0]), lambda x: x, Everywhere(), jump_set)
    with pytest.raises(TypeError, match=r"`jump_set`: .*must not be NaN"):
        simulate(system, [1.0, 1.0], (0.0, 3.0), 10)


# -- properties: no entry into a bounded D is missed ------------------------------------
@settings(max_examples=60, deadline=None)
@given(
    start=st.floats(0.05, 5.0),
    width=st.floats(1e-6, 2.0),
    rate=st.floats(0.1, 50.0),
    max_step=st.sampled_from(MAX_STEPS),
    priority=st.sampled_from(["jump", "flow"]),
)
def test_every_entry_into_a_bounded_interval_is_found(start, width, rate, max_step, priority):
    """x' = rate from 0, D = [start, start + width] resets x to 0, C = [0, start + width]:
    jump priority jumps on entry (every start / rate), flow priority at the exit."""
    end = start + width
    system = HybridSystem(
        lambda x: np.array([rate]),
        lambda x: np.zeros(1),
        Inequalities(lambda x: np.array([x[0], end - x[0]])),
        Inequalities(lambda x: np.array([x[0] - start, end - x[0]])),
    )
    period = (start if priority == "jump" else end) / rate
    n = 6
    arc = simulate(
        system, [0.0], (0.0, (n + 0.5) * period), 100, priority=priority, max_step=max_step
    )
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    np.testing.assert_allclose(arc.jump_times, period * np.arange(1, n + 1), rtol=1e-9, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(
    lo=st.floats(0.5, 3.0),
    width=st.floats(1e-3, 1.0),
    decay=st.floats(0.0, 1.0),
    max_step=st.sampled_from(MAX_STEPS),
)
def test_a_linear_flow_through_a_box_enters_it(lo, width, decay, max_step):
    """(x, y)' = (1, -decay y) from (0, 1); D is the box [lo, lo + width] x [-2, 2], passed
    through in one long step: the jump (to x = lo + width + 1) is at t = lo."""
    hi = lo + width
    system = HybridSystem(
        lambda x: np.array([1.0, -decay * x[1]]),
        lambda x: np.array([hi + 1.0, x[1]]),
        Everywhere(),
        Inequalities(lambda x: np.array([x[0] - lo, hi - x[0], 2.0 - x[1], x[1] + 2.0])),
    )
    arc = simulate(system, [0.0, 1.0], (0.0, hi + 3.0), 5, max_step=max_step)
    np.testing.assert_allclose(arc.jump_times, [lo], atol=1e-8)


@pytest.mark.parametrize("max_step", MAX_STEPS)
def test_a_point_jump_set_written_as_two_inequalities_is_crossed_into(max_step):
    """Regression: D = {x = 0.5} as ``x - 0.5 >= 0, 0.5 - x >= 0`` inside C = R, crossed
    at x' = 1: under jump priority the solution jumps at t = 0.5 (it flowed through)."""
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: x + 10.0,
        Everywhere(),
        Inequalities(lambda x: np.array([x[0] - 0.5, 0.5 - x[0]])),
    )
    arc = simulate(system, [0.0], (0.0, 1.0), 5, max_step=max_step)
    np.testing.assert_allclose(arc.jump_times, [0.5], atol=1e-9)
    np.testing.assert_allclose(arc.x_final, [11.0], atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(
    x0=st.floats(-3.0, 3.0),
    angle=st.floats(0.2, math.pi - 0.2),
    speed=st.floats(0.1, 20.0),
    half=st.floats(0.05, 2.0),
    max_step=st.sampled_from(MAX_STEPS),
)
def test_a_segment_of_a_line_as_jump_set_is_found_where_the_flow_crosses_it(
    x0, angle, speed, half, max_step
):
    """A straight flow from (x0, -1) at ``angle`` crosses y = 0 at t* = 1 / (speed sin);
    D = {y = 0, |x| <= half} (equality as two inequalities, measure zero in the plane):
    one jump at t* exactly when the crossing's x is inside the segment, else none."""
    vx, vy = speed * math.cos(angle), speed * math.sin(angle)
    t_cross = 1.0 / vy
    x_cross = x0 + vx * t_cross
    assume(abs(abs(x_cross) - half) > 1e-6)  # not at the segment's end points
    system = HybridSystem(
        lambda x: np.array([vx, vy]),
        lambda x: np.array([x[0], 5.0]),
        Everywhere(),
        Inequalities(lambda x: np.array([x[1], -x[1], half - x[0], half + x[0]])),
    )
    arc = simulate(system, [x0, -1.0], (0.0, 2.0 * t_cross), 5, max_step=max_step)
    expected = [t_cross] if abs(x_cross) < half else []
    np.testing.assert_allclose(arc.jump_times, expected, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("max_step", MAX_STEPS)
def test_an_automaton_guard_on_a_bounded_interval_is_not_stepped_over(max_step):
    """Mode "go" (x' = 1) switches to "hit" on the guard x in [1, 1.001] and back to
    "go" at once (x reset to 0): a switch every second, as HyEQ's bounded guards."""
    from hybrid import Edge, HybridAutomaton, Mode

    automaton = HybridAutomaton(
        [Mode("go", lambda x: np.ones(1)), Mode("hit", lambda x: np.zeros(1))],
        [
            Edge("go", "hit", Inequalities(lambda x: np.array([x[0] - 1.0, 1.001 - x[0]]))),
            Edge("hit", "go", Everywhere(), lambda x: np.zeros(1)),
        ],
    )
    arc = simulate(automaton, automaton.initial_state("go", [0.0]), (0.0, 5.5), 100,
                   max_step=max_step)  # fmt: skip
    np.testing.assert_allclose(arc.jump_times[::2], np.arange(1.0, 6.0), atol=1e-9)


@pytest.mark.parametrize("max_step", MAX_STEPS)
def test_a_bounded_jump_set_of_a_subsystem_is_not_stepped_over(max_step):
    """The same interval D = [1, 1.001], as a subsystem of a composite (HyEQ's
    CompositeHybridSystem): the composite's sets expose the subsystems' components."""
    from hybrid import HybridSubsystem, interconnect

    counter = HybridSubsystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Everywhere(),
        Inequalities(lambda x: np.array([x[0] - 1.0, 1.001 - x[0]])),
        name="counter",
        states=1,
        initial=[0.0],
    )
    plant = HybridSubsystem(lambda x: -x, None, name="plant", states=1, initial=[1.0])
    loop = interconnect([counter, plant])
    arc = simulate(loop, loop.initial_state(), (0.0, 10.5), 100, max_step=max_step)
    np.testing.assert_allclose(arc.jump_times, np.arange(1.0, 11.0), atol=1e-9)
    np.testing.assert_allclose(arc.x_final[1], np.exp(-10.5), rtol=1e-5)


@pytest.mark.parametrize("priority", ["jump", "flow", "random"])
@pytest.mark.parametrize("max_step", MAX_STEPS)
def test_a_point_jump_set_at_the_exit_of_c_is_jumped_from_under_every_priority(max_step, priority):
    """Regression: C = [0, 1/8] left at x = 0 (x' = -1/2 from 1/8) where D = {x = 0}
    (two inequalities). Under flow priority neither end of the located exit bracket
    was exactly in D, so the solution ended outside C ∪ D at t = 1/4 instead of
    jumping; both ends are within boundary_tol of D."""
    system = HybridSystem(
        lambda x: np.array([x[1], 0.0]),
        lambda x: np.array([0.125, x[1]]),
        Inequalities(lambda x: np.array([x[0], 0.125 - x[0]])),
        Inequalities(lambda x: np.array([x[0], -x[0]])),
    )
    arc = simulate(system, [0.125, -0.5], (0.0, 0.6), 5, priority=priority, max_step=max_step)
    np.testing.assert_allclose(arc.jump_times, [0.25, 0.5], rtol=0, atol=1e-11)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN


@settings(max_examples=60, deadline=None)
@given(
    x0=st.floats(-3.0, 3.0),
    angle=st.floats(0.2, math.pi - 0.2),
    speed=st.floats(0.1, 20.0),
    half=st.floats(0.05, 2.0),
    max_step=st.sampled_from(MAX_STEPS),
    priority=st.sampled_from(["jump", "flow"]),
)
def test_a_segment_on_the_exit_boundary_of_c_is_jumped_from_where_the_flow_leaves(
    x0, angle, speed, half, max_step, priority
):
    """C = {y <= 0} left at t* = 1 / (speed sin) by a straight flow from (x0, -1);
    D = {y = 0, |x| <= half} on C's boundary: a jump at t* when the exit's x is inside
    the segment, else the solution ends outside C ∪ D at t*, under either priority."""
    vx, vy = speed * math.cos(angle), speed * math.sin(angle)
    t_cross = 1.0 / vy
    x_cross = x0 + vx * t_cross
    assume(abs(abs(x_cross) - half) > 1e-6)
    system = HybridSystem(
        lambda x: np.array([vx, vy]),
        lambda x: np.array([x[0], -1.0]),
        Inequalities(lambda x: -x[1]),
        Inequalities(lambda x: np.array([x[1], -x[1], half - x[0], half + x[0]])),
    )
    t_span = (0.0, 1.5 * t_cross)
    arc = simulate(system, [x0, -1.0], t_span, 5, priority=priority, max_step=max_step)
    inside = abs(x_cross) < half
    np.testing.assert_allclose(arc.jump_times, [t_cross] if inside else [], rtol=1e-9, atol=1e-9)
    if not inside:
        assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
        assert arc.t_final == pytest.approx(t_cross, rel=1e-9, abs=1e-9)
