"""Formation shapes of Fig. 5-6: who each follower tracks, at what distance and bearing."""

from __future__ import annotations

import math
from dataclasses import dataclass

from hybrid import validate

__all__ = ["SNAKE", "TRIANGLE", "FormationShape"]


@dataclass(frozen=True)
class FormationShape:
    """Where each follower keeps itself: target robot, distance ``z_d`` and bearing ``psi_d``.

    Robots are numbered ``0`` (the leader), ``1`` and ``2`` (the followers);
    follower ``i`` tracks robot ``targets[i - 1]`` at distance ``z_d`` and
    bearing ``bearings[i - 1]`` (Eq. 5-1.1), the bearing measured in the
    follower's frame counter-clockwise from its heading (Eq. 5-2.2b).

    Parameters
    ----------
    name : str
        Label for reports.
    z_d : float
        Desired distance to the target, > 0 [m].
    bearings : tuple of float
        Desired bearing ``psi_d`` of each follower, in ``(-pi, pi]`` [rad].
    targets : tuple of int
        The robot each follower tracks: the leader (0) or an earlier follower,
        so that every chain of targets ends at the leader.

    Examples
    --------
    >>> TRIANGLE.bearings, TRIANGLE.targets
    ((0.7853981633974483, -0.7853981633974483), (0, 0))
    >>> SNAKE.z_d, SNAKE.targets
    (1.25, (0, 1))
    """

    name: str
    z_d: float
    bearings: tuple[float, ...]
    targets: tuple[int, ...]

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"`name` must be a non-empty string, got {self.name!r}")
        object.__setattr__(self, "z_d", validate.positive("z_d", self.z_d))
        bearings = tuple(validate.finite("bearings[i]", b) for b in self.bearings)
        for b in bearings:
            if not -math.pi < b <= math.pi:
                raise ValueError(f"`bearings` must be in (-pi, pi], got {b!r}")
        targets = tuple(self.targets)
        if len(targets) != len(bearings) or not bearings:
            raise ValueError(
                f"bearings and targets need one entry per follower, got {len(bearings)} "
                f"bearings and {len(targets)} targets"
            )
        for i, target in enumerate(targets, start=1):
            if isinstance(target, bool) or not isinstance(target, int) or not 0 <= target < i:
                raise ValueError(
                    f"targets[{i - 1}] (follower {i}) must be the leader 0 or an earlier "
                    f"follower in 1..{i - 1}, got {target!r}"
                )
        object.__setattr__(self, "bearings", bearings)
        object.__setattr__(self, "targets", targets)

    @property
    def n_followers(self) -> int:
        """Number of followers."""
        return len(self.targets)

    def non_targets(self, follower: int) -> tuple[int, ...]:
        """The robots other than follower ``follower`` (1-based) and its target.

        These are the robots its collision avoidance keeps away from (Section 5-2-2).
        """
        target = self.targets[follower - 1]
        return tuple(r for r in range(self.n_followers + 1) if r not in (follower, target))


#: Fig. 5-6a, Tables C-1/C-3: both followers track the leader at ``z_d = 1.414`` m,
#: follower 1 at ``psi_d = pi/4`` (leader ahead to its left), follower 2 mirrored.
TRIANGLE = FormationShape(
    name="triangle", z_d=1.414, bearings=(math.pi / 4, -math.pi / 4), targets=(0, 0)
)

#: Fig. 5-6b, Tables C-2/C-4: a column, ``psi_d = 0`` and ``z_d = 1.25`` m; follower 2
#: tracks follower 1.
SNAKE = FormationShape(name="snake", z_d=1.25, bearings=(0.0, 0.0), targets=(0, 1))
