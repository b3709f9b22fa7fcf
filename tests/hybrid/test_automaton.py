"""Hybrid automata: hand-computed mode sequences, the edge-order rule, margins, errors."""

import math

import matplotlib.axes
import numpy as np
import pytest

from hybrid import (
    Edge,
    HybridAutomaton,
    Indicator,
    Inequalities,
    Mode,
    TerminationCause,
    plot_modes,
    simulate,
)
from tests.hybrid.examples import three_modes

TIGHT = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-14}


def test_three_modes_reproduce_the_hand_computed_sequence():
    # by hand: rise [0, 2], hold [2, 3] (timer 2 -> 3), fall [3, 4], then a cycle of
    # rise 2 s, hold 1 s, fall 1 s from t = 4: jumps at 2, 3, 4, 6, 7, 8, 10
    automaton = three_modes()
    assert automaton.system.flow_set.has_margin and automaton.system.jump_set.has_margin
    arc = simulate(automaton, automaton.initial_state("rise", [0.0, 0.0]), (0, 10.5), 20)
    assert automaton.mode_sequence(arc) == ("rise", "hold", "fall") * 2 + ("rise", "hold")
    np.testing.assert_allclose(arc.jump_times, [2, 3, 4, 6, 7, 8, 10], rtol=0, atol=1e-9)
    assert arc.state_names == ("level", "timer", "q")
    modes = automaton.modes_of(arc)
    assert modes.shape == (len(arc),)
    assert set(modes[arc.j == 2]) == {"fall"} and set(modes[arc.j == 3]) == {"rise"}
    np.testing.assert_allclose(arc.x_final, [2.0, 2.5, 1.0], atol=1e-9)  # in hold


def test_guards_are_root_found_on_nonlinear_flows():
    grow = HybridAutomaton(
        [Mode("grow", lambda x: x), Mode("done", lambda x: np.zeros(1))],
        [Edge("grow", "done", Inequalities(lambda x: x[0] - 2.0))],
    )
    arc = simulate(grow, grow.initial_state("grow", [1.0]), (0, 3), 5, **TIGHT)
    np.testing.assert_allclose(arc.jump_times, [math.log(2.0)], rtol=0, atol=1e-10)
    assert grow.mode_sequence(arc) == ("grow", "done")


def test_overlapping_guards_take_the_first_edge_in_order():
    def automaton(order):
        edges = {
            "left": Edge("start", "left", Inequalities(lambda x: x[0] - 1.0)),
            "right": Edge("start", "right", Inequalities(lambda x: x[0] - 1.0)),
        }
        modes = [Mode(n, lambda x: np.ones(1)) for n in ("start", "left", "right")]
        return HybridAutomaton(modes, [edges[k] for k in order])

    for order in (("left", "right"), ("right", "left")):
        a = automaton(order)
        arc = simulate(a, a.initial_state("start", [0.0]), (0, 2), 5)
        assert a.mode_sequence(arc) == ("start", order[0])


def test_mode_without_edges_ends_when_its_invariant_is_left():
    trap = HybridAutomaton(
        [
            Mode("go", lambda x: np.ones(1)),
            Mode("stuck", lambda x: np.array([-1.0]), Inequalities(lambda x: x[0])),
        ],
        [Edge("go", "stuck", Inequalities(lambda x: x[0] - 0.5))],
    )
    arc = simulate(trap, trap.initial_state("go", [0.0]), (0, 5), 5)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    np.testing.assert_allclose(arc.t_final, 1.0, atol=1e-9)
    assert trap.mode_sequence(arc) == ("go", "stuck")


def test_indicator_guards_work_by_bisection():
    a = HybridAutomaton(
        [Mode("a", lambda x: np.ones(1)), Mode("b", lambda x: np.zeros(1))],
        [Edge("a", "b", Indicator(lambda x: x[0] >= 0.7))],
    )
    arc = simulate(a, a.initial_state("a", [0.0]), (0, 2), 5)
    np.testing.assert_allclose(arc.jump_times, [0.7], atol=1e-9)


def _counted_chain(second_guard, first_as=Inequalities):
    """a -(x >= 0.5, counted)-> b -(second_guard)-> c, with x' = 1 throughout; the first
    guard as a margin (``Inequalities``) or as a boolean (``Indicator``)."""
    calls = []

    def first(x):
        calls.append(1)
        return x[0] - 0.5 if first_as is Inequalities else bool(x[0] >= 0.5)

    chain = HybridAutomaton(
        [Mode(name, lambda x: np.ones(1)) for name in "abc"],
        [Edge("a", "b", first_as(first)), Edge("b", "c", second_guard)],
    )
    # check points a tenth of the span apart, so the calls counted are the location's
    arc = simulate(chain, chain.initial_state("a", [0.0]), (0, 2), 5, resolution=0.2)
    return arc, len(calls)


def test_an_indicator_guard_elsewhere_leaves_the_other_guards_root_found():
    """Without a margin of its own, an Indicator edge must not turn the location of a
    linear guard (a secant step or two) into bisection to the event tolerance (about 40
    halvings more, as the first guard takes when it is a boolean itself; about 35 from
    check points a tenth of the span apart)."""
    arc, calls = _counted_chain(Indicator(lambda x: bool(x[0] >= 1.2)))
    _, calls_without = _counted_chain(Inequalities(lambda x: x[0] - 1.2))
    _, calls_bisected = _counted_chain(Inequalities(lambda x: x[0] - 1.2), first_as=Indicator)
    np.testing.assert_allclose(arc.jump_times, [0.5, 1.2], atol=1e-9)
    assert calls == calls_without
    assert calls + 25 < calls_bisected


def test_time_dependent_flow_and_self_loop_repeat_the_mode():
    bounce = HybridAutomaton(
        [Mode("fly", lambda x, t: np.array([x[1], -9.81]), Inequalities(lambda x: x[0]))],
        [
            Edge(
                "fly",
                "fly",
                Inequalities(lambda x: np.array([-x[0], -x[1]])),
                lambda x: np.array([0.0, -0.8 * x[1]]),
            )
        ],
        initial_mode="fly",
    )
    arc = simulate(bounce, bounce.initial_state(x=[1.0, 0.0]), (0, 3.0), 3)
    assert bounce.mode_sequence(arc) == ("fly",) * 4
    assert arc.termination_cause is TerminationCause.J_REACHED_END_OF_JSPAN


def test_plot_modes_labels_the_modes_and_dashes_the_jumps():
    automaton = three_modes()
    arc = simulate(automaton, automaton.initial_state("rise", [0.0, 0.0]), (0, 5), 20)
    ax = plot_modes(arc, automaton)
    assert isinstance(ax, matplotlib.axes.Axes)
    assert [t.get_text() for t in ax.get_yticklabels()] == ["rise", "hold", "fall"]
    dashed = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
    assert len(dashed) == arc.n_jumps == 3


def test_construction_errors_name_the_mode_or_edge():
    modes = [Mode("a", lambda x: x), Mode("b", lambda x: x)]
    with pytest.raises(ValueError, match=r"edge 0 \('a' -> 'c'\): target 'c' is not a mode"):
        HybridAutomaton(modes, [Edge("a", "c", Inequalities(lambda x: x[0]))])
    with pytest.raises(ValueError, match=r"repeated: \['a'\]"):
        HybridAutomaton([*modes, Mode("a", lambda x: x)])
    with pytest.raises(ValueError, match=r"`initial_mode` 'z' is not a mode"):
        HybridAutomaton(modes, initial_mode="z")
    with pytest.raises(TypeError, match=r"guard of edge 'a' -> 'b'"):
        Edge("a", "b", 3.0)
    automaton = HybridAutomaton(modes, state_names=["p", "v"])
    with pytest.raises(ValueError, match=r"unknown mode 'c'; the modes are 'a', 'b'"):
        automaton.initial_state("c", [0.0, 0.0])
    with pytest.raises(ValueError, match=r"`x` has 1 components"):
        automaton.initial_state("a", [0.0])
    bad = HybridAutomaton([Mode("m", lambda x: np.zeros(3))])
    with pytest.raises(ValueError, match=r"flow_map of mode 'm' returned shape \(3,\)"):
        bad.initial_state("m", [0.0, 0.0])


@pytest.mark.parametrize("priority", ["jump", "flow"])
@pytest.mark.parametrize("max_step", [np.inf, 0.07, 0.01])
def test_guards_of_measure_zero_at_the_invariants_ends_switch_the_mode(priority, max_step):
    """Regression: "up" (x' = 1 on x <= 1) switches to "down" (x' = -1 on x >= 0) on
    the guard {x = 1}, and back on {x = 0}, both written as two inequalities. The
    solver jumps there within its grazing tolerance, where the located x is a rounding
    error short of the guard; the jump map required exact membership and raised
    RuntimeError ("no guard of an edge leaving mode 'down' holds")."""
    automaton = HybridAutomaton(
        [
            Mode("up", lambda x: np.ones(1), Inequalities(lambda x: 1.0 - x[0])),
            Mode("down", lambda x: -np.ones(1), Inequalities(lambda x: x[0])),
        ],
        [
            Edge("up", "down", Inequalities(lambda x: np.array([x[0] - 1.0, 1.0 - x[0]]))),
            Edge("down", "up", Inequalities(lambda x: np.array([x[0], -x[0]]))),
        ],
    )
    arc = simulate(
        automaton, automaton.initial_state("up", [0.0]), (0.0, 5.5), 50,
        priority=priority, max_step=max_step,
    )  # fmt: skip
    np.testing.assert_allclose(arc.jump_times, [1.0, 2.0, 3.0, 4.0, 5.0], rtol=0, atol=1e-10)
    assert automaton.mode_sequence(arc) == ("up", "down", "up", "down", "up", "down")


@pytest.mark.parametrize("q", [-1.0, -2.0, 2.0, 1.6])
def test_a_mode_index_outside_the_modes_is_refused_not_wrapped(q):
    """Regression: q = -1 / -2 ran mode 'b' / 'a' (Python's negative indexing)."""
    two = HybridAutomaton(
        modes=[Mode("a", flow_map=lambda x: np.array([1.0])),
               Mode("b", flow_map=lambda x: np.array([-1.0]))],
    )  # fmt: skip
    with pytest.raises(ValueError, match=r"the mode component q .* must be a mode index in 0\.\.1"):
        simulate(two, np.array([0.0, q]), (0.0, 1.0), 1)
    assert simulate(two, np.array([0.0, 1.0]), (0.0, 1.0), 1).x[-1, 0] == pytest.approx(-1.0)
