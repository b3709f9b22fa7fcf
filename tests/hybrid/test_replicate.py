"""Replicated pure-flow systems against their copies integrated one by one."""

import numpy as np
import pytest

from hybrid import Everywhere, HybridSystem, Nowhere, replicate, simulate, split_replicas
from tests.hybrid.examples import bouncing_ball


def _oscillator() -> HybridSystem:
    """x'' = -x with the state last, so the flow map broadcasts over a batch."""
    return HybridSystem(
        flow_map=lambda x: np.stack([x[..., 1], -x[..., 0]], axis=-1),
        jump_map=lambda x: x,
        flow_set=Everywhere(),
        jump_set=Nowhere(),
        state_names=("q", "p"),
    )


def test_replicas_follow_the_analytic_solution_of_each_copy():
    x0 = np.array([[1.0, 0.0], [0.0, 2.0], [-0.5, 0.5]])
    arc = simulate(replicate(_oscillator(), 3), x0.ravel(), (0.0, 5.0), 0, rtol=1e-10, atol=1e-12)
    parts = split_replicas(arc, 3)
    for x, part in zip(x0, parts):
        t = part.t
        exact = np.stack(
            [x[0] * np.cos(t) + x[1] * np.sin(t), -x[0] * np.sin(t) + x[1] * np.cos(t)], axis=-1
        )
        np.testing.assert_allclose(part.x, exact, atol=1e-8)
        assert part.state_names == ("q", "p")
    assert arc.state_names[:3] == ("q[0]", "p[0]", "q[1]")


def test_replicas_keep_the_dense_interpolants():
    x0 = np.array([[1.0, 0.0], [0.0, 2.0]])
    arc = simulate(
        replicate(_oscillator(), 2),
        x0.ravel(),
        (0.0, 5.0),
        0,
        rtol=1e-10,
        atol=1e-12,
        dense_output=True,
    )
    second = split_replicas(arc, 2)[1]
    t = 0.5 * (second.t[3] + second.t[4])  # inside a solver step, not a sample
    np.testing.assert_allclose(second.interpolate(t), [2 * np.sin(t), 2 * np.cos(t)], atol=1e-8)
    assert len(second.refine(4)) == 4 * len(second) - 3


def test_replicas_keep_their_discrete_states():
    held = HybridSystem(
        lambda x: np.stack([x[..., 1], -x[..., 0], 0 * x[..., 2]], axis=-1),
        lambda x: x,
        Everywhere(),
        Nowhere(),
        state_names=("q", "p", "gain"),
        discrete_states=(-1,),
    )
    assert replicate(held, 3).discrete_states == (2, 5, 8)
    unnamed = HybridSystem(
        held.flow_map, held.jump_map, Everywhere(), Nowhere(), discrete_states=[2]
    )
    with pytest.raises(ValueError, match="needs state_names to be replicated"):
        replicate(unnamed, 2)


def test_a_flow_map_that_does_not_broadcast_is_reported():
    one_by_one = HybridSystem(
        lambda x: np.array([x[1], -x[0]]), lambda x: x, Everywhere(), Nowhere()
    )  # x[1] is a row of the batch, not a component
    with pytest.raises(ValueError, match=r"as rows of a \(3, 2\) array and must broadcast"):
        simulate(replicate(one_by_one, 3), np.ones(6), (0.0, 1.0), 0)


def test_only_pure_flows_replicate():
    with pytest.raises(ValueError, match="only a pure-flow system"):
        replicate(bouncing_ball(), 2)
    with pytest.raises(ValueError, match="n must be an integer >= 1, got 0"):
        replicate(_oscillator(), 0)
    arc = simulate(_oscillator(), [1.0, 0.0], (0.0, 1.0), 0)
    with pytest.raises(ValueError, match="does not split into 3 copies"):
        split_replicas(arc, 3)


def test_one_copy_is_the_system_itself():
    """replicate(s, 1) hands the flow map the one state, as simulate does: the same arc,
    to the bit, with the copy's names."""
    shapes = set()

    def flow(x):
        shapes.add(x.shape)
        return _oscillator().flow_map(x)

    system = HybridSystem(flow, lambda x: x, Everywhere(), Nowhere(), state_names=("q", "p"))
    one = simulate(replicate(system, 1), [1.0, 0.5], (0.0, 3.0), 0)
    alone = simulate(system, [1.0, 0.5], (0.0, 3.0), 0)
    assert shapes == {(2,)}
    np.testing.assert_array_equal(one.x, alone.x)
    assert one.state_names == ("q[0]", "p[0]")
