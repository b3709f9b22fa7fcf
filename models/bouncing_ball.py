"""The bouncing ball, HyEQ's first example: the default ``hybridkit run`` scenario."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hybrid import HybridSystem, Inequalities, validate

__all__ = ["BouncingBall"]


@dataclass(frozen=True)
class BouncingBall:
    """A ball under gravity bouncing on the ground with a coefficient of restitution.

    Flow ``(h, v)' = (v, -g)`` on ``C = {h >= 0}``; jump ``v+ = -e v`` on
    ``D = {h <= 0, v <= 0}``.

    Parameters
    ----------
    gravity : float
        ``g > 0`` in m/s^2.
    restitution : float
        ``e`` in ``[0, 1)``.
    height : float
        Initial height (released at rest), ``> 0``.
    """

    gravity: float = 9.81
    restitution: float = 0.8
    height: float = 1.0

    def __post_init__(self) -> None:
        validate.positive("gravity", self.gravity)
        validate.in_range("restitution", self.restitution, 0.0, 1.0, closed=(True, False))
        validate.positive("height", self.height)

    @property
    def system(self) -> HybridSystem:
        """``H = (C, f, D, g)`` of the ball, state ``(height, velocity)``."""
        g, e = self.gravity, self.restitution
        return HybridSystem(
            flow_map=lambda x: np.array([x[1], -g]),
            jump_map=lambda x: np.array([x[0], -e * x[1]]),
            flow_set=Inequalities(lambda x: x[0]),
            jump_set=Inequalities(lambda x: np.array([-x[0], -x[1]])),
            state_names=("height", "velocity"),
        )

    def __hybrid_system__(self) -> HybridSystem:
        """:attr:`system`, so that :func:`hybrid.simulate` takes the ball as it is."""
        return self.system

    def initial_state(self) -> np.ndarray:
        """``(height, 0)``: released at rest."""
        return np.array([self.height, 0.0])

    def jump_times(self, n: int) -> np.ndarray:
        """The first ``n`` bounce times, analytically: ``t_1 = sqrt(2h/g)``, then
        ``t_{k+1} - t_k = 2 e^k sqrt(2 g h) / g``."""
        v0 = math.sqrt(2.0 * self.gravity * self.height)
        gaps = 2.0 * self.restitution ** np.arange(1, n) * v0 / self.gravity
        first = math.sqrt(2.0 * self.height / self.gravity)
        return first + np.concatenate(([0.0], np.cumsum(gaps)))

    @property
    def zeno_time(self) -> float:
        """The accumulation point of the bounce times, ``sqrt(2h/g)(1+e)/(1-e)``."""
        e = self.restitution
        return math.sqrt(2.0 * self.height / self.gravity) * (1 + e) / (1 - e)
