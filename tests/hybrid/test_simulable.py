"""One shape for "can be simulated": simulate takes every kind of system as it is."""

import numpy as np
import pytest

from hybrid import (
    Edge,
    HybridAutomaton,
    HybridSubsystem,
    HybridSystem,
    Inequalities,
    Mode,
    SampledDataSystem,
    as_hybrid_system,
    interconnect,
    simulate,
)
from models.bouncing_ball import BouncingBall
from tests.hybrid.examples import ball_jump_times, timer


def _thermostat():
    heat = Mode("heat", lambda x: np.array([2.0]), Inequalities(lambda x: 22.0 - x[0]))
    cool = Mode("cool", lambda x: np.array([-1.0]), Inequalities(lambda x: x[0] - 18.0))
    return HybridAutomaton(
        [heat, cool],
        [
            Edge("heat", "cool", Inequalities(lambda x: x[0] - 22.0)),
            Edge("cool", "heat", Inequalities(lambda x: 18.0 - x[0])),
        ],
    )


def _two_balls():
    def ball(name, h0):
        return HybridSubsystem(
            lambda x: np.array([x[1], -9.81]),
            lambda x: np.array([0.0, -0.8 * x[1]]),
            Inequalities(lambda x: x[0]),
            Inequalities(lambda x: np.array([-x[0], -x[1]])),
            name=name,
            states=("h", "v"),
            initial=[h0, 0.0],
        )

    return interconnect([ball("a", 1.0), ball("b", 2.0)])


def _sampled_integrator():
    # z' = u, u = -2 z sampled every 0.1 s: z(kT) = 0.8^k exactly (closed-form flow)
    return SampledDataSystem(
        plant_flow=lambda xp, u, t: u,
        controller=lambda xc, y, t, k: (xc, -2.0 * y),
        period=0.1,
        n_plant=1,
        n_controller=0,
        n_input=1,
        plant_solution=lambda xp, u, t, dt: xp + dt * u,
    )


def test_a_hybrid_system_is_simulated_as_it_is():
    arc = simulate(timer(0.25), [0.0], (0.0, 1.1), 10)
    np.testing.assert_allclose(arc.jump_times, [0.25, 0.5, 0.75, 1.0], atol=1e-11)


def test_an_automaton_is_simulated_as_it_is():
    automaton = _thermostat()
    x0 = automaton.initial_state("heat", [20.0])
    arc = simulate(automaton, x0, (0.0, 10.0), 10)
    np.testing.assert_allclose(arc.jump_times, [1.0, 5.0, 7.0], atol=1e-9)
    compiled = simulate(automaton.system, x0, (0.0, 10.0), 10)
    np.testing.assert_array_equal(arc.x, compiled.x)


def test_a_composite_is_simulated_as_it_is():
    pair = _two_balls()
    arc = simulate(pair, pair.initial_state(), (0.0, 2.0), 20, rtol=1e-10, atol=1e-12)
    arcs = pair.split(arc)
    np.testing.assert_allclose(arcs["a"].jump_times, ball_jump_times(3), atol=1e-8)
    np.testing.assert_allclose(arcs["b"].jump_times, ball_jump_times(2, height=2.0), atol=1e-8)


def test_a_sampled_data_system_is_simulated_as_it_is():
    loop = _sampled_integrator()
    arc = simulate(loop, loop.initial_state([1.0], []), (0.0, 1.0 - 1e-9), 100)
    xp = loop.split(arc.x[arc.jump_indices])[0][:, 0]
    np.testing.assert_allclose(xp, 0.8 ** np.arange(len(xp)), rtol=1e-12)
    assert len(xp) == 10


def test_a_model_class_joins_through_the_protocol():
    ball = BouncingBall()
    arc = simulate(ball, ball.initial_state(), (0.0, 3.0), 5, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(arc.jump_times, ball.jump_times(arc.n_jumps), atol=1e-8)


def test_as_hybrid_system_returns_the_compiled_system():
    automaton, pair, loop = _thermostat(), _two_balls(), _sampled_integrator()
    assert as_hybrid_system(automaton) is automaton.system
    assert as_hybrid_system(pair) is pair.system
    assert isinstance(as_hybrid_system(loop), HybridSystem)
    system = timer(1.0)
    assert as_hybrid_system(system) is system


def test_what_cannot_be_simulated_is_named():
    with pytest.raises(TypeError, match=r"`system` must be a HybridSystem or have a __hybrid"):
        simulate(lambda x: x, [0.0], (0, 1), 1)

    class Liar:
        def __hybrid_system__(self):
            return "not a system"

    with pytest.raises(TypeError, match=r"__hybrid_system__\(\) must return a HybridSystem, got"):
        simulate(Liar(), [0.0], (0, 1), 1)
