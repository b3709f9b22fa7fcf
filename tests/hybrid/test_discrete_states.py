"""Components constant during flows (``discrete_states``) are held, not integrated.

The solver integrates the other components only, so a jump counter, a mode or a
held input neither costs it work nor enters its error norm (a root mean square,
in which such a component would count as an exact zero and loosen the tolerance
on the others): a padded system takes, to the bit, the steps of the unpadded one.
"""

import numpy as np
import pytest

from hybrid import (
    Everywhere,
    HybridAutomaton,
    HybridSubsystem,
    HybridSystem,
    Inequalities,
    Mode,
    Nowhere,
    interconnect,
    simulate,
)


def _oscillator_flow(x):
    return np.array([x[1], -x[0] - 0.1 * x[1] * x[0] ** 2])  # Van der Pol-like, not linear


X0 = [2.0, 0.0]
SPAN = (0.0, 20.0)


def _alone(**kwargs):
    return simulate(
        HybridSystem(_oscillator_flow, lambda x: x, Everywhere(), Nowhere()), X0, SPAN, 0, **kwargs
    )


def _padded_flow(x):
    """The oscillator in components 0 and 2, a constant in component 1."""
    x1, x2 = _oscillator_flow(x[[0, 2]])
    return np.array([x1, 0.0, x2])


def _assert_same_arc(arc, alone, columns):
    assert len(arc) == len(alone)
    np.testing.assert_array_equal(arc.t, alone.t)
    np.testing.assert_array_equal(arc.x[:, columns], alone.x)


def test_a_composite_steps_like_its_one_flowing_subsystem():
    lone = interconnect([HybridSubsystem(_oscillator_flow, name="osc", states=2, initial=X0)])
    composite = simulate(lone, lone.initial_state(), SPAN, 0)
    _assert_same_arc(composite, _alone(), [0, 1])
    np.testing.assert_array_equal(composite.x[:, 2], 0.0)


def test_an_automaton_mode_is_held_not_integrated():
    one_mode = HybridAutomaton([Mode("only", _oscillator_flow)], [])
    arc = simulate(one_mode, one_mode.initial_state(x=X0), SPAN, 0)
    _assert_same_arc(arc, _alone(), [0, 1])


@pytest.mark.parametrize("dense_output", [False, True])
def test_a_held_component_between_continuous_ones_is_held_at_its_value(dense_output):
    system = HybridSystem(_padded_flow, lambda x: x, Everywhere(), Nowhere(), discrete_states=[1])
    arc = simulate(system, [X0[0], 7.5, X0[1]], SPAN, 0, dense_output=dense_output)
    _assert_same_arc(arc, _alone(), [0, 2])
    np.testing.assert_array_equal(arc.x[:, 1], 7.5)
    if dense_output:  # the interpolants give the whole state, the held component included
        t = 0.5 * (arc.t[3] + arc.t[4])
        np.testing.assert_allclose(
            arc.interpolate(t, 0)[[0, 2]],
            _alone(dense_output=True).interpolate(t, 0),
            rtol=0,
            atol=0,
        )
        assert arc.interpolate(t, 0)[1] == 7.5


def test_a_supplied_continuous_flow_gives_the_arc_of_the_generic_one():
    """``continuous_flow`` is only a faster spelling: the held component is read from
    the state the flow starts at (here it scales the oscillator's time)."""

    def flow(x):
        return np.r_[x[2] * _oscillator_flow(x[:2]), 0.0]

    def continuous_flow(x, j):
        scale = x[2]
        return lambda t, y: scale * _oscillator_flow(y)

    generic = HybridSystem(flow, lambda x: x, Everywhere(), Nowhere(), discrete_states=[-1])
    supplied = HybridSystem(
        flow,
        lambda x: x,
        Everywhere(),
        Nowhere(),
        discrete_states=[-1],
        continuous_flow=continuous_flow,
    )
    a, b = (simulate(s, [*X0, 0.5], SPAN, 0) for s in (generic, supplied))
    _assert_same_arc(a, b.select([0, 1]), [0, 1])
    assert a.x[-1, 2] == 0.5


def test_a_system_with_no_continuous_component_rests_between_jumps():
    """Only a counter, and a jump set in time: the state stays put while time flows."""
    clock = HybridSystem(
        lambda x: np.zeros(1),
        lambda x: x + 1.0,
        Everywhere(),
        Inequalities(lambda x, t: t - x[0]),  # jump once t reaches the count
        discrete_states=[0],
    )
    arc = simulate(clock, [1.0], (0.0, 3.5), 10)
    np.testing.assert_allclose(arc.jump_times, [1.0, 2.0, 3.0], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(arc.x[-1], [4.0])


def test_undeclared_constant_components_would_dilute_the_norm():
    """What holding them avoids: the same flow with a constant component left
    undeclared takes fewer steps (its zero error enters the RMS norm)."""
    padded = HybridSystem(_padded_flow, lambda x: x, Everywhere(), Nowhere())
    assert len(simulate(padded, [X0[0], 5.0, X0[1]], SPAN, 0)) < len(_alone())


def test_discrete_states_are_checked():
    with pytest.raises(TypeError, match="`discrete_states` must be integer indices"):
        HybridSystem(lambda x: x, lambda x: x, Everywhere(), Nowhere(), discrete_states=(0.5,))
    system = HybridSystem(
        lambda x: 0 * x, lambda x: x, Everywhere(), Nowhere(), discrete_states=[3]
    )
    with pytest.raises(ValueError, match="names component 3, but the state has 2"):
        simulate(system, [1.0, 2.0], (0.0, 1.0), 0)


def test_a_discrete_component_that_flows_is_reported_before_integrating():
    moving = HybridSystem(
        lambda x: np.array([1.0, 0.25]),
        lambda x: x,
        Everywhere(),
        Nowhere(),
        state_names=("position", "mode"),
        discrete_states=[1],
    )
    with pytest.raises(ValueError, match=r"component 1 \('mode'\).*rate 0.25 at t=0.0"):
        simulate(moving, [0.0, 1.0], (0.0, 1.0), 0)


def test_continuous_flow_is_checked():
    with pytest.raises(TypeError, match="`continuous_flow` must be callable"):
        HybridSystem(lambda x: x, lambda x: x, Everywhere(), Nowhere(), continuous_flow=3)
    wrong = HybridSystem(
        lambda x: np.zeros(3),
        lambda x: x,
        Everywhere(),
        Nowhere(),
        discrete_states=[-1],
        continuous_flow=lambda x, j: lambda y, t: np.zeros(3),
    )
    with pytest.raises(ValueError, match=r"`continuous_flow` returned shape \(3,\)"):
        simulate(wrong, [0.0, 0.0, 1.0], (0.0, 1.0), 0)


def test_a_continuous_flow_that_disagrees_with_the_flow_map_is_reported():
    inconsistent = HybridSystem(
        lambda x: np.array([1.0, 0.0]),
        lambda x: x,
        Everywhere(),
        Nowhere(),
        discrete_states=[-1],
        continuous_flow=lambda x, j: lambda t, y: np.array([2.0]),
    )
    with pytest.raises(ValueError, match=r"`continuous_flow` gives \[2\.\] at t=0.0.*\[1\.\]"):
        simulate(inconsistent, [0.0, 1.0], (0.0, 1.0), 0)
