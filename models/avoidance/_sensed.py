"""The obstacle a 40 Hz leader acts on: the latest LiDAR detection, held between scans.

Section 4-2-1: the LiDAR scans at its own rate (10 Hz), the extraction gives
each object's radius and position relative to the robot, and the avoidance
node uses the latest estimate at every one of its samples. A leader given a
:class:`~models.sensing.Sensing` keeps that estimate in three controller
states ``(obstacle_x, obstacle_y, obstacle_r)`` (world frame; all zero,
a radius of 0, while nothing is detected: states stay finite), refreshed at
every ``scan_every``-th sample from the detection whose surface is nearest the
robot; the law acts on it, and where
nothing is detected it acts as in free space (no barrier, mode 0).

Noise: :class:`hybrid.MemberStreams` draws one value per running member, so
the LiDAR's per-ray draws are taken one ray at a time (:class:`PerMember`);
a plain ``numpy.random.Generator`` is used as it is.

Tracking. With ``Sensing(tracking=CircleTracker(...))`` the law acts on the
Kalman track of the held detection instead (Section 4-2-1, the thesis's
pipeline: the obstacle_detector's tracker publishing on ``/obstacles`` at
100 Hz). The track ``(track_x, track_vx, track_y, track_vy, track_r)`` and its
covariance ``(track_Ppp, track_Ppv, track_Pvv, track_Prr)`` are nine further
controller states (radius 0: no track), so a run is a function of its seed
alone. At each controller sample the tracker takes every one of its ticks
(``tracking.dt`` apart, from ``t = 0``) that falls in ``(t_{k-1}, t_k]``, each
a predict and a correction with the latest scan, as the package does between
scans: 2 or 3 ticks per 40 Hz sample at 100 Hz. A tick before a scan in the
same sample is corrected with that scan (at most one controller period early).
"""

from __future__ import annotations

import math

import numpy as np

from hybrid import MemberStreams

from .._backends import compiled
from ..sensing import Sensing, TrackState, detections_to_world, nearest_detection

__all__ = [
    "OBSTACLE_NAMES",
    "TRACK_NAMES",
    "PerMember",
    "SensedObstacle",
    "held_obstacle",
    "scan_every",
    "tracker_ticks",
]

#: Controller states holding the latest detection.
OBSTACLE_NAMES = ("obstacle_x", "obstacle_y", "obstacle_r")
#: Controller states holding the Kalman track (with ``Sensing(tracking=...)``).
TRACK_NAMES = (
    *(f"track_{name}" for name in ("x", "vx", "y", "vy", "r")),
    *(f"track_{name}" for name in ("Ppp", "Ppv", "Pvv", "Prr")),
)
#: Where nothing is detected the laws evaluate their geometry on this stand-in
#: (offset from the robot) and then ignore it.
_FAR = 1.0e6


def scan_every(sensing: Sensing, period: float) -> int:
    """Controller samples per LiDAR scan: ``round(1 / (rate * period))``, at least 1.

    Examples
    --------
    >>> scan_every(Sensing(), 1 / 40)
    4
    """
    return max(1, round(1.0 / (sensing.lidar.rate * period)))


def tracker_ticks(k: int, period: float, dt: float) -> int:
    """Ticks of a tracker running every ``dt`` from ``t = 0`` in ``(t_{k-1}, t_k]``
    (``[0, 0]`` at ``k = 0``), ``t_k = k period``.

    Examples
    --------
    >>> [tracker_ticks(k, 0.025, 0.01) for k in range(5)]
    [1, 2, 3, 2, 3]
    """

    def upto(j):  # ticks in [0, t_j]
        return 0 if j < 0 else math.floor(j * period / dt + 1e-9) + 1

    return upto(k) - upto(k - 1)


class PerMember:
    """``standard_normal(shape)`` for a batch of ``n_members`` from one-per-member streams.

    Parameters
    ----------
    streams : MemberStreams
        Each member's next ``prod(shape) / n_members`` values, in one draw.
    n_members : int
        Members in the batch (the leading axes of ``shape``).
    """

    def __init__(self, streams: MemberStreams, n_members: int) -> None:
        self.streams = streams
        self.n_members = n_members

    def standard_normal(self, shape) -> np.ndarray:
        shape = tuple(int(n) for n in np.atleast_1d(shape))
        per_member = math.prod(shape) // self.n_members
        return self.streams.normal(size=(self.n_members, per_member)).reshape(shape)


class SensedObstacle:
    """Detection of the world's circles by a batch of robots, as the obstacle the laws use.

    Parameters
    ----------
    sensing : Sensing
        The sensing model (``"raycast"``, ``"analytic"`` or ``"perfect"``) and
        its tracker, if any.
    circles : array_like, shape (n_circles, 3)
        The world's circles ``(cx, cy, r)``.
    rng : numpy.random.Generator or MemberStreams, optional
        Range noise; exact scans without it.
    period : float
        The controller's period [s], > 0: it scans every :func:`scan_every`
        samples and tracks :func:`tracker_ticks` ticks per sample. Default
        1/40 s.

    Examples
    --------
    >>> sensed = SensedObstacle(Sensing(model="perfect"), [[3.0, 3.0, 0.5]])
    >>> sensed.detect(np.array([[6.0, 6.0, 0.0], [20.0, 3.0, 0.0]])).round(12).tolist()
    [[3.0, 3.0, 0.5], [0.0, 0.0, 0.0]]
    >>> sensed.names
    ('obstacle_x', 'obstacle_y', 'obstacle_r')
    """

    def __init__(self, sensing: Sensing, circles, rng=None, *, period: float = 0.025) -> None:
        if not isinstance(sensing, Sensing):
            raise TypeError(f"`sensing` must be a models.sensing.Sensing, got {sensing!r}")
        if not period > 0:
            raise ValueError(f"`period` must be > 0, got {period!r}")
        self.sensing = sensing
        self.circles = np.asarray(circles, dtype=float).reshape(-1, 3)
        self.rng = rng
        self.period = float(period)
        self.every = scan_every(sensing, self.period)
        self._tracked = (
            compiled("models.sensing._tracking_compiled", "tracked_memory")
            if sensing.backend == "numba"
            else _tracked
        )

    @property
    def names(self) -> tuple[str, ...]:
        """The controller states this model holds: the detection, then the track if any."""
        return OBSTACLE_NAMES + (() if self.sensing.tracking is None else TRACK_NAMES)

    def update(self, memory, pose, k: int):
        """One controller sample: scan if due, track, and the obstacle the law acts on.

        Parameters
        ----------
        memory : ndarray, shape (..., len(names))
            The states :attr:`names` after the previous sample (zeros at ``k = 0``).
        pose : ndarray, shape (..., 3)
            The robots' poses.
        k : int
            The sample's index.

        Returns
        -------
        memory : ndarray, shape (..., len(names))
        obstacle : (center, radius, detected)
            As :func:`held_obstacle`: the held detection, or its track.

        Examples
        --------
        >>> from models.sensing import CircleTracker
        >>> sensed = SensedObstacle(Sensing(model="perfect", tracking=CircleTracker()),
        ...                         [[3.0, 3.0, 0.5]])
        >>> memory = np.zeros((1, len(sensed.names)))
        >>> memory, (center, r, detected) = sensed.update(memory, np.array([[6.0, 6.0, 0.0]]), 0)
        >>> center.tolist(), r.tolist(), detected.tolist()
        ([[3.0, 3.0]], [0.5], [True])
        """
        memory = np.asarray(memory, dtype=float)
        held = self.detect(pose) if k % self.every == 0 else memory[..., :3]
        tracking = self.sensing.tracking
        if tracking is None:
            return held, held_obstacle(held, pose)
        ticks = tracker_ticks(k, self.period, tracking.dt)
        track = self._tracked(tracking, memory[..., 3:], held, ticks)
        estimate = track[..., [0, 2, 4]]
        return np.concatenate([held, track], axis=-1), held_obstacle(estimate, pose)

    def detect(self, pose) -> np.ndarray:
        """World-frame ``(cx, cy, r)`` of the nearest detection, ``(..., 3)``; zero if none."""
        pose = np.asarray(pose, dtype=float)
        rng = self.rng
        if isinstance(rng, MemberStreams):
            rng = PerMember(rng, max(1, math.prod(pose.shape[:-1])))
        detections = self.sensing.detect(pose, self.circles, rng=rng)
        nearest = nearest_detection(detections)
        world = detections_to_world(nearest[..., None, :], pose)[..., 0, :]
        return np.where(np.isfinite(world), world, 0.0)


def held_obstacle(held, pose):
    """``(center, radius, detected)`` of the held detection, with a far stand-in where none.

    Parameters
    ----------
    held : ndarray, shape (..., 3)
        ``(obstacle_x, obstacle_y, obstacle_r)``, radius 0 while nothing is detected.
    pose : ndarray, shape (..., 3)
        The robots' poses.
    """
    detected = held[..., 2] > 0.0
    far = pose[..., :2] + np.array([_FAR, 0.0])
    center = np.where(detected[..., None], held[..., :2], far)
    radius = np.where(detected, held[..., 2], 1.0)
    return center, radius, detected


def _tracked(tracker, track, held, n_ticks: int) -> np.ndarray:
    """The nine track states after ``n_ticks`` :meth:`CircleTracker.step` with the scan
    ``held`` (radius 0: nothing detected), from the states ``track``."""
    state = _track_state(track)
    scan = np.where((held[..., 2] > 0.0)[..., None], held, np.nan)[..., None, :]
    for _ in range(n_ticks):
        state = tracker.step(state, scan)
    return _track_memory(state)


def _track_state(track) -> TrackState:
    """The tracker's state from its nine controller states (radius 0: no track, NaN)."""
    empty = (track[..., 4] == 0.0)[..., None, None]
    mean = np.where(empty, np.nan, track[..., None, :5])
    return TrackState(mean, np.where(empty, np.nan, track[..., None, 5:]))


def _track_memory(state: TrackState) -> np.ndarray:
    """The nine controller states of a one-slot track (zeros where there is none)."""
    track = np.concatenate([state.mean[..., 0, :], state.cov[..., 0, :]], axis=-1)
    return np.where(np.isfinite(track), track, 0.0)
