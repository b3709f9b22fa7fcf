"""A leader and its followers (Chapter 5) as one system: at 40 Hz on LiDAR, or in continuous time.

Robots are numbered ``0`` (leader), ``1``, ``2`` (followers), as in
:class:`FormationShape`. Two models of the same group:

* :meth:`FormationGroup.zoh`, the thesis's implementation (Section 5-3): each
  follower runs its own controller every ``period`` (40 Hz) on the objects its
  own LiDAR detected at the latest scan (10 Hz for the RPLIDAR A2), without
  communication: it classifies them, designates its target, and applies
  Algorithm 2 and collision avoidance. A :class:`~hybrid.SampledDataSystem`
  for :func:`~hybrid.simulate_ensemble` (a batch of groups) and
  :func:`~hybrid.simulate` (through its ``hybrid_system``).
* :meth:`FormationGroup.continuous`, perfect sensing in continuous time: each
  follower knows its target, and its region of Eq. (5-2.7) and collision flag
  are discrete states switched exactly on the region boundaries (the way back
  across a boundary is open: :func:`~models.formation.exit_width`), under
  either priority.
"""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hybrid import HybridSystem, MemberStreams, SampledDataSystem, validate
from models._operands import minimum, sqrt
from models.formation._continuous import continuous_initial_state, continuous_system
from models.formation._identify import FollowerView, follower_view
from models.formation._leaders import LeaderMotion
from models.formation._parameters import FollowerParameters
from models.formation._shapes import TRIANGLE, FormationShape
from models.formation._tracking import relative_position
from models.formation._zoh import NONE, VIEW_NAMES, zoh_system
from models.sensing import Sensing

__all__ = ["FormationGroup"]


def _distance(a, b):
    """``|a - b|`` of two points ``(x, y)`` as ``numpy.linalg.norm`` forms it."""
    dx, dy = a[0] - b[0], a[1] - b[1]
    return sqrt(dx * dx + dy * dy)


class _MemberNormals:
    """``standard_normal(shape)`` for a batch of ``members`` drawn from per-member streams.

    The sensing models draw arrays whose leading axis is the batch; each member's
    values come from its own stream of the :class:`~hybrid.MemberStreams`, one
    value per member per draw, so they do not depend on the batch around it.
    """

    def __init__(self, streams: MemberStreams, members: int) -> None:
        self.streams, self.members = streams, members

    def standard_normal(self, shape) -> np.ndarray:
        shape = tuple(shape)
        per_member = math.prod(shape) // self.members
        draws = [self.streams.normal(size=self.members) for _ in range(per_member)]
        return np.reshape(np.stack(draws, axis=-1), shape)


@dataclass(frozen=True, eq=False)
class FormationGroup:
    """A leader, two followers and the obstacles (world circles) of one scenario.

    Parameters
    ----------
    leader : LeaderMotion or SampledDataSystem
        The leader's given motion, or a leader running its own controller at
        the group's period (its plant state starts with its pose ``(x, y,
        theta)``; it sees only its own plant state).
    shape : FormationShape
        Targets, distance and bearings (default :data:`TRIANGLE`).
    followers : FollowerParameters or tuple of FollowerParameters
        One for both followers, or one each.
    obstacles : array_like, shape (n_obstacles, 3)
        World circles ``(cx, cy, r)`` (default none).
    robot_radius : float
        Radius of the circle a robot shows to the others' LiDARs and of its
        body in contact tests [m] (default 0.155: the ROSbot's 200 x 235 mm
        footprint, Section 2-3).

    Examples
    --------
    The thesis's start (Appendix D) behind a leader driving straight to the source:

    >>> from models.formation import straight_line_leader
    >>> theta = -3 * math.pi / 4
    >>> group = FormationGroup(straight_line_leader((6.0, 6.0, theta), 0.1))
    >>> poses = [[6.0, 6 + math.sqrt(2), theta], [6 + math.sqrt(2), 6.0, theta]]
    >>> x0 = group.continuous_initial_state(poses)
    >>> x0.shape
    (13,)
    """

    leader: LeaderMotion | SampledDataSystem
    shape: FormationShape = TRIANGLE
    followers: FollowerParameters | tuple[FollowerParameters, ...] = field(
        default_factory=FollowerParameters
    )
    obstacles: Any = ()
    robot_radius: float = 0.155

    def __post_init__(self) -> None:
        if not isinstance(self.leader, (LeaderMotion, SampledDataSystem)):
            raise TypeError(
                f"`leader` must be a LeaderMotion or a SampledDataSystem, got "
                f"{type(self.leader).__name__}"
            )
        if isinstance(self.leader, SampledDataSystem) and (
            self.leader.n_plant < 3 or self.leader.n_parameters
        ):
            raise ValueError(
                "a SampledDataSystem leader needs its pose as its first 3 plant states and no "
                f"per-member parameters, got n_plant={self.leader.n_plant}, "
                f"n_parameters={self.leader.n_parameters}"
            )
        if not isinstance(self.shape, FormationShape):
            raise TypeError(f"`shape` must be a FormationShape, got {type(self.shape).__name__}")
        followers = self.followers
        if isinstance(followers, FollowerParameters):
            followers = (followers,) * self.shape.n_followers
        followers = tuple(followers)
        if len(followers) != self.shape.n_followers or not all(
            isinstance(p, FollowerParameters) for p in followers
        ):
            raise ValueError(
                f"`followers` must be one FollowerParameters or {self.shape.n_followers} of them, "
                f"got {self.followers!r}"
            )
        for p in followers:
            p.tracking(self.shape.z_d, 0.0)  # z_d > z_range, raised here rather than mid-run
        obstacles = np.asarray(self.obstacles, dtype=float).reshape(-1, 3)
        if not np.isfinite(obstacles).all() or (obstacles[:, 2] <= 0).any():
            raise ValueError(
                "`obstacles` must be finite circles (cx, cy, r) with r > 0, "
                f"got {obstacles.tolist()}"
            )
        set_ = object.__setattr__
        set_(self, "followers", followers)
        set_(self, "obstacles", obstacles)
        set_(self, "robot_radius", validate.positive("robot_radius", self.robot_radius))

    # -- layout -------------------------------------------------------------------
    @property
    def n_leader(self) -> int:
        """Dimension of the leader's (plant) state."""
        if isinstance(self.leader, SampledDataSystem):
            return self.leader.n_plant
        return self.leader.n_states

    def leader_pose(self, xl, t) -> np.ndarray:
        """The leader's world pose ``(..., 3)`` from its state ``xl`` at time ``t``."""
        xl = np.asarray(xl, dtype=float)
        if isinstance(self.leader, SampledDataSystem):
            return xl[..., :3]
        pose = np.asarray(self.leader.pose(xl, t), dtype=float)
        return np.broadcast_to(pose, (*xl.shape[:-1], 3))

    def robot_poses(self, state, t) -> np.ndarray:
        """All robots' poses ``(..., 1 + n_followers, 3)`` from ``(xl, follower poses, ...)``."""
        state = np.asarray(state, dtype=float)
        n, m = self.n_leader, self.shape.n_followers
        followers = state[..., n : n + 3 * m].reshape(*state.shape[:-1], m, 3)
        leader = self.leader_pose(state[..., :n], t)[..., None, :]
        return np.concatenate([leader, followers], axis=-2)

    def contact_clearance(self, poses) -> np.ndarray:
        """Smallest gap between robot bodies, and between a body and an obstacle [m].

        Parameters
        ----------
        poses : array_like, shape (..., n_robots, 3)
            From :meth:`robot_poses`.

        Returns
        -------
        ndarray, shape (...)
            Negative when two bodies, or a body and an obstacle, overlap.
        """
        p = np.asarray(poses, dtype=float)
        batch, n = p.shape[:-2], p.shape[-2]
        if math.prod(batch) == 1:  # one group: its numbers as floats (models._operands)
            centres = [(x, y) for x, y, _ in p.reshape(n, 3).tolist()]
        else:
            centres = [(p[..., i, 0], p[..., i, 1]) for i in range(n)]
        r = self.robot_radius
        gaps = [_distance(a, b) - 2 * r for a, b in itertools.combinations(centres, 2)]
        gaps += [
            _distance(a, (cx, cy)) - cr - r
            for a in centres
            for cx, cy, cr in self.obstacles.tolist()
        ]
        return np.broadcast_to(functools.reduce(minimum, gaps, np.inf), batch).copy()

    # -- what the followers see ------------------------------------------------------
    def scene(self, poses, follower: int) -> tuple[np.ndarray, np.ndarray]:
        """The world circles follower ``follower`` can detect, and the truth for its view.

        Parameters
        ----------
        poses : array_like, shape (..., n_robots, 3)
            All robots' poses.
        follower : int
            1-based follower index.

        Returns
        -------
        circles : ndarray, shape (..., n_obstacles + n_robots - 1, 3)
            The obstacles, then the other robots (its target first).
        truth : ndarray, shape (..., n_robots - 1, 2)
            The other robots' centres in its frame, its target first (for
            :func:`follower_view`).
        """
        poses = np.asarray(poses, dtype=float)
        order = (self.shape.targets[follower - 1], *self.shape.non_targets(follower))
        others = poses[..., order, :2]
        n_obstacles = len(self.obstacles)
        circles = np.empty((*poses.shape[:-2], n_obstacles + len(order), 3))
        circles[..., :n_obstacles, :] = self.obstacles
        circles[..., n_obstacles:, :2] = others
        circles[..., n_obstacles:, 2] = self.robot_radius
        truth = relative_position(poses[..., follower, None, :], others)
        return circles, truth

    def observe(self, poses, sensing: Sensing, *, rng=None) -> list[FollowerView]:
        """Each follower's view of the scene through its own LiDAR (Section 5-3).

        Parameters
        ----------
        poses : array_like, shape (..., n_robots, 3)
            All robots' poses.
        sensing : Sensing
            How detections are produced (ray casting, analytic, perfect).
        rng : numpy.random.Generator or MemberStreams, optional
            LiDAR range noise; from :class:`~hybrid.MemberStreams`, each
            member of the batch (the leading axes of ``poses``) draws from its
            own stream.

        Returns
        -------
        list of FollowerView
            One per follower.
        """
        poses = np.asarray(poses, dtype=float)
        if isinstance(rng, MemberStreams):
            rng = _MemberNormals(rng, math.prod(poses.shape[:-2]))
        views = []
        for i in range(1, self.shape.n_followers + 1):
            circles, truth = self.scene(poses, i)
            detections = sensing.detect(poses[..., i, :], circles, rng=rng)
            params = self.followers[i - 1]
            views.append(
                follower_view(
                    detections,
                    self.shape.z_d,
                    self.shape.bearings[i - 1],
                    params,
                    truth=truth,
                )
            )
        return views

    # -- the 40 Hz implementation ----------------------------------------------------
    def zoh(
        self,
        sensing: Sensing | None = None,
        *,
        period: float = 0.025,
        rng: np.random.Generator | MemberStreams | None = None,
        stop_on_contact: bool = True,
    ) -> SampledDataSystem:
        """The group at the thesis's 40 Hz: each follower on its own LiDAR (Section 5-3).

        Plant ``(leader, f1.x, f1.y, f1.theta, f2.x, ...)``; controller: the
        leader's (if it has one), then per follower the values of
        :data:`VIEW_NAMES` from its latest scan (``"f1.z"``, ...); input: the
        leader's, then ``(f1.v, f1.omega, f2.v, f2.omega)``. At every sample a
        follower applies :func:`follower_command` to its held view; at every
        ``1 / (rate period)``-th sample (every 4th for 10 Hz at 40 Hz) it scans.
        The held views carry the diagnostics a run reports (``f1.found``: a
        target was seen; ``f1.mistaken``, ``f1.target_error``: Fig. 5-7b;
        ``f1.region``: Algorithm 2's branch); pass ``observe`` to
        :func:`~hybrid.simulate_ensemble` to record them at every sample.

        Parameters
        ----------
        sensing : Sensing, optional
            The followers' sensing (default ``Sensing(model="perfect")``); its
            LiDAR's ``rate`` sets the scan instants.
        period : float
            Controller period [s] (0.025: 40 Hz, Section 3-2).
        rng : numpy.random.Generator or MemberStreams, optional
            Range noise of the scans (none without it). With
            :class:`~hybrid.MemberStreams`, pass the same object to
            :func:`~hybrid.simulate_ensemble` as ``streams``: each group's noise
            then depends only on the seed and its index in the batch.
        stop_on_contact : bool
            Stop a member when two bodies or a body and an obstacle touch
            (``alive`` is :meth:`contact_clearance`).

        Returns
        -------
        SampledDataSystem
            Start it from :meth:`zoh_initial_state`.

        Examples
        --------
        >>> from hybrid import simulate_ensemble
        >>> from models.formation import straight_line_leader
        >>> theta = -3 * math.pi / 4
        >>> group = FormationGroup(straight_line_leader((6.0, 6.0, theta), 0.1))
        >>> poses = [[6.0, 6 + math.sqrt(2), theta], [6 + math.sqrt(2), 6.0, theta]]
        >>> xp0, xc0 = group.zoh_initial_state(poses)
        >>> run = simulate_ensemble(group.zoh(), xp0[None], xc0[None], n_samples=400)
        >>> run.plant_final.shape
        (1, 9)
        """
        return zoh_system(self, sensing, period=period, rng=rng, stop_on_contact=stop_on_contact)

    def zoh_initial_state(
        self, follower_poses, leader_state=None, leader_controller=None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Initial plant and controller states of :meth:`zoh` (the first scan is at sample 0).

        Parameters
        ----------
        follower_poses : array_like, shape (..., n_followers, 3)
            The followers' initial poses.
        leader_state : array_like, shape (..., n_leader), optional
            The leader's initial (plant) state; default its ``initial``.
        leader_controller : array_like, shape (..., n_controller), optional
            A sampled leader's initial controller state (default zeros).

        Returns
        -------
        xp0, xc0 : ndarray
        """
        xl, poses = self._initial_parts(follower_poses, leader_state)
        batch = poses.shape[:-2]
        ncl = self.leader.n_controller if isinstance(self.leader, SampledDataSystem) else 0
        xcl = np.zeros((*batch, ncl)) if leader_controller is None else leader_controller
        xcl = np.broadcast_to(np.asarray(xcl, float), (*batch, ncl))
        views = np.full((*batch, self.shape.n_followers * len(VIEW_NAMES)), NONE)
        xp0 = np.concatenate([xl, poses.reshape(*batch, -1)], axis=-1)
        return xp0, np.concatenate([xcl, views], axis=-1)

    def _initial_parts(self, follower_poses, leader_state):
        poses = np.asarray(follower_poses, dtype=float)
        m = self.shape.n_followers
        if poses.ndim < 2 or poses.shape[-2:] != (m, 3):
            raise ValueError(f"`follower_poses` must have shape (..., {m}, 3), got {poses.shape}")
        if leader_state is None:
            if isinstance(self.leader, SampledDataSystem) or self.leader.initial is None:
                raise ValueError("pass leader_state: the leader has no default initial state")
            leader_state = self.leader.initial
        xl = np.asarray(leader_state, dtype=float)
        if xl.shape[-1:] != (self.n_leader,):
            raise ValueError(
                f"`leader_state` must have shape (..., {self.n_leader}), got {xl.shape}"
            )
        return np.broadcast_to(xl, (*poses.shape[:-2], self.n_leader)), poses

    # -- the continuous-time model -------------------------------------------------
    def continuous(self) -> HybridSystem:
        """The group in continuous time with perfect sensing; run with ``priority="flow"``.

        State ``(leader, f1.x, f1.y, f1.theta, f2..., f1.region, f2.region,
        f1.colliding, f2.colliding)``: each follower's :class:`Region` and
        collision flag (another robot within ``z_col_safe``) are discrete
        states. ``C`` is the set where every follower is in its region and on
        its side of ``z_col_safe`` (the margins of :func:`region_margins`,
        root-found by the solver); a jump switches the follower and boundary
        whose margin is lowest to the region beyond it (``D`` is where some
        margin is <= 0). Under flow priority a switch happens where the
        flow leaves its region, i.e. exactly on Eq. (5-2.7)'s boundaries. The
        region entered holds its boundary and is left :func:`exit_width`
        beyond it, so a switch is never undone at the same instant, under
        jump priority either.

        Returns
        -------
        HybridSystem
            Start it from :meth:`continuous_initial_state`.

        Examples
        --------
        >>> from hybrid import simulate
        >>> from models.formation import straight_line_leader
        >>> theta = -3 * math.pi / 4
        >>> group = FormationGroup(straight_line_leader((6.0, 6.0, theta), 0.1))
        >>> poses = [[6.0, 6 + math.sqrt(2), theta], [6 + math.sqrt(2), 6.0, theta]]
        >>> arc = simulate(group.continuous(), group.continuous_initial_state(poses), (0, 5), 10,
        ...                priority="flow")
        >>> arc.termination_cause.name
        'T_REACHED_END_OF_TSPAN'
        """
        return continuous_system(self)

    def continuous_initial_state(self, follower_poses, leader_state=None, t0: float = 0.0):
        """The state of :meth:`continuous` at ``t0``: poses, regions and collision flags.

        Parameters
        ----------
        follower_poses : array_like, shape (n_followers, 3)
            The followers' poses.
        leader_state : array_like, shape (n_leader,), optional
            Default the leader's ``initial``.
        t0 : float
            Initial time (the leader's pose may depend on it).

        Returns
        -------
        ndarray
        """
        xl, poses = self._initial_parts(follower_poses, leader_state)
        return continuous_initial_state(self, xl, poses, t0)
