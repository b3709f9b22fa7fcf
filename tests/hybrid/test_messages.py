"""Messages that say what happened, where (t, j, x) and what to try.

Regressions: a NaN or inf from the jump map ended the solution with the right cause
and an empty ``message``; a short ``x0`` gave a raw IndexError from inside a map; a
jump map of the wrong shape gave no t or x; a NaN in a set gave x but no t.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybrid import (
    Everywhere,
    HybridSystem,
    Inequalities,
    Nowhere,
    SetValueError,
    TerminationCause,
    simulate,
)
from tests.hybrid.examples import bouncing_ball, timer


def _timer_jumping_to(value) -> HybridSystem:
    """A timer of period 0.5 whose jump map returns ``value``."""
    base = timer(0.5)
    return HybridSystem(base.flow_map, lambda x: value, base.flow_set, base.jump_set)


@pytest.mark.parametrize(
    ("value", "cause"),
    [(math.nan, TerminationCause.STATE_IS_NAN), (math.inf, TerminationCause.STATE_IS_INFINITE)],
)
def test_a_non_finite_jump_value_says_which_map_when_and_from_where(value, cause):
    arc = simulate(_timer_jumping_to(np.array([value])), [0.0], (0.0, 2.0), 10)
    assert arc.termination_cause is cause
    assert arc.message.startswith(f"the jump map (`jump_map`) returned [{value}] at t=0.5")
    assert "j=0, x=[0.5" in arc.message and "0/0" in arc.message


def test_a_jump_map_of_the_wrong_shape_says_where():
    match = r"`jump_map` returned shape \(3,\) at t=0\.5\d*, j=0, x=\[0\.5"
    with pytest.raises(ValueError, match=match):
        simulate(_timer_jumping_to(np.zeros(3)), [0.0], (0.0, 2.0), 10)


def test_a_flow_map_of_the_wrong_shape_says_where():
    system = HybridSystem(lambda x: np.ones(2), lambda x: x, Everywhere(), Nowhere())
    with pytest.raises(ValueError, match=r"`flow_map` returned shape \(2,\) at t=1\.0, j=0"):
        simulate(system, [0.0], (1.0, 2.0), 10)


def test_a_short_x0_is_refused_against_the_state_names():
    with pytest.raises(ValueError, match=r"`x0` has 1 components, but .* 2: height, velocity"):
        simulate(bouncing_ball(), [1.0], (0.0, 1.0), 10)


def test_a_short_x0_without_state_names_is_a_value_error_not_an_index_error():
    ball = bouncing_ball()
    unnamed = HybridSystem(ball.flow_map, ball.jump_map, ball.flow_set, ball.jump_set)
    with pytest.raises(ValueError, match=r"`x0` has 1 components.*t=0\.0, j=0.*IndexError"):
        simulate(unnamed, [1.0], (0.0, 1.0), 10)


def test_a_nan_in_a_set_says_when():
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: x,
        Inequalities(lambda x: math.nan if x[0] > 0.25 else 1.0),
        Nowhere(),
    )
    with pytest.raises(SetValueError, match=r"`flow_set`: .*returned nan at t=[\d.]+, j=0, x=\["):
        simulate(system, [0.0], (0.0, 1.0), 10)


def test_leaving_c_and_d_says_where():
    system = HybridSystem(
        lambda x: np.ones(1), lambda x: x, Inequalities(lambda x: 1.0 - x[0]), Nowhere()
    )
    arc = simulate(system, [0.0], (0.0, 2.0), 10)
    assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
    assert "at t=1.0" in arc.message and "neither in the flow set" in arc.message


def test_a_non_finite_flow_says_where_it_came_from():
    system = HybridSystem(
        lambda x: np.ones(1),
        lambda x: x,
        Everywhere(),
        Nowhere(),
        flow_solution=lambda x, t, j, dt: x + (math.nan if t + dt > 0.5 else dt),
    )
    arc = simulate(system, [0.0], (0.0, 1.0), 10, max_step=0.3)
    assert arc.termination_cause is TerminationCause.STATE_IS_NAN
    assert "the flow reached x=[nan] at t=0.6" in arc.message
    assert "t=0.3, j=0, x=[0.3]" in arc.message


def test_zeno_says_how_many_jumps_and_where():
    arc = simulate(bouncing_ball(0.5), [1.0, 0.0], (0.0, 10.0), 10_000)
    assert arc.termination_cause is TerminationCause.ZENO_SUSPECTED
    assert "100 jumps up to t=" in arc.message
