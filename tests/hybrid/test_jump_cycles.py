"""Rule R9: jumps at one instant that return to a state visited there end the solution
with ``INSTANT_JUMP_CYCLE``, not ``J_REACHED_END_OF_JSPAN``.

Regression (issue: a formation's collision flags toggled ten times at one instant
until ``j_span`` ran out): a flag raised on ``{z >= 1}`` and dropped on ``{z <= 1}``,
both closed, ping-pongs at ``z = 1``. Under jump priority the exact solution from
``(z, flag) = (1, 0)`` jumps to ``(1, 1)`` and back for ever at ``t = 0``; under flow
priority it flows (the flag raised once, on leaving ``{z <= 1}``).
"""

from __future__ import annotations

import numpy as np
import pytest

from hybrid import (
    Edge,
    Everywhere,
    HybridAutomaton,
    HybridSubsystem,
    HybridSystem,
    Inequalities,
    Mode,
    TerminationCause,
    interconnect,
    simulate,
)

RAISE = lambda x: np.array([x[0] - 1.0, 0.5 - x[1]])  # noqa: E731  z >= 1, flag down
DROP = lambda x: np.array([1.0 - x[0], x[1] - 0.5])  # noqa: E731  z <= 1, flag up
TOGGLE = lambda x: np.array([x[0], 1.0 - x[1]])  # noqa: E731
STAY = lambda x: np.array([1.0 - x[0], 0.5 - x[1]])  # noqa: E731  z <= 1, flag down
FLY = lambda x: np.array([x[0] - 1.0, x[1] - 0.5])  # noqa: E731  z >= 1, flag up


def _flags() -> HybridSystem:
    """``z' = 1`` with a flag raised on ``{z >= 1}``, dropped on ``{z <= 1}``."""
    return HybridSystem(
        lambda x: np.array([1.0, 0.0]),
        TOGGLE,
        Inequalities(STAY) | Inequalities(FLY),
        Inequalities(RAISE) | Inequalities(DROP),
        state_names=("z", "flag"),
    )


def test_a_ping_pong_at_a_shared_closed_boundary_is_an_instant_cycle():
    arc = simulate(_flags(), [1.0, 0.0], (0.0, 2.0), 10)
    assert arc.termination_cause is TerminationCause.INSTANT_JUMP_CYCLE
    # two jumps at t = 0 close the cycle: (1, 0) -> (1, 1) -> (1, 0)
    np.testing.assert_array_equal(arc.jump_times, [0.0, 0.0])
    np.testing.assert_array_equal(arc.x[:, 1], [0.0, 1.0, 0.0])
    for text in ("t=0.0", "z=1.0, flag=0.0", "first reached at j=0", "`jump_set`", "hysteresis"):
        assert text in arc.message


def test_the_same_system_reached_by_a_flow_cycles_at_the_crossing():
    """From ``z = 0`` the flow reaches ``z = 1`` at ``t = 1``, located with ``z`` a hair
    past 1 or exactly 1; either way it must not run to ``j_span``."""
    arc = simulate(_flags(), [0.0, 0.0], (0.0, 2.0), 10)
    assert arc.termination_cause is not TerminationCause.J_REACHED_END_OF_JSPAN
    assert arc.jump_times[0] == pytest.approx(1.0, abs=1e-9)


def test_under_flow_priority_the_flag_is_raised_once_and_the_solution_flows():
    arc = simulate(_flags(), [1.0, 0.0], (0.0, 2.0), 10, priority="flow")
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    assert arc.n_jumps == 1 and arc.x_final[1] == 1.0


def test_an_automaton_ping_pong_names_the_mode_state():
    automaton = HybridAutomaton(
        modes=[
            Mode("off", lambda x: np.ones(1), Inequalities(lambda x: 1.0 - x[0])),
            Mode("on", lambda x: np.ones(1), Inequalities(lambda x: x[0] - 1.0)),
        ],
        edges=[
            Edge("off", "on", Inequalities(lambda x: x[0] - 1.0)),
            Edge("on", "off", Inequalities(lambda x: 1.0 - x[0])),
        ],
        state_names=["z"],
    )
    arc = simulate(automaton, automaton.initial_state("off", [1.0]), (0.0, 1.0), 50)
    assert arc.termination_cause is TerminationCause.INSTANT_JUMP_CYCLE
    assert automaton.mode_sequence(arc) == ("off", "on", "off")
    assert "z=1.0, q=0.0" in arc.message


def test_a_composite_ping_pong_is_found_although_its_counters_advance():
    flag = HybridSubsystem(
        lambda x: np.array([1.0, 0.0]),
        TOGGLE,
        Inequalities(STAY) | Inequalities(FLY),
        Inequalities(RAISE) | Inequalities(DROP),
        name="flag",
        states=("z", "up"),
        initial=[1.0, 0.0],
    )
    pair = interconnect([flag])
    arc = simulate(pair, pair.initial_state(), (0.0, 1.0), 50)
    assert arc.termination_cause is TerminationCause.INSTANT_JUMP_CYCLE
    assert arc.n_jumps == 2
    assert "flag.j" in arc.message  # the counter of the subsystem that jumped


def test_distinct_jumps_at_one_instant_are_not_a_cycle():
    """A countdown jumps 3.5 -> 2.5 -> 1.5 -> 0.5 at t = 0, then flows: four distinct
    states at one instant."""
    countdown = HybridSystem(
        lambda x: -np.ones(1),
        lambda x: x - 1.0,
        Everywhere(),
        Inequalities(lambda x: x[0] - 1.0),
    )
    arc = simulate(countdown, [3.5], (0.0, 1.0), 10)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    np.testing.assert_array_equal(arc.jump_times, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(arc.x_final, [-0.5])


def test_jumps_that_keep_the_state_but_read_j_are_not_a_cycle():
    """``x+ = x`` on ``D = {j <= 2}``: three jumps at t = 0 to the same x, told apart by j."""
    system = HybridSystem(
        lambda x: np.zeros(1), lambda x: x, Everywhere(), Inequalities(lambda x, t, j: 2.0 - j)
    )
    arc = simulate(system, [0.0], (0.0, 1.0), 10)
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN
    assert arc.n_jumps == 3


def test_a_composite_whose_jump_map_reads_its_counter_is_not_a_cycle():
    counter = HybridSubsystem(
        lambda x: np.zeros(1),
        lambda x, u, t, j: x,
        Everywhere(),
        Everywhere(),
        name="c",
        states=("x",),
        initial=[0.0],
    )
    pair = interconnect([counter])
    arc = simulate(pair, pair.initial_state(), (0.0, 1.0), 5)
    assert arc.termination_cause is TerminationCause.J_REACHED_END_OF_JSPAN


def test_a_cycle_through_exits_located_a_rounding_error_late_is_still_one_instant():
    """Regression: C the point {1/8}, D = [0, 1/8], (p, v)+ = (1/8, -v), from (1/8, -2)
    under flow priority. Each exit from C is located a rounding error (7e-18 s) after
    its start; such a flow does not advance time (the Zeno rule's sense), so the two
    jumps back to the initial state are a cycle, as in exact arithmetic."""
    system = HybridSystem(
        lambda x: np.array([x[1], 0.0]),
        lambda x: np.array([0.125, -x[1]]),
        Inequalities(lambda x: np.array([x[0] - 0.125, 0.125 - x[0]])),
        Inequalities(lambda x: np.array([x[0], 0.125 - x[0]])),
    )
    arc = simulate(system, [0.125, -2.0], (0.0, 4.0), 8, priority="flow")
    assert arc.termination_cause is TerminationCause.INSTANT_JUMP_CYCLE
    assert arc.n_jumps == 2 and arc.t_final < 1e-15
