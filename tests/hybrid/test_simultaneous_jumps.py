"""Simultaneous jumps at one instant: one ``boundary_tol`` rule for composites and automata.

Regression (issue: a jump set of measure zero dropped beside one that holds exactly):
a composite's subsystem whose jump set is the point ``{x = 1}``, crossed at the same
instant as another's half-line ``{x >= 1}``, jumped in 2 of 4 speeds; an automaton's
point guard listed before a half-line guard lost to it at ``v = 1`` and ``1/3``
(``x- = 1.0000000000000004``). The rule now: every subsystem within the default
``boundary_tol`` of its jump set jumps, and an automaton takes the first edge in
its order whose guard holds within it. The expected answers are analytic: both
thresholds are reached at ``t = 1 / v``.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hybrid import (
    Edge,
    Everywhere,
    HybridAutomaton,
    HybridSubsystem,
    Inequalities,
    Mode,
    interconnect,
    simulate,
)

SPEEDS = (1.0 / 3.0, 0.7, 1.0, 3.0)
METHODS = ("RK45", "RK23", "DOP853", "LSODA")


def _mover(name: str, speed: float, jump_set, flow_set=None) -> HybridSubsystem:
    """``x' = speed``, reset to 0 in ``jump_set``."""
    return HybridSubsystem(
        lambda x: np.array([speed]),
        lambda x: np.zeros(1),
        Everywhere() if flow_set is None else flow_set,
        jump_set,
        name=name,
        states=("x",),
        initial=[0.0],
    )


def _half_line_and_point(speed_a, level_a, speed_b, level_b):
    """A with ``D = {x >= level_a}`` (and ``C = {x <= level_a}``), B with the point
    ``D = {x = level_b}`` inside ``C`` = everywhere."""
    a = _mover(
        "a",
        speed_a,
        Inequalities(lambda x: x[0] - level_a),
        Inequalities(lambda x: level_a - x[0]),
    )
    b = _mover("b", speed_b, Inequalities(lambda x: np.array([x[0] - level_b, level_b - x[0]])))
    return interconnect([a, b])


def _both_jump_once_at(pair, t_jump, priority, method):
    arc = simulate(
        pair, pair.initial_state(), (0.0, 1.5 * t_jump), 10, priority=priority, method=method
    )
    arcs = pair.split(arc)
    assert arc.n_jumps == 1, arc.jump_times
    assert arcs["a"].n_jumps == 1 and arcs["b"].n_jumps == 1
    np.testing.assert_allclose(arc.jump_times, [t_jump], rtol=1e-9)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("priority", ["jump", "flow"])
@pytest.mark.parametrize("speed", SPEEDS)
def test_a_point_jump_set_crossed_beside_a_half_line_jumps_too(speed, priority, method):
    _both_jump_once_at(_half_line_and_point(speed, 1.0, speed, 1.0), 1.0 / speed, priority, method)


def _two_guards(speed: float) -> HybridAutomaton:
    """From "run" (``x' = speed``): the point guard ``{x = 1}`` to "point", listed
    before the half-line guard ``{x >= 1}`` to "half"."""
    still = lambda x: np.zeros(1)  # noqa: E731
    return HybridAutomaton(
        modes=[
            Mode("run", lambda x: np.array([speed]), Inequalities(lambda x: 1.0 - x[0])),
            Mode("point", still),
            Mode("half", still),
        ],
        edges=[
            Edge("run", "point", Inequalities(lambda x: np.array([x[0] - 1.0, 1.0 - x[0]]))),
            Edge("run", "half", Inequalities(lambda x: x[0] - 1.0)),
        ],
    )


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("priority", ["jump", "flow"])
@pytest.mark.parametrize("speed", SPEEDS)
def test_an_automaton_takes_the_first_edge_whose_guard_holds_within_the_tolerance(
    speed, priority, method
):
    automaton = _two_guards(speed)
    arc = simulate(
        automaton, automaton.initial_state("run", [0.0]), (0.0, 2.0 / speed), 10,
        priority=priority, method=method,
    )  # fmt: skip
    assert automaton.mode_sequence(arc) == ("run", "point")
    np.testing.assert_allclose(arc.jump_times, [1.0 / speed], rtol=1e-9)


def test_a_half_line_listed_first_is_still_taken_first():
    """The edge order decides when both guards hold: the half-line first wins."""
    base = _two_guards(1.0)
    automaton = HybridAutomaton(modes=base.modes, edges=base.edges[::-1])
    arc = simulate(automaton, automaton.initial_state("run", [0.0]), (0.0, 2.0), 10)
    assert automaton.mode_sequence(arc) == ("run", "half")


@settings(max_examples=40, deadline=None)
@given(
    speed_a=st.floats(0.05, 20.0),
    speed_b=st.floats(0.05, 20.0),
    t_jump=st.floats(0.1, 10.0),
    priority=st.sampled_from(["jump", "flow"]),
    method=st.sampled_from(["RK45", "RK23", "DOP853"]),
)
def test_property_subsystems_crossed_at_one_instant_both_jump(
    speed_a, speed_b, t_jump, priority, method
):
    """Random pairs: A's half-line and B's point are reached at ``t_jump`` (each
    level is its speed times ``t_jump``, so the two crossings are a rounding error
    apart); both subsystems jump there, in one composite jump."""
    pair = _half_line_and_point(speed_a, speed_a * t_jump, speed_b, speed_b * t_jump)
    _both_jump_once_at(pair, t_jump, priority, method)
