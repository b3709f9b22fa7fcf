"""Held-out cases from the HyEQ Toolbox's world, each against an analytic or an
independently computed solution with a stated tolerance.

The systems are the toolbox's examples and the corner cases of its solution concept
(Goebel, Sanfelice and Teel): the bouncing ball thrown upwards and its Zeno limit,
jumps at ``t = 0``, jump maps that land in D again, the thermostat with hysteresis
(flat and as an automaton), a sample-and-hold loop with a dynamic controller against
python-control, time- and ``j``-dependent sets, a jump set touched tangentially, and
flows that leave C ∪ D or escape in finite time.
"""

import math

import control
import numpy as np
import pytest

from hybrid import (
    Edge,
    Everywhere,
    HybridAutomaton,
    HybridSystem,
    Inequalities,
    Mode,
    Nowhere,
    SampledDataSystem,
    TerminationCause,
    ZenoGuard,
    simulate,
    simulate_ensemble,
)
from tests.hybrid.examples import GRAVITY, ball_in_a_box, bouncing_ball

PRIORITIES = ["jump", "flow", "random"]
TIGHT = {"rtol": 1e-10, "atol": 1e-12}


# -- the bouncing ball -------------------------------------------------------------
def test_a_ball_thrown_upwards_bounces_at_the_analytic_times_and_stops_at_its_zeno_time():
    """h0 = 1 m, v0 = 2 m/s up, restitution 0.7: the first impact at
    t1 = (v0 + vi) / g with vi = sqrt(v0² + 2 g h0), then flights of 2 e^k vi / g, so
    the Zeno time is t1 + (2 vi / g) e / (1 - e); each bounce leaves at e^k vi."""
    h0, v0, e = 1.0, 2.0, 0.7
    vi = math.sqrt(v0**2 + 2.0 * GRAVITY * h0)
    flights = 2.0 * e ** np.arange(1, 15) * vi / GRAVITY
    impacts = (v0 + vi) / GRAVITY + np.concatenate(([0.0], np.cumsum(flights)))
    t_zeno = (v0 + vi) / GRAVITY + 2.0 * vi / GRAVITY * e / (1.0 - e)

    arc = simulate(bouncing_ball(e), [h0, v0], (0.0, 20.0), 100_000)

    np.testing.assert_allclose(arc.jump_times[:15], impacts, rtol=0, atol=1e-9)
    after = arc.x[arc.jump_indices[:15] + 1, 1]
    np.testing.assert_allclose(after, vi * e ** np.arange(1, 16), rtol=0, atol=1e-9)
    assert arc.termination_cause is TerminationCause.ZENO_SUSPECTED
    assert arc.t_final == pytest.approx(t_zeno, abs=1e-8)


@pytest.mark.parametrize("priority", PRIORITIES)
def test_a_ball_on_the_ground_falling_jumps_at_t0(priority):
    """x0 = (0, -1) is in C ∩ D; no flow from it stays in C, so every priority jumps at
    t = 0 to (0, 0.8), and the ball is next on the ground at 2 * 0.8 / g."""
    arc = simulate(bouncing_ball(0.8), [0.0, -1.0], (0.0, 0.2), 2, priority=priority)
    assert arc.jump_times[0] == 0.0
    np.testing.assert_array_equal(arc.x[arc.jump_indices[0] + 1], [0.0, 0.8])
    np.testing.assert_allclose(arc.jump_times[1:], [1.6 / GRAVITY], rtol=0, atol=1e-9)


@pytest.mark.parametrize("priority", ["jump", "flow"])
def test_a_ball_thrown_at_a_ceiling_hits_it_under_the_default_step_control(priority):
    """Regression: h0 = 0.375 m, v0 = 5 m/s up, ceiling at 1.5 m (C = [0, 1.5]), D
    the floor falling or the ceiling rising. The flow is a parabola, so RK45's error
    estimate is zero and a step ran 1.75 s: under flow priority none of its three
    check points fell in the 0.35 s above the ceiling and the ball flew through it.
    Check points are now at most a tenth of t_span apart (MATLAB's default MaxStep):
    the ceiling is hit at t = (v0 - sqrt(v0² - 2 g (1.5 - h0))) / g."""
    e, ceiling = 0.5, 1.5
    system = ball_in_a_box(ceiling, e)
    arc = simulate(system, [0.375, 5.0], (0.0, 2.0), 1, priority=priority, **TIGHT)
    hit = (5.0 - math.sqrt(25.0 - 2.0 * GRAVITY * (ceiling - 0.375))) / GRAVITY
    np.testing.assert_allclose(arc.jump_times, [hit], rtol=0, atol=1e-9)
    assert arc.x[arc.jump_indices[0], 0] == pytest.approx(ceiling, abs=1e-9)


# -- jumps that land in D ----------------------------------------------------------
def _countdown() -> HybridSystem:
    """x' = 1 on C = {x <= 0}, x+ = x - 1 on D = {x >= 0}."""
    return HybridSystem(
        lambda x: np.ones(1),
        lambda x: x - 1.0,
        Inequalities(lambda x: -x[0]),
        Inequalities(lambda x: x[0]),
    )


@pytest.mark.parametrize("priority", PRIORITIES)
def test_a_jump_map_that_lands_in_d_jumps_again_at_the_same_instant(priority):
    """From 3.5 the state is in D \\ C until -0.5: four jumps at t = 0, then one each
    time the flow reaches 0 (t = 0.5, 1.5, 2.5), for every priority."""
    arc = simulate(_countdown(), [3.5], (0.0, 3.0), 20, priority=priority)
    np.testing.assert_allclose(arc.jump_times, [0, 0, 0, 0, 0.5, 1.5, 2.5], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(arc.x[arc.jump_indices[:4], 0], [3.5, 2.5, 1.5, 0.5])
    np.testing.assert_array_equal(arc.j[:5], [0, 1, 2, 3, 4])
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN


def test_many_jumps_at_one_instant_end_at_the_zeno_cap_unless_it_is_raised():
    """151 jumps at t = 0 are legitimate here; the default cap (100 consecutive jumps
    without flow) calls them Zeno, a raised cap lets them through (HyEQ has no cap)."""
    arc = simulate(_countdown(), [150.5], (0.0, 0.2), 1000)
    assert arc.termination_cause is TerminationCause.ZENO_SUSPECTED
    assert arc.n_jumps == ZenoGuard().max_jumps
    arc = simulate(_countdown(), [150.5], (0.0, 0.2), 1000, zeno=ZenoGuard(max_jumps=200))
    assert arc.n_jumps == 151 and arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    assert arc.x_final[0] == pytest.approx(-0.5 + 0.2, abs=1e-12)


def test_a_j_dependent_jump_set_entered_again_after_each_jump():
    """x' = 1, D = {x >= j / 2}, x+ = x: from x0 = 2 the state is in D for j = 0..4
    (five jumps at t = 0), then enters it at x = 5/2 (t = 0.5) and 3 (t = 1)."""
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: x,
        Everywhere(),
        Inequalities(lambda x, t, j: x[0] - 0.5 * j),
    )
    arc = simulate(system, [2.0], (0.0, 1.2), 20)
    np.testing.assert_allclose(arc.jump_times, [0, 0, 0, 0, 0, 0.5, 1.0], rtol=0, atol=1e-12)


def test_a_j_span_starting_above_zero_is_seen_by_j_dependent_sets():
    """D = {x >= j + 1} with j0 = 2: the first jump is at x = 3, not at x = 1."""
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: x,
        Everywhere(),
        Inequalities(lambda x, t, j: x[0] - (j + 1)),
    )
    arc = simulate(system, [0.0], (0.0, 4.5), (2, 10))
    assert arc.j[0] == 2 and arc.j_final == 4
    np.testing.assert_allclose(arc.jump_times, [3.0, 4.0], rtol=0, atol=1e-12)


# -- Goebel, Sanfelice and Teel's Example 6.20 (HyEQ's example systems) ------------------
def test_gst_example_6_20_a_j_dependent_flow_and_a_time_varying_jump_set():
    """x' = j on C = R, x+ = 0 on D = {x >= 1 + t/2}, from x0 = 1: a jump at t = 0,
    then x = j (t - t_j) meets 1 + t/2 at t_{j+1} = (1 + j t_j) / (j - 1/2)."""
    system = HybridSystem(
        lambda x, t, j: np.array([float(j)]),
        lambda x: np.zeros(1),
        Everywhere(),
        Inequalities(lambda x, t: x[0] - 1.0 - 0.5 * t),
    )
    expected = [0.0]
    for j in range(1, 12):
        expected.append((1.0 + j * expected[-1]) / (j - 0.5))
    arc = simulate(system, [1.0], (0.0, 10.0), 30)
    np.testing.assert_allclose(arc.jump_times, expected, rtol=0, atol=1e-9)


def _rotation() -> HybridSystem:
    """HyEQ's 3-D variant of the same example: x' = (x2, -x1, 1) on C = {x2 >= 0},
    x+ = (x2, -x1, x3) on D = {x2 <= 0}; C ∩ D is the plane x2 = 0."""
    return HybridSystem(
        lambda x: np.array([x[1], -x[0], 1.0]),
        lambda x: np.array([x[1], -x[0], x[2]]),
        Inequalities(lambda x: x[1]),
        Inequalities(lambda x: -x[1]),
    )


def test_gst_example_6_20_in_3d_under_flow_priority_jumps_twice_then_flows_half_a_turn():
    """From (0, 1, 0) the flow reaches (1, 0) at π/2 and leaves C: jumps to (0, -1)
    (outside C) and on to (-1, 0), in C ∩ D, from which flow priority flows the half
    turn back to (1, 0): two jumps at π/2 + k π."""
    arc = simulate(_rotation(), [0.0, 1.0, 0.0], (0.0, 9.0), 30, priority="flow", **TIGHT)
    expected = np.repeat(np.pi / 2 + np.pi * np.arange(3), 2)
    np.testing.assert_allclose(arc.jump_times, expected, rtol=0, atol=1e-8)
    np.testing.assert_allclose(arc.x[arc.jump_indices[1] + 1], [-1.0, 0.0, np.pi / 2], atol=1e-8)


def test_gst_example_6_20_in_3d_under_jump_priority_lands_on_d_s_boundary():
    """Under jump priority the exact solution jumps a third time at (-1, 0), on the
    boundary of D; the computed (-1, x2) has x2 a rounding error on either side, and D's
    membership is exact (rule R1), so it may flow instead. Both continuations are
    solutions of H (the point is in C ∩ D): the user guide says so. What holds either
    way: two jumps at π/2 to (-1, 0), then a third to (0, 1) and the next jumps at π,
    or a half turn to the next jumps at 3π/2."""
    arc = simulate(_rotation(), [0.0, 1.0, 0.0], (0.0, 5.0), 30, **TIGHT)
    np.testing.assert_allclose(arc.jump_times[:2], [np.pi / 2] * 2, rtol=0, atol=1e-8)
    np.testing.assert_allclose(arc.x[arc.jump_indices[1] + 1], [-1.0, 0.0, np.pi / 2], atol=1e-8)
    if arc.jump_times[2] < 2.0:  # jumped on to (0, 1): a quarter turn to (1, 0) at π
        assert arc.jump_times[2] == pytest.approx(np.pi / 2, abs=1e-8)
        np.testing.assert_allclose(arc.x[arc.jump_indices[2] + 1, :2], [0.0, 1.0], atol=1e-8)
        assert arc.jump_times[3] == pytest.approx(np.pi, abs=1e-8)
    else:  # flowed the half turn
        assert arc.jump_times[2] == pytest.approx(3 * np.pi / 2, abs=1e-8)


def test_a_j_span_with_no_jump_left_flows_until_a_jump_is_due():
    """j_span = (3, 3) allows no jump. From x0 in D the arc is x0 alone; from x0 in
    C \\ D it flows until the jump is due (HyEQ, whose loop runs while j < JSPAN(end),
    returns x0 alone in both cases; the user guide lists the difference)."""
    tau = HybridSystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Inequalities(lambda x: 1.0 - x[0]),
        Inequalities(lambda x: x[0] - 1.0),
    )
    arc = simulate(tau, [1.0], (0.0, 5.0), (3, 3))
    assert len(arc) == 1 and arc.j[0] == 3
    assert arc.termination_cause is TerminationCause.J_REACHED_END_OF_JSPAN
    arc = simulate(tau, [0.25], (0.0, 5.0), (3, 3))
    assert arc.t_final == pytest.approx(0.75, abs=1e-12) and np.all(arc.j == 3)
    assert arc.termination_cause is TerminationCause.J_REACHED_END_OF_JSPAN


# -- the thermostat with hysteresis ------------------------------------------------
Z_OUT, Z_HEAT, Z_MIN, Z_MAX = 60.0, 30.0, 70.0, 80.0


def _flat_thermostat() -> HybridSystem:
    """HyEQ's thermostat: z' = -z + z_out + z_heat q, q in {0, 1} toggled by the jumps;
    C = {q = 0, z >= z_min} ∪ {q = 1, z <= z_max}, D = {q = 0, z <= z_min} ∪ {q = 1,
    z >= z_max} (q = 0 written as q <= 1/2)."""
    return HybridSystem(
        lambda x: np.array([-x[0] + Z_OUT + Z_HEAT * x[1], 0.0]),
        lambda x: np.array([x[0], 1.0 - x[1]]),
        Inequalities(lambda x: np.array([0.5 - x[1], x[0] - Z_MIN]))
        | Inequalities(lambda x: np.array([x[1] - 0.5, Z_MAX - x[0]])),
        Inequalities(lambda x: np.array([0.5 - x[1], Z_MIN - x[0]]))
        | Inequalities(lambda x: np.array([x[1] - 0.5, x[0] - Z_MAX])),
        discrete_states=[1],
    )


def _thermostat_switch_times(n: int) -> np.ndarray:
    """From z = 72 heating (z -> 90): ln(18/10) to reach 80; then cooling (z -> 60)
    from 80 to 70 takes ln(20/10), and heating from 70 to 80 ln(20/10)."""
    return math.log(1.8) + math.log(2.0) * np.arange(n)


@pytest.mark.parametrize("priority", PRIORITIES)
def test_thermostat_switches_at_the_analytic_times_under_every_priority(priority):
    arc = simulate(_flat_thermostat(), [72.0, 1.0], (0.0, 6.0), 50, priority=priority, **TIGHT)
    assert arc.n_jumps == 8
    np.testing.assert_allclose(arc.jump_times, _thermostat_switch_times(8), rtol=0, atol=1e-8)
    np.testing.assert_array_equal(arc.x[arc.jump_indices + 1, 1], [0, 1] * 4)


def test_thermostat_as_an_automaton_gives_the_flat_systems_switch_times():
    """Two implementations of one system: modes with invariants and guards against
    unions of inequality sets over (z, q)."""
    on = Mode("on", lambda x: -x + Z_OUT + Z_HEAT, Inequalities(lambda x: Z_MAX - x[0]))
    off = Mode("off", lambda x: -x + Z_OUT, Inequalities(lambda x: x[0] - Z_MIN))
    automaton = HybridAutomaton(
        [off, on],
        [
            Edge("on", "off", Inequalities(lambda x: x[0] - Z_MAX)),
            Edge("off", "on", Inequalities(lambda x: Z_MIN - x[0])),
        ],
    )
    arc = simulate(automaton, automaton.initial_state("on", [72.0]), (0.0, 6.0), 50, **TIGHT)
    flat = simulate(_flat_thermostat(), [72.0, 1.0], (0.0, 6.0), 50, **TIGHT)
    np.testing.assert_allclose(arc.jump_times, flat.jump_times, rtol=0, atol=1e-12)
    np.testing.assert_allclose(arc.jump_times, _thermostat_switch_times(8), rtol=0, atol=1e-8)
    assert automaton.mode_sequence(arc)[:3] == ("on", "off", "on")


def test_a_thermostat_started_above_its_band_with_the_heater_on_switches_at_t0():
    """(85, 1) is outside C and in D: the heater goes off at t = 0, then the room cools
    from 85 to 70 in ln(25/10)."""
    arc = simulate(_flat_thermostat(), [85.0, 1.0], (0.0, 1.0), 50, **TIGHT)
    assert arc.jump_times[0] == 0.0
    np.testing.assert_allclose(arc.jump_times[1:], [math.log(2.5)], rtol=0, atol=1e-8)


# -- sample-and-hold with a dynamic controller ---------------------------------------
PERIOD = 0.1
A = np.array([[0.0, 1.0], [0.0, 0.0]])  # a double integrator
B = np.array([[0.0], [1.0]])
K = np.array([2.0, 1.5])
KI = 0.8


def _pid_loop() -> SampledDataSystem:
    """u = -K y - KI xc held over each period, xc+ = xc + T y0 (a discrete integrator)."""
    return SampledDataSystem(
        plant_flow=lambda x, u, t: x @ A.T + u @ B.T,
        controller=lambda xc, y, t, k: (xc + PERIOD * y[..., :1], -(y @ K)[..., None] - KI * xc),
        period=PERIOD,
        n_plant=2,
        n_controller=1,
        n_input=1,
        substeps=16,
    )


def _python_control_samples(n: int) -> np.ndarray:
    """(x, xc) at the sample instants from python-control alone: the plant's ZOH
    discretisation in negative feedback with the controller as a discrete state space."""
    plant = control.c2d(control.ss(A, B, np.eye(2), np.zeros((2, 1))), PERIOD, "zoh")
    controller = control.ss([[1.0]], [[PERIOD, 0.0]], [[KI]], [K], dt=PERIOD)
    closed = np.asarray(control.feedback(plant, controller).A)
    z = [np.array([1.0, 0.0, 0.0])]
    for _ in range(n):
        z.append(closed @ z[-1])
    return np.array(z)


def test_a_sampled_pi_loop_matches_python_controls_closed_loop_in_both_engines():
    exact = _python_control_samples(50)
    run = simulate_ensemble(_pid_loop(), np.array([[1.0, 0.0]]), np.zeros((1, 1)), n_samples=50)
    # RK4 is exact on the double integrator's cubic-free flow: rounding only
    np.testing.assert_allclose(run.plant[:, 0], exact[:, :2], rtol=0, atol=1e-12)
    np.testing.assert_allclose(run.controller_final[0], exact[-1, 2:], rtol=0, atol=1e-12)
    loop = _pid_loop()
    arc = simulate(
        loop, loop.initial_state([1.0, 0.0], [0.0]), (0.0, 50 * PERIOD - 1e-9), 1000, **TIGHT
    )
    before = arc.x[arc.jump_indices, :3]  # (x, xc) before each update
    assert len(before) == 50
    np.testing.assert_allclose(before, exact[:50], rtol=0, atol=1e-9)


def test_alive_is_located_by_simulate_and_tested_at_the_samples_by_the_ensemble():
    """x' = 1 from 0 with alive = 1 - x and T = 0.3: simulate ends at the crossing,
    t = 1; the ensemble at the first sample with alive < 0, t = 1.2."""
    loop = SampledDataSystem(
        plant_flow=lambda x, u, t: np.ones_like(x),
        controller=lambda xc, y, t, k: (xc, 0.0 * y),
        period=0.3,
        n_plant=1,
        n_controller=0,
        n_input=1,
        plant_solution=lambda x, u, t, dt: x + dt,
        alive=lambda x, t: 1.0 - x[..., 0],
    )
    run = simulate_ensemble(loop, np.zeros((1, 1)), np.zeros((1, 0)), n_samples=10)
    assert run.termination_cause[0] is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert run.end_time[0] == pytest.approx(1.2, abs=1e-12)
    arc = simulate(loop, loop.initial_state([0.0], []), (0.0, 3.0), 100)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert arc.t_final == pytest.approx(1.0, abs=1e-12)


# -- time-varying sets ---------------------------------------------------------------
def test_a_flow_set_boundary_moving_slower_than_the_state_is_left_where_they_meet():
    """x' = 2 on C = {x <= 1 + t/2}, D empty: x0 = 0 meets the boundary at t = 2/3."""
    system = HybridSystem(
        lambda x: np.array([2.0]),
        lambda x: x,
        Inequalities(lambda x, t: 1 + 0.5 * t - x[0]),
        Nowhere(),
    )
    arc = simulate(system, [0.0], (0.0, 5.0), 5)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert arc.t_final == pytest.approx(2.0 / 3.0, abs=1e-12)


@pytest.mark.parametrize("t0", [0.0, 0.5])
def test_a_flow_set_boundary_moving_onto_a_resting_state_ends_the_solution(t0):
    """x' = 0 on C = {x <= 1 - t}: x0 = 0.25 is left outside at t = 0.75 whatever t0 < 0.75."""
    system = HybridSystem(
        lambda x: np.zeros(1), lambda x: x, Inequalities(lambda x, t: 1.0 - t - x[0]), Nowhere()
    )
    arc = simulate(system, [0.25], (t0, 5.0), 5)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert arc.t_final == pytest.approx(0.75, abs=1e-12)


def test_a_time_triggered_jump_set_fires_once_at_its_time():
    """D = {t >= 1.3, x <= 0}, x+ = 1: one jump, at t = 1.3, then D is out of reach."""
    system = HybridSystem(
        lambda x: np.zeros(1),
        lambda x: np.ones(1),
        Everywhere(),
        Inequalities(lambda x, t: np.array([t - 1.3, -x[0]])),
    )
    arc = simulate(system, [0.0], (0.0, 5.0), 5)
    np.testing.assert_allclose(arc.jump_times, [1.3], rtol=0, atol=1e-12)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN


# -- a jump set reached tangentially ---------------------------------------------------
def test_a_jump_set_touched_tangentially_is_found_once_it_is_thickened_and_resolved():
    """x1 = sin t touches D = {x1 >= 1} only at t = π/2, without crossing it: no sign
    change to locate, and the numerical maximum may sit a rounding error below 1 (the
    user guide states the limitation; HyEQ's event detection shares it). Thickened to
    {x1 >= 1 - δ}, D is a cap the flow stays in for 2 acos(1 - δ); with max_step below
    that, its entry is found at π/2 - acos(1 - δ)."""
    delta = 1e-4

    def oscillator(depth):
        return HybridSystem(
            lambda x: np.array([x[1], -x[0]]),
            lambda x: np.zeros(2),
            Everywhere(),
            Inequalities(lambda x: x[0] - (1.0 - depth)),
        )

    stay = 2.0 * math.acos(1.0 - delta)  # 0.0283 s
    arc = simulate(oscillator(delta), [0.0, 1.0], (0.0, 3.0), 5, max_step=0.5 * stay, **TIGHT)
    assert arc.n_jumps == 1
    assert arc.jump_times[0] == pytest.approx(math.pi / 2 - math.acos(1.0 - delta), abs=1e-8)


# -- a flow along the boundary of C ---------------------------------------------------
@pytest.mark.parametrize(
    ("flow_map", "margin", "x0"),
    [
        # x = t on C = {x <= t}: the state stays on a moving boundary
        (lambda x: np.ones(1), lambda x, t, eps: t - x[0] + eps, [0.0]),
        # a rotation on the unit circle, the boundary of the closed disc C
        (lambda x: np.array([-x[1], x[0]]), lambda x, t, eps: 1.0 + eps - x @ x, [1.0, 0.0]),
    ],
)
def test_a_flow_along_the_boundary_of_c_runs_to_t_end_once_c_is_inflated(flow_map, margin, x0):
    """The exact solution stays on ∂C forever; the computed one drifts a rounding or
    truncation error across it and leaves C (the user guide's limitation, shared with
    HyEQ). C inflated by 1e-9, with the solver's error below that, flows to t_end."""
    C = Inequalities(lambda x, t: margin(x, t, 1e-9))
    system = HybridSystem(flow_map, lambda x: x, C, Nowhere())
    arc = simulate(system, x0, (0.0, 10.0), 5, **TIGHT)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    assert all(abs(margin(x, t, 0.0)) < 1e-9 for x, t in zip(arc.x, arc.t))


# -- leaving C ∪ D, and finite escape ----------------------------------------------------
def test_a_nonlinear_flow_leaving_c_away_from_d_ends_outside_at_the_exit_time():
    """x' = x from 1 on C = {x <= e}, D = {x <= -1}: the exit is at t = 1; the last
    sample is the first point outside C, within event_tol, and not in D."""
    C = Inequalities(lambda x: math.e - x[0])
    D = Inequalities(lambda x: -1.0 - x[0])
    system = HybridSystem(lambda x: x, lambda x: x, C, D)
    arc = simulate(system, [1.0], (0.0, 5.0), 5, **TIGHT)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert arc.t_final == pytest.approx(1.0, abs=1e-8)
    assert -1e-10 < C.margin(arc.x_final) < 0.0 and not D.contains(arc.x_final)
    assert "left the flow set C" in str(arc.termination_cause)


def test_a_tangent_flow_escapes_at_half_pi():
    """x' = 1 + x² from 0 is tan t: infinite at π/2."""
    system = HybridSystem(lambda x: 1.0 + x**2, lambda x: x, Everywhere(), Nowhere())
    arc = simulate(system, [0.0], (0.0, 3.0), 5)
    assert arc.termination_cause is TerminationCause.STATE_IS_INFINITE
    assert arc.t_final == pytest.approx(math.pi / 2, abs=1e-5)
    assert "finite escape time" in arc.message


def test_resets_before_the_escape_keep_a_tangent_flow_finite():
    """The same flow reset to 0 on reaching 10 jumps every atan(10) s."""
    system = HybridSystem(
        lambda x: 1.0 + x**2,
        lambda x: np.zeros(1),
        Inequalities(lambda x: 10.0 - x[0]),
        Inequalities(lambda x: x[0] - 10.0),
    )
    arc = simulate(system, [0.0], (0.0, 4.0), 50, **TIGHT)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    expected = math.atan(10.0) * np.arange(1, 3)
    np.testing.assert_allclose(arc.jump_times, expected, rtol=0, atol=1e-8)


def test_a_quadratic_flow_started_at_t1_escapes_after_one_over_x0():
    """x' = x² from x0 = 2 at t0 = 1 is 2 / (1 - 2 (t - 1)): infinite at t = 1.5."""
    system = HybridSystem(lambda x: x**2, lambda x: x, Everywhere(), Nowhere())
    arc = simulate(system, [2.0], (1.0, 3.0), 5)
    assert arc.termination_cause is TerminationCause.STATE_IS_INFINITE
    assert arc.t_final == pytest.approx(1.5, abs=1e-5)
