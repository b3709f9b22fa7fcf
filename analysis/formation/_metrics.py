"""Metrics of a formation run (Section 5-4): ISE, clearances, leader-lost events, outcomes.

Per follower, from ground truth (the poses, as the thesis computes the ISE
from odometry):

* ISE of Eq. (5-4.1), ``int (psi_d - psi)^2 + (z_d - z)^2 dt`` with ``z, psi``
  the true distance and bearing of its target (the angle error wrapped to
  ``(-pi, pi]``), by the trapezoidal rule over the samples;
* the minimum clearance between its body and the obstacle's surface;

from its held views (what its LiDAR gave it):

* leader-lost events (it saw no robot it could take for its target) and
  leader-mistaken events (it tracked another robot, Fig. 5-7b), with their
  total durations;
* time in each region of Eq. (5-2.7) (``FREE`` is outside all of them).

Per run: the minimum centre-to-centre distance between robots, the leader's
time to the source (Section 3-3's 0.1 m) and an outcome per robot:
``collided`` (its body touched another robot's), ``crashed`` (touched the
obstacle), for a follower ``lost`` (at the end it saw no target or tracked the
wrong robot), else the leader ``reached`` or ``timeout`` and a follower
``reached`` (the leader reached the source and it still tracked it) or ``timeout``.
The run's outcome is the first of ``collided``, ``crashed``, ``lost`` any
robot has, else the leader's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import cumulative_trapezoid

from analysis.formation._runs import FormationRun
from analysis.metrics import time_to_source
from models.formation import Region, range_bearing, relative_position

__all__ = ["FollowerMetrics", "RunMetrics", "formation_metrics", "ise_history", "true_tracking"]

_SEVERITY = ("collided", "crashed", "lost")


def true_tracking(run: FormationRun, follower: int) -> tuple[np.ndarray, np.ndarray]:
    """True distance and bearing ``(z, psi)`` of follower ``follower``'s target (Eq. 5-2.2).

    Parameters
    ----------
    run : FormationRun
    follower : int
        1-based.

    Returns
    -------
    z, psi : ndarray, shape (K,)
    """
    target = run.group.shape.targets[follower - 1]
    rel = relative_position(run.poses[:, follower, :], run.poses[:, target, :2])
    return range_bearing(rel)


def ise_history(run: FormationRun, follower: int) -> np.ndarray:
    """ISE of Eq. (5-4.1) from ``t[0]`` to each sample, from ground truth.

    Parameters
    ----------
    run : FormationRun
    follower : int
        1-based.

    Returns
    -------
    ndarray, shape (K,)
        Non-decreasing, 0 at the start.

    Examples
    --------
    >>> from analysis.formation import formation_preset, run_formation
    >>> run = run_formation(formation_preset("figC-2").replace(t_final=1.0))
    >>> ise = ise_history(run, 1)
    >>> bool(ise[0] == 0.0 and (np.diff(ise) >= 0).all())
    True
    """
    z, psi = true_tracking(run, follower)
    psi_d = run.group.shape.bearings[follower - 1]
    e_psi = np.angle(np.exp(1j * (psi_d - psi)))
    integrand = e_psi**2 + (run.group.shape.z_d - z) ** 2
    return cumulative_trapezoid(integrand, run.t, initial=0.0)


def _edges(flag: np.ndarray) -> int:
    """Number of times ``flag`` becomes true (a true first sample counts)."""
    flag = np.asarray(flag, dtype=bool)
    return int(flag[:1].sum() + (flag[1:] & ~flag[:-1]).sum())


def _obstacle_gaps(run: FormationRun) -> np.ndarray:
    """Body-to-obstacle-surface gap of every robot, shape (K, n_robots) (inf: no obstacle)."""
    c = run.group.obstacles
    if not len(c):
        return np.full(run.poses.shape[:2], np.inf)
    d = np.linalg.norm(run.poses[:, :, None, :2] - c[:, :2], axis=-1) - c[:, 2]
    return d.min(axis=-1) - run.group.robot_radius


def _centre_distances(run: FormationRun) -> np.ndarray:
    """Distance from each robot's centre to the nearest other robot's, shape (K, n_robots)."""
    p = run.poses[:, :, :2]
    d = np.linalg.norm(p[:, :, None, :] - p[:, None, :, :], axis=-1)
    n = p.shape[1]
    return np.where(np.eye(n, dtype=bool), np.inf, d).min(axis=-1)


@dataclass(frozen=True)
class FollowerMetrics:
    """One follower's metrics (see the module docstring)."""

    follower: int
    outcome: str
    ise: float
    min_obstacle_clearance: float | None
    leader_lost_events: int
    leader_lost_time: float
    leader_mistaken_events: int
    leader_mistaken_time: float
    region_time: dict[str, float]

    def record(self) -> dict:
        """As a ``metrics.json`` record."""
        return dict(vars(self))


@dataclass(frozen=True)
class RunMetrics:
    """One run's metrics: per robot outcomes, the leader's arrival, per follower metrics."""

    outcome: str
    robot_outcomes: tuple[str, ...]
    leader_time_to_source: float | None
    leader_min_obstacle_clearance: float | None
    min_inter_robot_distance: float
    followers: tuple[FollowerMetrics, ...]

    @property
    def collisions(self) -> tuple[str, ...]:
        """Robots that touched the obstacle or another robot (``"leader"``, ``"follower 1"``)."""
        names = ("leader", *(f"follower {f.follower}" for f in self.followers))
        return tuple(
            n for n, o in zip(names, self.robot_outcomes, strict=True) if o in _SEVERITY[:2]
        )


def formation_metrics(run: FormationRun) -> RunMetrics:
    """Every metric of the module docstring for one run.

    Parameters
    ----------
    run : FormationRun

    Returns
    -------
    RunMetrics

    Examples
    --------
    >>> from analysis.formation import formation_preset, run_formation
    >>> m = formation_metrics(run_formation(formation_preset("fig6-1").replace(t_final=2.0)))
    >>> m.outcome, m.robot_outcomes, m.leader_time_to_source
    ('timeout', ('timeout', 'timeout', 'timeout'), None)
    """
    period = run.group.leader.period
    gaps = _obstacle_gaps(run)
    near = _centre_distances(run)
    touching_robot = (near - 2 * run.group.robot_radius <= 0).any(axis=0)
    crashed = (gaps <= 0).any(axis=0)
    arrival = time_to_source(run.t, run.poses[:, 0, :2], run.preset.source)
    leader = "collided" if touching_robot[0] else "crashed" if crashed[0] else None
    leader = leader or ("reached" if arrival is not None else "timeout")
    found, mistaken, region = run.view("found"), run.view("mistaken"), run.view("region")
    followers, outcomes = [], [leader]
    for i in range(run.group.shape.n_followers):
        lost = found[:, i] < 1
        wrong = (mistaken[:, i] > 0) & ~lost
        if touching_robot[i + 1]:
            outcome = "collided"
        elif crashed[i + 1]:
            outcome = "crashed"
        elif len(lost) and (lost[-1] or wrong[-1]):
            outcome = "lost"
        else:
            outcome = "reached" if leader == "reached" else "timeout"
        outcomes.append(outcome)
        followers.append(
            FollowerMetrics(
                follower=i + 1,
                outcome=outcome,
                ise=float(ise_history(run, i + 1)[-1]),
                min_obstacle_clearance=_finite(gaps[:, i + 1].min()),
                leader_lost_events=_edges(lost),
                leader_lost_time=float(lost.sum() * period),
                leader_mistaken_events=_edges(wrong),
                leader_mistaken_time=float(wrong.sum() * period),
                region_time={
                    r.name: float((np.rint(region[:, i]) == r.value).sum() * period) for r in Region
                },
            )
        )
    worst = [o for o in _SEVERITY if o in outcomes]
    return RunMetrics(
        outcome=worst[0] if worst else leader,
        robot_outcomes=tuple(outcomes),
        leader_time_to_source=arrival,
        leader_min_obstacle_clearance=_finite(gaps[:, 0].min()),
        min_inter_robot_distance=float(near.min()),
        followers=tuple(followers),
    )


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None
