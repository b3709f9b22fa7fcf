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
  are discrete states switched exactly on the region boundaries. Run it with
  ``simulate(..., priority="flow")`` (the regions share their boundaries; see
  :func:`region_margins`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hybrid import HybridSystem, Inequalities, MemberStreams, SampledDataSystem
from models._validation import check_positive
from models.formation._control import follower_command
from models.formation._identify import FollowerView, follower_view
from models.formation._leaders import LeaderMotion
from models.formation._parameters import FollowerParameters
from models.formation._regions import (
    Region,
    crossed_region,
    region_margins,
    region_of,
    true_obstacle,
)
from models.formation._shapes import TRIANGLE, FormationShape
from models.formation._tracking import range_bearing, relative_position
from models.sensing import Sensing
from models.unicycle import unicycle_arc, unicycle_rates

__all__ = ["VIEW_NAMES", "FormationGroup"]

#: What each follower's controller holds between scans, per follower (``"f1.z"``, ...).
#: Distances are -1 where nothing was detected (the state stays finite).
VIEW_NAMES = (
    "z",
    "psi",
    "z_obs",
    "psi_obs",
    "z_col",
    "psi_col",
    "region",
    "found",
    "mistaken",
    "target_error",
)
_NONE = -1.0
_FAR = 1.0e6  # distance and front coordinate of "no obstacle" in the continuous model


def _none_to_nan(value):
    return np.where(value < 0.0, np.nan, value)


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
                f"leader must be a LeaderMotion or a SampledDataSystem, got "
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
            raise TypeError(f"shape must be a FormationShape, got {type(self.shape).__name__}")
        followers = self.followers
        if isinstance(followers, FollowerParameters):
            followers = (followers,) * self.shape.n_followers
        followers = tuple(followers)
        if len(followers) != self.shape.n_followers or not all(
            isinstance(p, FollowerParameters) for p in followers
        ):
            raise ValueError(
                f"followers must be one FollowerParameters or {self.shape.n_followers} of them, "
                f"got {self.followers!r}"
            )
        for p in followers:
            p.tracking(self.shape.z_d, 0.0)  # z_d > z_range, raised here rather than mid-run
        obstacles = np.asarray(self.obstacles, dtype=float).reshape(-1, 3)
        if not np.isfinite(obstacles).all() or (obstacles[:, 2] <= 0).any():
            raise ValueError(
                f"obstacles must be finite circles (cx, cy, r) with r > 0, got {obstacles.tolist()}"
            )
        set_ = object.__setattr__
        set_(self, "followers", followers)
        set_(self, "obstacles", obstacles)
        set_(self, "robot_radius", check_positive("robot_radius", self.robot_radius))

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
        p = np.asarray(poses, dtype=float)[..., :2]
        r = self.robot_radius
        gaps = np.linalg.norm(p[..., :, None, :] - p[..., None, :, :], axis=-1) - 2 * r
        n = p.shape[-2]
        gaps = np.where(np.eye(n, dtype=bool), np.inf, gaps).min(axis=(-2, -1))
        if len(self.obstacles):
            c = self.obstacles
            to_obstacles = np.linalg.norm(p[..., :, None, :] - c[:, :2], axis=-1) - c[:, 2] - r
            gaps = np.minimum(gaps, to_obstacles.min(axis=(-2, -1)))
        return gaps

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
        robots = np.concatenate(
            [others, np.full((*others.shape[:-1], 1), self.robot_radius)], axis=-1
        )
        obstacles = np.broadcast_to(self.obstacles, (*poses.shape[:-2], *self.obstacles.shape))
        circles = np.concatenate([obstacles, robots], axis=-2)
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
        sensing = Sensing(model="perfect") if sensing is None else sensing
        if not isinstance(sensing, Sensing):
            raise TypeError(f"sensing must be a Sensing, got {type(sensing).__name__}")
        period = check_positive("period", period)
        every = 1.0 / (sensing.lidar.rate * period)
        if abs(every - round(every)) > 1e-9 or round(every) < 1:
            raise ValueError(
                f"the LiDAR's period 1/{sensing.lidar.rate:g} s must be a whole number of "
                f"controller periods (period={period!r})"
            )
        every = round(every)
        leader = self.leader
        sampled = isinstance(leader, SampledDataSystem)
        if sampled and not math.isclose(leader.period, period):
            raise ValueError(
                f"the leader's period {leader.period!r} differs from the group's period={period!r}"
            )
        n, m, nv = self.n_leader, self.shape.n_followers, len(VIEW_NAMES)
        ncl = leader.n_controller if sampled else 0
        nul = leader.n_input if sampled else 0

        def split_u(u):
            return u[..., :nul], u[..., nul:].reshape(*u.shape[:-1], m, 2)

        def follower_rates(xp, u):
            poses = xp[..., n:].reshape(*xp.shape[:-1], m, 3)
            uf = split_u(u)[1]
            return unicycle_rates(poses, uf[..., 0], uf[..., 1]).reshape(*xp.shape[:-1], 3 * m)

        def plant_flow(xp, u, t):
            ul = split_u(u)[0]
            lead = (
                leader.plant_flow(xp[..., :n], ul, t) if sampled else leader.rates(xp[..., :n], t)
            )
            return np.concatenate([np.asarray(lead, float), follower_rates(xp, u)], axis=-1)

        plant_solution = None
        if leader.plant_solution is not None if sampled else (n == 0 or leader.solution):

            def plant_solution(xp, u, t, dt):
                ul, uf = split_u(u)
                poses = xp[..., n:].reshape(*xp.shape[:-1], m, 3)
                moved = unicycle_arc(poses, uf[..., 0], uf[..., 1], dt)
                xl = xp[..., :n]
                lead = (
                    leader.plant_solution(xl, ul, t, dt) if sampled else leader.advance(xl, t, dt)
                )
                return np.concatenate([lead, moved.reshape(*xp.shape[:-1], 3 * m)], axis=-1)

        def scan(xp, t):
            views = self.observe(self.robot_poses(xp, t), sensing, rng=rng)
            rows = []
            for v in views:
                rows.append(
                    [
                        v.z,
                        v.psi,
                        v.z_obs,
                        v.psi_obs,
                        v.z_col,
                        v.psi_col,
                        region_of(v.z_obs, v.psi_obs, self.followers[len(rows)]),
                        v.found,
                        v.mistaken,
                        v.target_error,
                    ]
                )
            held = np.stack([np.stack(np.broadcast_arrays(*r), axis=-1) for r in rows], axis=-2)
            held = held.astype(float)
            held[..., (1, 3, 5)] = np.nan_to_num(held[..., (1, 3, 5)])  # angles of nothing: 0
            return np.where(np.isnan(held), _NONE, held)

        def controller(xc, xp, t, k):
            xcl, held = xc[..., :ncl], xc[..., ncl:].reshape(*xc.shape[:-1], m, nv)
            if sampled:
                xcl, ul = leader.controller(xcl, leader.measure(xp[..., :n], t), t, k)
                xcl, ul = np.asarray(xcl, float), np.asarray(ul, float)
            else:
                ul = np.zeros((*xp.shape[:-1], 0))
            if k % every == 0:
                held = scan(xp, t)
            u = np.empty((*held.shape[:-1], 2))
            for i in range(m):
                h = held[..., i, :]
                p = self.followers[i]
                v, w = follower_command(
                    _none_to_nan(h[..., 0]),
                    h[..., 1],
                    h[..., 6].astype(int),
                    h[..., 3],
                    (h[..., 4] >= 0) & (h[..., 4] <= p.z_col_safe),
                    h[..., 5],
                    self.shape.z_d,
                    self.shape.bearings[i],
                    p,
                )
                u[..., i, 0], u[..., i, 1] = v, w
            batch = held.shape[:-2]
            xc_next = np.concatenate(
                [np.broadcast_to(xcl, (*batch, ncl)), held.reshape(*batch, m * nv)], axis=-1
            )
            u_next = np.concatenate(
                [np.broadcast_to(ul, (*batch, nul)), u.reshape(*batch, 2 * m)], axis=-1
            )
            return xc_next, u_next

        def alive(xp, t):
            return self.contact_clearance(self.robot_poses(xp, t))

        prefixes = [f"f{i}" for i in range(1, m + 1)]
        if sampled:  # the leader's (xp, xc, u, tau) names
            lead_names = leader.state_names
            lead_plant, lead_controller = lead_names[:n], lead_names[n : n + ncl]
            lead_input = lead_names[n + ncl : n + ncl + nul]
        else:
            lead_plant, lead_controller, lead_input = leader.state_names, (), ()
        return SampledDataSystem(
            plant_flow=plant_flow,
            controller=controller,
            period=period,
            n_plant=n + 3 * m,
            n_controller=ncl + nv * m,
            n_input=nul + 2 * m,
            plant_solution=plant_solution,
            alive=alive if stop_on_contact else None,
            plant_names=(*lead_plant, *(f"{f}.{c}" for f in prefixes for c in ("x", "y", "theta"))),
            controller_names=(
                *lead_controller,
                *(f"{f}.{c}" for f in prefixes for c in VIEW_NAMES),
            ),
            input_names=(*lead_input, *(f"{f}.{c}" for f in prefixes for c in ("v", "omega"))),
        )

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
        views = np.full((*batch, self.shape.n_followers * len(VIEW_NAMES)), _NONE)
        xp0 = np.concatenate([xl, poses.reshape(*batch, -1)], axis=-1)
        return xp0, np.concatenate([xcl, views], axis=-1)

    def _initial_parts(self, follower_poses, leader_state):
        poses = np.asarray(follower_poses, dtype=float)
        m = self.shape.n_followers
        if poses.ndim < 2 or poses.shape[-2:] != (m, 3):
            raise ValueError(f"follower_poses must have shape (..., {m}, 3), got {poses.shape}")
        if leader_state is None:
            if isinstance(self.leader, SampledDataSystem) or self.leader.initial is None:
                raise ValueError("pass leader_state: the leader has no default initial state")
            leader_state = self.leader.initial
        xl = np.asarray(leader_state, dtype=float)
        if xl.shape[-1:] != (self.n_leader,):
            raise ValueError(f"leader_state must have shape (..., {self.n_leader}), got {xl.shape}")
        return np.broadcast_to(xl, (*poses.shape[:-2], self.n_leader)), poses

    # -- the continuous-time model -------------------------------------------------
    def _true_measurements(self, poses, follower: int):
        """Perfect sensing in continuous time: the true target, obstacle and other robot."""
        p = self.followers[follower - 1]
        pose = poses[..., follower, :]
        target = poses[..., self.shape.targets[follower - 1], :2]
        z, psi = range_bearing(relative_position(pose, target))
        z_obs, psi_obs, x_obs = true_obstacle(pose, self.obstacles, p)
        others = list(self.shape.non_targets(follower))
        if others:
            z_all, psi_all = range_bearing(
                relative_position(pose[..., None, :], poses[..., others, :2])
            )
            k = np.argmin(z_all, axis=-1)[..., None]
            z_col = np.take_along_axis(z_all, k, -1)[..., 0]
            psi_col = np.take_along_axis(psi_all, k, -1)[..., 0]
        else:
            z_col, psi_col = np.full(z.shape, _FAR), np.zeros(z.shape)
        return z, psi, z_obs, psi_obs, x_obs, z_col, psi_col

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
        flow leaves its region, i.e. exactly on Eq. (5-2.7)'s boundaries.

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
        if not isinstance(self.leader, LeaderMotion):
            raise TypeError(
                "the continuous model needs the leader as a LeaderMotion; a SampledDataSystem "
                "leader runs in zoh()"
            )
        leader, n, m = self.leader, self.n_leader, self.shape.n_followers
        q_at = n + 3 * m
        names = (
            *leader.state_names,
            *(f"f{i}.{c}" for i in range(1, m + 1) for c in ("x", "y", "theta")),
            *(f"f{i}.region" for i in range(1, m + 1)),
            *(f"f{i}.colliding" for i in range(1, m + 1)),
        )

        def modes(x):
            return x[q_at : q_at + m].round().astype(int), x[q_at + m :].round().astype(int)

        def measured(x, t):
            poses = self.robot_poses(x[:q_at], t)
            return poses, [self._true_measurements(poses, i) for i in range(1, m + 1)]

        def margins(x, t):
            regions, colliding = modes(x)
            _, seen = measured(x, t)
            out = []
            for i, (_, _, z_obs, _, x_obs, z_col, _) in enumerate(seen):
                p = self.followers[i]
                out.extend(region_margins(regions[i], z_obs, x_obs, p))
                col = p.z_col_safe + p.hysteresis - z_col if colliding[i] else z_col - p.z_col_safe
                out.append(col)
            return np.array(out, dtype=float)

        def flow_map(x, t):
            regions, colliding = modes(x)
            poses, seen = measured(x, t)
            rate = np.zeros_like(x)
            rate[:n] = leader.rates(x[:n], t)
            for i, (z, psi, _, psi_obs, _, _, psi_col) in enumerate(seen):
                v, w = follower_command(
                    z,
                    psi,
                    regions[i],
                    psi_obs,
                    bool(colliding[i]),
                    psi_col,
                    self.shape.z_d,
                    self.shape.bearings[i],
                    self.followers[i],
                )
                rate[n + 3 * i : n + 3 * i + 3] = unicycle_rates(poses[i + 1], float(v), float(w))
            return rate

        def jump_map(x, t):
            regions, colliding = modes(x)
            k = int(np.argmin(margins(x, t)))
            i, slot = divmod(k, 4)
            out = x.copy()
            if slot == 3:
                out[q_at + m + i] = 1.0 - colliding[i]
            else:
                x_obs = measured(x, t)[1][i][4]
                out[q_at + i] = float(crossed_region(Region(regions[i]), slot, float(x_obs)))
            return out

        return HybridSystem(
            flow_map=flow_map,
            jump_map=jump_map,
            flow_set=Inequalities(margins),
            jump_set=Inequalities(lambda x, t: np.array([-np.min(margins(x, t))])),
            state_names=names,
            discrete_states=range(q_at, q_at + 2 * m),
        )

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
        if poses.ndim != 2:
            raise ValueError(f"follower_poses must have shape (n_followers, 3), got {poses.shape}")
        x = np.concatenate([xl, poses.reshape(-1)])
        all_poses = self.robot_poses(x, t0)
        regions, colliding = [], []
        for i in range(1, self.shape.n_followers + 1):
            p = self.followers[i - 1]
            _, _, z_obs, psi_obs, _, z_col, _ = self._true_measurements(all_poses, i)
            regions.append(float(region_of(z_obs, psi_obs, p)))
            colliding.append(float(z_col <= p.z_col_safe))
        return np.concatenate([x, regions, colliding])
