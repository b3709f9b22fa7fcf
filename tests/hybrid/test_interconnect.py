"""Subsystems and their interconnection: exact sampled-data loops, HyEQ composite semantics,
and errors that name the signal."""

import traceback

import control
import numpy as np
import pytest

from hybrid import (
    Everywhere,
    HybridSubsystem,
    Inequalities,
    TerminationCause,
    gain,
    interconnect,
    lti,
    periodic_sampler,
    simulate,
    zero_order_hold,
)
from tests.hybrid.examples import ball_jump_times

TIGHT = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-14}

# a lightly damped plant under state feedback u = -K x at 40 Hz
A = np.array([[0.0, 1.0], [-2.0, -0.5]])
B = np.array([[0.0], [1.0]])
K = np.array([[3.0, 1.5]])
T = 0.025
X0 = np.array([1.0, -0.5])


def _c2d_samples(n: int) -> np.ndarray:
    sys_d = control.c2d(control.ss(A, B, np.eye(2), 0), T, "zoh")
    closed = sys_d.A - sys_d.B @ K
    xs = [X0]
    for _ in range(n - 1):
        xs.append(closed @ xs[-1])
    return np.array(xs)


def _plant():
    return lti(control.ss(A, B, np.eye(2), 0), initial=X0)


def test_state_feedback_through_zoh_matches_c2d_at_every_sample():
    loop = interconnect(
        [_plant(), zero_order_hold(T, 1, output="held"), gain(-K, input="x", output="v")],
        [("zoh.u", "gain.v"), ("gain.x", "plant.y"), ("plant.u", "zoh.held")],
    )
    arc = simulate(loop, loop.initial_state(), (0.0, 1.0), 1000, **TIGHT)
    arcs = loop.split(arc)
    samples = arcs["zoh"].jump_indices
    # 41 samples: the one due at t_end = 40 T is part of the arc (rule R7)
    assert len(samples) == 41
    np.testing.assert_allclose(arc.t[samples], T * np.arange(41), rtol=0, atol=1e-12)
    np.testing.assert_allclose(arcs["plant"].x[samples], _c2d_samples(41), rtol=0, atol=1e-9)
    # the plant never jumps; the hold jumped at every sample
    assert arcs["plant"].n_jumps == 0 and arcs["zoh"].n_jumps == 41


def test_discrete_lti_state_feedback_matches_c2d_at_every_sample():
    controller = lti(control.ss([], [], [], -K, T), input="x", output="v")
    loop = interconnect(
        [_plant(), controller], {"controller.x": "plant.y", "plant.u": "controller.v"}
    )
    arc = simulate(loop, loop.initial_state(), (0.0, 1.0), 1000, **TIGHT)
    samples = loop.split(arc)["controller"].jump_indices
    np.testing.assert_allclose(
        loop.split(arc)["plant"].x[samples], _c2d_samples(len(samples)), rtol=0, atol=1e-9
    )


def _ball(name, restitution, height):
    return HybridSubsystem(
        lambda x: np.array([x[1], -9.81]),
        lambda x: np.array([0.0, -restitution * x[1]]),
        Inequalities(lambda x: x[0]),
        Inequalities(lambda x: np.array([-x[0], -x[1]])),
        name=name,
        states=("h", "v"),
        initial=[height, 0.0],
    )


def test_two_bouncing_balls_keep_separate_jump_counters():
    pair = interconnect([_ball("a", 0.8, 1.0), _ball("b", 0.6, 2.0)])
    arc = simulate(pair, pair.initial_state(), (0.0, 2.0), 100, **TIGHT)
    arcs = pair.split(arc)
    for name, e, h in (("a", 0.8, 1.0), ("b", 0.6, 2.0)):
        own = arcs[name]
        expected = ball_jump_times(own.n_jumps, e, h)
        np.testing.assert_allclose(own.jump_times, expected, rtol=0, atol=1e-8)
        assert (
            own.j[-1] == own.n_jumps
            and expected[-1] < 2.0 < ball_jump_times(own.n_jumps + 1, e, h)[-1]
        )
        assert own.state_names == ("h", "v")
    assert arc.n_jumps == arcs["a"].n_jumps + arcs["b"].n_jumps
    assert arc.state_names[-2:] == ("a.j", "b.j")


def test_split_arcs_interpolate_on_their_own_flow_intervals():
    """Ball b is still in its first fall (its j = 0) at 0.55 s, after ball a's first bounce
    at 0.45 s (the composite's j = 1); its dense interpolant must be found under j = 0."""
    pair = interconnect([_ball("a", 0.8, 1.0), _ball("b", 0.6, 2.0)])
    arc = simulate(pair, pair.initial_state(), (0.0, 1.0), 100, dense_output=True, **TIGHT)
    b = pair.split(arc)["b"]
    for t in (0.3, 0.55):
        np.testing.assert_allclose(
            b.interpolate(t, 0), [2.0 - 9.81 * t**2 / 2, -9.81 * t], atol=1e-9
        )
    assert {p.j for p in b.pieces} == {0, 1}
    assert len(b.refine(3)) > len(b)


def test_select_takes_components_by_name_or_index_and_checks_the_counter():
    pair = interconnect([_ball("a", 0.8, 1.0), _ball("b", 0.6, 2.0)])
    arc = simulate(pair, pair.initial_state(), (0.0, 1.0), 100, dense_output=True)
    heights = arc.select(["b.h", 0])
    assert heights.state_names == ("b.h", "a.h")
    np.testing.assert_array_equal(heights.x, arc.x[:, [2, 0]])
    np.testing.assert_allclose(heights.interpolate(0.2), arc.interpolate(0.2)[[2, 0]], rtol=1e-15)
    with pytest.raises(ValueError, match=r"unknown component 'c\.h'"):
        arc.select(["c.h"])
    with pytest.raises(ValueError, match="component 6 is out of range for 6 states"):
        arc.select([6])
    with pytest.raises(ValueError, match="constant on each flow interval"):
        arc.select([0], j=np.arange(len(arc)))


def test_subsystems_in_their_jump_sets_at_one_instant_jump_simultaneously():
    def timer(name):
        return HybridSubsystem(
            lambda x: np.ones(1),
            lambda x: np.zeros(1),
            Inequalities(lambda x: 0.5 - x[0]),
            Inequalities(lambda x: x[0] - 0.5),
            name=name,
            states=1,
            initial=[0.0],
        )

    pair = interconnect([timer("p"), timer("q")])
    arc = simulate(pair, pair.initial_state(), (0.0, 1.2), 10)
    np.testing.assert_allclose(arc.jump_times, [0.5, 1.0], atol=1e-12)
    arcs = pair.split(arc)
    assert arcs["p"].n_jumps == arcs["q"].n_jumps == 2 == arc.n_jumps


def test_simultaneous_jumps_use_the_pre_jump_inputs():
    # two holds sampling at the same instants: the second reads the first's *old* value
    first = zero_order_hold(0.1, name="first", output="y1")
    second = zero_order_hold(0.1, name="second", input="y1", output="y2")
    chain = interconnect([first, second], inputs={"first.u": lambda t: np.array([t])})
    arc = simulate(chain, chain.initial_state(), (0.0, 0.35), 100)
    assert chain.split(arc)["second"].n_jumps == 4  # 0, 0.1, 0.2, 0.3
    np.testing.assert_allclose(chain.signal(arc, "second.y2")[-1], [0.2], atol=1e-9)
    np.testing.assert_allclose(chain.signal(arc, "first.y1")[-1], [0.3], atol=1e-9)


def test_input_dependent_jump_set_is_root_found_on_the_input():
    ramp = HybridSubsystem(lambda x: np.ones(1), name="ramp", states=1, outputs="r", initial=[0])
    counter = HybridSubsystem(
        lambda x, u: np.zeros(1),
        lambda x, u: x + 1.0,
        Inequalities(lambda x, u: 0.3 + x[0] - u[0]),
        Inequalities(lambda x, u: u[0] - 0.3 - x[0]),  # jumps when r = 0.3 + count
        name="counter",
        states=1,
        inputs="r",
        initial=[0.0],
    )
    loop = interconnect([ramp, counter])
    assert loop.system.jump_set.has_margin and loop.system.flow_set.has_margin
    arc = simulate(loop, loop.initial_state(), (0.0, 2.5), 10)
    np.testing.assert_allclose(arc.jump_times, [0.3, 1.3, 2.3], rtol=0, atol=1e-11)


def test_feedthrough_chain_is_evaluated_in_dependency_order():
    source = HybridSubsystem(name="src", states=1, outputs="s", initial=[1.5])
    g2 = gain(3.0, name="g2", input="a", output="b")
    g1 = gain(2.0, name="g1", input="s", output="a")
    loop = interconnect([g2, source, g1])  # listed out of order
    arc = simulate(loop, loop.initial_state(), (0.0, 0.1), 0)
    np.testing.assert_array_equal(loop.signal(arc, "g2.b")[:, 0], 9.0)
    np.testing.assert_array_equal(loop.signal(arc, "g2.a")[:, 0], 3.0)  # an input, by its name


def test_external_input_function_of_time_drives_the_flow():
    integrator = HybridSubsystem(lambda x, u: u, name="int", states=1, inputs="w", initial=[0])
    loop = interconnect([integrator], inputs={"int.w": lambda t: np.array([np.cos(t)])})
    arc = simulate(loop, loop.initial_state(), (0.0, 2.0), 0, **TIGHT)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    np.testing.assert_allclose(arc.x_final[0], np.sin(2.0), rtol=0, atol=1e-10)


def test_composite_flow_set_is_the_intersection():
    # a subsystem leaving its flow set ends the composite with STATE_NOT_IN_C_UNION_D
    bounded = HybridSubsystem(
        lambda x: np.ones(1),
        name="b",
        states=1,
        flow_set=Inequalities(lambda x: 1.0 - x[0]),
        initial=[0.25],
    )
    free = HybridSubsystem(lambda x: np.ones(1), name="f", states=1, initial=[0.0])
    arc = simulate(interconnect([bounded, free]).system, [0.25, 0.0, 0, 0], (0.0, 5.0), 5)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    np.testing.assert_allclose(arc.t_final, 0.75, atol=1e-10)


# -- bad input: errors that name the signal -------------------------------------------
def _ctrl():
    return lti(control.ss([], [], [], -K, T), input="x", output="v")


@pytest.mark.parametrize(
    ("connections", "match"),
    [
        ([("plant.u", "ctrl.v")], r"unknown subsystem 'ctrl' in 'ctrl\.v'"),
        ([("plant.w", "controller.v")], r"subsystem 'plant' has no input 'w'.*inputs are 'u'"),
        ([("plant.u", "controller.y")], r"subsystem 'controller' has no output 'y'"),
        ([("plant.u", "plant.y")], r"dimension mismatch connecting 'plant\.y' to 'plant\.u'"),
        (
            [("plant.u", "controller.v"), ("plant.u", "controller.v")],
            "'plant.u' is connected twice",
        ),
        ([("controller.x", "plant.y")], r"input 'u' of subsystem 'plant' is not connected; "),
        ([("plant_u", "controller.v")], "signals are named 'subsystem.signal'"),
        ([("plant.u",)], r"connection 0 must be a pair"),
    ],
)
def test_bad_connections_are_reported_by_name(connections, match):
    with pytest.raises(ValueError, match=match):
        interconnect([_plant(), _ctrl()], connections)


def test_unconnected_input_message_says_what_to_do():
    with pytest.raises(ValueError, match=r"connect it or list it in inputs="):
        interconnect([_plant()])


def test_external_input_of_the_wrong_size_is_reported():
    with pytest.raises(
        ValueError, match=r"the value of 'plant\.u' has 2 components; the input has 1"
    ):
        interconnect([_plant()], inputs={"plant.u": [0.0, 1.0]})
    with pytest.raises(ValueError, match=r"'plant\.u' is both connected"):
        interconnect(
            [_plant(), _ctrl()],
            [("plant.u", "controller.v"), ("controller.x", "plant.y")],
            inputs={"plant.u": [0.0]},
        )


def test_algebraic_loop_is_reported_by_signal_names():
    g1 = gain(2.0, name="g1", input="a", output="b")
    g2 = gain(0.5, name="g2", input="b", output="a")
    with pytest.raises(ValueError, match=r"algebraic loop.*g1\.b -> g2\.b, g2\.a -> g1\.a"):
        interconnect([g1, g2])
    loop_on_itself = gain(1.0, name="g", input="y", output="y")
    with pytest.raises(ValueError, match=r"algebraic loop.*g\.y -> g\.y"):
        interconnect([loop_on_itself], [("g.y", "g.y")])


def test_loop_through_a_non_feedthrough_subsystem_is_fine():
    plant = HybridSubsystem(
        lambda x, u: u, name="p", states=1, inputs="u", outputs="y", initial=[1.0]
    )
    loop = interconnect([plant, gain(-1.0, name="k", input="y", output="u")])
    arc = simulate(loop, loop.initial_state(), (0.0, 1.0), 0, **TIGHT)
    np.testing.assert_allclose(arc.x_final[0], np.exp(-1.0), rtol=1e-10)


def test_implicit_connection_ambiguity_names_the_outputs():
    a = HybridSubsystem(name="a", states=1, outputs="y", initial=[0])
    b = HybridSubsystem(name="b", states=1, outputs="y", initial=[0])
    sink = gain(1.0, name="sink", input="y", output="z")
    with pytest.raises(
        ValueError, match=r"'sink\.y' matches several outputs by name \(a\.y, b\.y\)"
    ):
        interconnect([a, b, sink])


def test_subsystem_validation_names_the_subsystem():
    with pytest.raises(ValueError, match=r"subsystem 'p'.*declare feedthrough=True"):
        HybridSubsystem(name="p", states=1, inputs="u", outputs="y", output_map=lambda x, u: u)
    with pytest.raises(ValueError, match=r"subsystem 'p' has no `output_map`, so y = x"):
        HybridSubsystem(name="p", states=2, outputs="y")
    with pytest.raises(ValueError, match=r"`initial` of subsystem 'p' has 1 components"):
        HybridSubsystem(name="p", states=2, initial=[0.0])
    with pytest.raises(ValueError, match=r"signal 'u' must have an integer size"):
        HybridSubsystem(name="p", inputs={"u": 0})
    with pytest.raises(ValueError, match=r"without '\.'"):
        HybridSubsystem(name="a.b")
    with pytest.raises(ValueError, match=r"repeated: \['p'\]"):
        interconnect([HybridSubsystem(name="p"), HybridSubsystem(name="p")])


def test_initial_state_and_map_shapes_are_checked_by_name():
    loop = interconnect(
        [_plant(), _ctrl()], [("plant.u", "controller.v"), ("controller.x", "plant.y")]
    )
    with pytest.raises(ValueError, match=r"initial state of subsystem 'plant' has 3 components"):
        loop.initial_state({"plant": [0.0, 0.0, 0.0]})
    with pytest.raises(ValueError, match=r"unknown subsystem 'plnt'"):
        loop.initial_state({"plnt": [0.0, 0.0]})
    bad = HybridSubsystem(lambda x: np.ones(3), name="bad", states=2)
    with pytest.raises(ValueError, match=r"no initial state for subsystem 'bad'"):
        interconnect([bad]).initial_state()
    with pytest.raises(ValueError, match=r"flow_map of subsystem 'bad' returned shape \(3,\)"):
        interconnect([bad]).initial_state({"bad": [0.0, 0.0]})
    x0 = loop.initial_state({"plant": [2.0, 0.0]}, j0=3)
    np.testing.assert_array_equal(x0[-2:], [3.0, 3.0])
    np.testing.assert_array_equal(x0[loop.state_slice("plant")], [2.0, 0.0])


# -- maps that take the subsystem's own jump counter, (x, u, t, j) as in HyEQ ---------------
def _harmonic_timer(name="clock"):
    """x' = j + 1 on [0, 1], x+ = 0 and m+ = j: the k-th reset is at H_k = 1 + 1/2 + ... + 1/k."""
    return HybridSubsystem(
        lambda x, u, t, j: np.array([j + 1.0, 0.0]),
        lambda x, u, t, j: np.array([0.0, float(j)]),
        Inequalities(lambda x: 1.0 - x[0]),
        Inequalities(lambda x: x[0] - 1.0),
        name=name,
        states=("x", "m"),
        outputs="count",
        output_map=lambda x, u, t, j: np.array([float(j)]),
        feedthrough=True,
        initial=[0.0, -1.0],
    )


def test_flow_jump_and_output_maps_get_the_subsystems_own_counter():
    fast = _harmonic_timer("fast")
    slow = periodic_sampler(0.7, lambda m, u, t, j: m + j, 1, inputs={}, outputs="sum", name="slow")
    loop = interconnect([fast, slow])
    arc = simulate(loop, loop.initial_state(), (0.0, 2.2), 100, **TIGHT)
    arcs = loop.split(arc)
    np.testing.assert_allclose(arcs["fast"].jump_times, np.cumsum(1.0 / np.arange(1, 5)), atol=1e-9)
    # m+ = j records the counter before each reset; the output is the counter itself
    np.testing.assert_array_equal(arcs["fast"].x_final, [arcs["fast"].x_final[0], 3.0])
    assert loop.signal(arc, "fast.count")[-1, 0] == 4.0
    # the sampler's update saw its own sample count j = 0, 1, 2, 3 (samples at 0, 0.7, 1.4, 2.1)
    assert arcs["slow"].x_final[1] == 0 + 1 + 2 + 3


def test_a_flow_map_that_takes_j_reads_the_counters_once_per_flow():
    loop = interconnect([_harmonic_timer()])
    assert "def rates_for(c):" in loop.source and "j0 = int(c[0] + 0.5)" in loop.source
    rates = loop.system.continuous_flow(np.array([0.5, -1.0, 3.0]), 3)
    np.testing.assert_array_equal(rates(0.0, np.array([0.5, -1.0])), [4.0, 0.0])


def test_a_map_with_too_many_arguments_names_the_four_forms():
    forms = r"must take \(x\), \(x, u\), \(x, u, t\) or \(x, u, t, j\)"
    with pytest.raises(TypeError, match=forms):
        HybridSubsystem(lambda x, u, t, j, k: x, name="p", states=1)


# -- the plan and the generated code ------------------------------------------------------
def test_the_wiring_plan_is_one_frozen_value():
    loop = interconnect([_harmonic_timer(), gain(2.0, 1, input="count", output="y")])
    plan = loop.plan
    assert plan.order == (0, 1) and plan.counter_index == (2, 3)
    assert dict(plan.sources) == {"gain.count": "clock.count"}
    with pytest.raises(AttributeError):
        plan.order = (1, 0)


def test_a_traceback_through_generated_code_shows_its_lines():
    def broken(x, u):
        raise ZeroDivisionError("inside the plant")

    plant = HybridSubsystem(broken, name="plant", states=1, inputs="u", initial=[0.0])
    loop = interconnect([plant], inputs={"plant.u": [1.0]})
    with pytest.raises(ZeroDivisionError) as info:
        loop.system.flow_map(np.zeros(2), 0.0, 0)
    text = "".join(traceback.format_exception(info.value))
    assert "<composite" in text and "out[0:1] = f0(x0, e0)" in text


@pytest.mark.parametrize("max_step", [np.inf, 0.07, 0.01])
def test_a_subsystem_whose_point_jump_set_is_crossed_jumps_in_the_composite(max_step):
    """Regression: x' = 1, x+ = x + 10 on D = {x = 1/2} (two inequalities), from 0 and
    -0.3. The solver jumps where the union of the jump sets is within its grazing
    tolerance, the located x a rounding error short of 1/2; the composite's jump map
    required exact membership, so (depending on max_step) no subsystem jumped and the
    composite counted an empty jump."""

    def crossing(name, x0):
        return HybridSubsystem(
            lambda x: np.ones(1),
            lambda x: x + 10.0,
            Everywhere(),
            Inequalities(lambda x: np.array([x[0] - 0.5, 0.5 - x[0]])),
            name=name,
            states=1,
            initial=[x0],
        )

    pair = interconnect([crossing("a", 0.0), crossing("b", -0.3)])
    arc = simulate(pair, pair.initial_state(), (0.0, 1.0), 10, max_step=max_step)
    np.testing.assert_allclose(arc.jump_times, [0.5, 0.8], rtol=0, atol=1e-10)
    arcs = pair.split(arc)
    assert arcs["a"].n_jumps == arcs["b"].n_jumps == 1
    np.testing.assert_allclose(arc.x_final[:2], [11.0, 10.7], rtol=0, atol=1e-10)
    # both cross at the same instant: both jump, in one composite jump
    pair = interconnect([crossing("a", 0.0), crossing("b", 0.0)])
    arc = simulate(pair, pair.initial_state(), (0.0, 1.0), 10, max_step=max_step)
    np.testing.assert_allclose(arc.jump_times, [0.5], rtol=0, atol=1e-10)
    np.testing.assert_allclose(arc.x_final, [10.5 + 0.5, 11.0, 1.0, 1.0], rtol=0, atol=1e-10)
