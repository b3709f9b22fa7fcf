"""A leader whose motion is given: a function of time, or a plant flowing on its own.

A leader that runs its own 40 Hz controller (the HAF source seeker of
Chapter 4) is a :class:`~hybrid.SampledDataSystem` instead, passed to
:meth:`FormationGroup.zoh` directly.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hybrid import validate
from models.unicycle import unicycle_arc, unicycle_rates

__all__ = ["LeaderMotion", "straight_line_leader"]


@dataclass(frozen=True)
class LeaderMotion:
    """The leader's motion: its pose ``pose(xl, t)`` from a state ``xl`` with ``xl' = flow(xl, t)``.

    Parameters
    ----------
    pose : callable
        ``(xl, t) -> (..., 3)``: the world pose ``(x, y, theta)``; it must
        broadcast over leading batch axes of ``xl`` (shape ``(..., n_states)``).
    n_states : int
        Dimension of ``xl`` (0: the pose is a function of time only).
    flow : callable, optional
        ``(xl, t) -> xl'``, batched like ``pose``; required when ``n_states > 0``.
    state_names : sequence of str, optional
        Names of the components of ``xl``.
    initial : sequence of float, optional
        A default initial state (length ``n_states``), used when a group's
        initial state is built without one.
    solution : callable, optional
        ``(xl, t, dt) -> xl(t + dt)``: the flow in closed form, batched; lets
        the 40 Hz group move every robot exactly (else it integrates by RK4).

    Examples
    --------
    >>> circle = LeaderMotion(lambda xl, t: np.array([np.cos(t), np.sin(t), t + np.pi / 2]))
    >>> circle.pose(np.zeros(0), 0.0).round(3).tolist()
    [1.0, 0.0, 1.571]
    """

    pose: Callable[..., Any]
    n_states: int = 0
    flow: Callable[..., Any] | None = None
    state_names: Sequence[str] | None = None
    initial: Sequence[float] | None = None
    solution: Callable[..., Any] | None = None

    def __post_init__(self) -> None:
        if not callable(self.pose):
            raise TypeError(f"`pose` must be callable, got {self.pose!r}")
        n = self.n_states
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise ValueError(f"`n_states` must be an integer >= 0, got {n!r}")
        if n > 0 and not callable(self.flow):
            raise ValueError(f"n_states is {n} > 0: pass the leader's flow(xl, t)")
        names = (
            tuple(f"leader{i}" for i in range(n))
            if self.state_names is None
            else tuple(self.state_names)
        )
        if len(names) != n:
            raise ValueError(f"state_names has {len(names)} names for n_states={n}")
        object.__setattr__(self, "state_names", names)
        initial = () if self.initial is None and n == 0 else self.initial
        if initial is not None:
            initial = tuple(validate.finite(f"initial[{i}]", v) for i, v in enumerate(initial))
            if len(initial) != n:
                raise ValueError(f"initial has {len(initial)} values for n_states={n}")
        object.__setattr__(self, "initial", initial)

    def advance(self, xl, t, dt):
        """``xl(t + dt)`` by :attr:`solution` (``xl`` itself for a leader without state)."""
        if self.n_states == 0:
            return np.asarray(xl, dtype=float)
        return np.asarray(self.solution(xl, t, dt), dtype=float)

    def rates(self, xl, t):
        """``xl'`` (zeros of shape ``(..., 0)`` for a leader without state)."""
        if self.n_states == 0:
            return np.zeros((*np.shape(xl)[:-1], 0))
        return np.asarray(self.flow(xl, t), dtype=float)


def straight_line_leader(start: Sequence[float], speed: float) -> LeaderMotion:
    """A leader driving straight at constant ``speed`` from pose ``start``.

    A unicycle (Eq. 3-1.2) with ``v = speed`` and ``omega = 0``: state
    ``(x, y, theta)``, which is also its pose.

    Parameters
    ----------
    start : sequence of 3 floats
        Initial pose ``(x, y, theta)``: the leader's default initial state.
    speed : float
        Forward speed, >= 0 [m/s].

    Returns
    -------
    LeaderMotion

    Examples
    --------
    >>> leader = straight_line_leader((6.0, 6.0, -3 * np.pi / 4), 0.1)
    >>> leader.rates(np.array([6.0, 6.0, -3 * np.pi / 4]), 0.0).round(4).tolist()
    [-0.0707, -0.0707, 0.0]
    """
    if len(start) != 3:
        raise ValueError(f"`start` must be a pose (x, y, theta), got {start!r}")
    speed = validate.nonnegative("speed", speed)
    return LeaderMotion(
        pose=lambda xl, t: np.asarray(xl, dtype=float),
        n_states=3,
        flow=lambda xl, t: unicycle_rates(xl, speed, 0.0),
        state_names=("leader.x", "leader.y", "leader.theta"),
        initial=start,
        solution=lambda xl, t, dt: unicycle_arc(xl, speed, 0.0, dt),
    )
