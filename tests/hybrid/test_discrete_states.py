"""Components constant during flows must not loosen the ODE tolerance on the others.

scipy's error norm is a root mean square over the state, in which a jump counter
or a mode counts as an exact zero; without compensation a system wrapped in a
composite or an automaton would take larger steps than the same flow alone.
"""

import numpy as np
import pytest

from hybrid import (
    Everywhere,
    HybridAutomaton,
    HybridSubsystem,
    HybridSystem,
    Mode,
    Nowhere,
    interconnect,
    simulate,
)


def _oscillator_flow(x):
    return np.array([x[1], -x[0] - 0.1 * x[1] * x[0] ** 2])  # Van der Pol-like, not linear


X0 = [2.0, 0.0]
SPAN = (0.0, 20.0)


def _alone():
    return simulate(
        HybridSystem(_oscillator_flow, lambda x: x, Everywhere(), Nowhere()), X0, SPAN, 0
    )


def test_a_composite_steps_like_its_one_flowing_subsystem():
    """The composite's state is [x1, x2, j]: with the counter compensated, the solver
    takes the steps it takes on [x1, x2] alone (to rounding in the error norm)."""
    lone = interconnect([HybridSubsystem(_oscillator_flow, name="osc", states=2, initial=X0)])
    composite = simulate(lone.system, lone.initial_state(), SPAN, 0)
    alone = _alone()
    assert len(composite) == len(alone)
    np.testing.assert_allclose(composite.t, alone.t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(composite.x[:, :2], alone.x, rtol=0, atol=1e-12)


def test_an_automaton_mode_does_not_loosen_the_tolerance():
    one_mode = HybridAutomaton([Mode("only", _oscillator_flow)], [])
    arc = simulate(one_mode.system, one_mode.initial_state(x=X0), SPAN, 0)
    alone = _alone()
    assert len(arc) == len(alone)
    np.testing.assert_allclose(arc.x[:, :2], alone.x, rtol=0, atol=1e-12)


def test_undeclared_constant_components_would_dilute_the_norm():
    """The effect being compensated is real: the same flow with two constant
    components left undeclared takes fewer steps."""
    padded = HybridSystem(
        lambda x: np.r_[_oscillator_flow(x[:2]), 0.0, 0.0], lambda x: x, Everywhere(), Nowhere()
    )
    declared = HybridSystem(
        padded.flow_map, padded.jump_map, Everywhere(), Nowhere(), discrete_states=(2, -1)
    )
    loose = simulate(padded, [*X0, 5.0, 7.0], SPAN, 0)
    exact = simulate(declared, [*X0, 5.0, 7.0], SPAN, 0)
    assert len(loose) < len(exact) == len(_alone())


def test_discrete_states_are_checked():
    with pytest.raises(TypeError, match="`discrete_states` must be integer indices"):
        HybridSystem(lambda x: x, lambda x: x, Everywhere(), Nowhere(), discrete_states=(0.5,))
    system = HybridSystem(
        lambda x: 0 * x, lambda x: x, Everywhere(), Nowhere(), discrete_states=[3]
    )
    with pytest.raises(ValueError, match="names component 3, but the state has 2"):
        simulate(system, [1.0, 2.0], (0.0, 1.0), 0)
