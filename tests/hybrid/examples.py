"""Small hybrid systems with known solutions, shared by the tests."""

from __future__ import annotations

import math

import numpy as np

from hybrid import Edge, Everywhere, HybridAutomaton, HybridSystem, Inequalities, Mode, Nowhere

GRAVITY = 9.81


def bouncing_ball(restitution: float = 0.8) -> HybridSystem:
    """Height and velocity; bounce at the ground when falling."""
    return HybridSystem(
        flow_map=lambda x: np.array([x[1], -GRAVITY]),
        jump_map=lambda x: np.array([x[0], -restitution * x[1]]),
        flow_set=Inequalities(lambda x: x[0]),
        jump_set=Inequalities(lambda x: np.array([-x[0], -x[1]])),
        state_names=("height", "velocity"),
    )


def ball_in_a_box(ceiling: float, restitution: float) -> HybridSystem:
    """A bouncing ball between the floor and a ceiling at ``ceiling``: ``C = [0, ceiling]``,
    D the floor while falling or the ceiling while rising."""
    return HybridSystem(
        lambda x: np.array([x[1], -GRAVITY]),
        lambda x: np.array([x[0], -restitution * x[1]]),
        Inequalities(lambda x: np.array([x[0], ceiling - x[0]])),
        Inequalities(lambda x: np.array([-x[0], -x[1]]))
        | Inequalities(lambda x: np.array([x[0] - ceiling, x[1]])),
    )


def ball_jump_times(n: int, restitution: float = 0.8, height: float = 1.0) -> np.ndarray:
    """The first ``n`` bounce times of a ball dropped at rest from ``height``."""
    t = [math.sqrt(2.0 * height / GRAVITY)]
    v = math.sqrt(2.0 * GRAVITY * height)
    for k in range(1, n):
        t.append(t[-1] + 2.0 * restitution**k * v / GRAVITY)
    return np.array(t)


def timer(period: float) -> HybridSystem:
    """A timer that resets to 0 on reaching ``period`` (C and D share the boundary)."""
    return HybridSystem(
        flow_map=lambda x: np.ones(1),
        jump_map=lambda x: np.zeros(1),
        flow_set=Inequalities(lambda x: period - x[0]),
        jump_set=Inequalities(lambda x: x[0] - period),
        state_names=("tau",),
    )


def sampled_integrator(period: float, gain: float) -> HybridSystem:
    """z' = u with u = -gain z sampled every ``period`` (state z, u, timer):
    z(kT) = (1 - gain T)^k z(0) exactly."""
    return HybridSystem(
        flow_map=lambda x: np.array([x[1], 0.0, 1.0]),
        jump_map=lambda x: np.array([x[0], -gain * x[0], 0.0]),
        flow_set=Inequalities(lambda x: period - x[2]),
        jump_set=Inequalities(lambda x: x[2] - period),
        state_names=("z", "u", "tau"),
    )


def escaping_flow() -> HybridSystem:
    """x' = 1 in C = {x <= 1}; D empty: leaves C ∪ D at t = 1 - x0."""
    return HybridSystem(
        flow_map=lambda x: np.ones(1),
        jump_map=lambda x: x,
        flow_set=Inequalities(lambda x: 1.0 - x[0]),
        jump_set=Nowhere(),
    )


def overlap_system() -> HybridSystem:
    """C = everywhere, D = {x >= 0}: every state with x >= 0 is in C ∩ D.
    Flow x' = 1, jump x+ = x - 1."""
    return HybridSystem(
        flow_map=lambda x: np.ones(1),
        jump_map=lambda x: x - 1.0,
        flow_set=Everywhere(),
        jump_set=Inequalities(lambda x: x[0]),
    )


def three_modes() -> HybridAutomaton:
    """State (level, timer). rise: level' = 1 until level 2; hold: level' = 0 until the timer
    reads 3, then the timer is reset; fall: level' = -2 until level 0, then both reset."""
    return HybridAutomaton(
        modes=[
            Mode("rise", lambda x: np.array([1.0, 1.0]), Inequalities(lambda x: 2.0 - x[0])),
            Mode("hold", lambda x: np.array([0.0, 1.0]), Inequalities(lambda x: 3.0 - x[1])),
            Mode("fall", lambda x: np.array([-2.0, 1.0]), Inequalities(lambda x: x[0])),
        ],
        edges=[
            Edge("rise", "hold", Inequalities(lambda x: x[0] - 2.0)),
            Edge(
                "hold", "fall", Inequalities(lambda x: x[1] - 3.0), lambda x: np.array([x[0], 0.0])
            ),
            Edge("fall", "rise", Inequalities(lambda x: -x[0]), lambda x: np.zeros(2)),
        ],
        state_names=["level", "timer"],
    )
