"""What a follower makes of its detected objects (Section 5-3): target, obstacle, other robots.

Detections are the layout of :mod:`models.sensing`: ``(..., n_slots, 3)`` =
``(x~, y~, r)`` in the follower's frame, NaN for empty slots. Objects with
``r > r_thres`` are obstacles, the others robots. Among the robots the
follower designates one as its target (the leader, or the follower ahead in
the snake): the one that best matches ``(z_d, psi_d)``. Nothing tells it which
robot is which, so it can take the wrong one (Fig. 5-7b); given the true
positions, :func:`follower_view` reports when it did.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hybrid import validate
from models.formation._parameters import FollowerParameters
from models.formation._tracking import range_bearing

__all__ = ["FollowerView", "follower_view"]


def _wrap(angle):
    return np.angle(np.exp(1j * np.asarray(angle, dtype=float)))


def _pick(values, slot):
    """``values[..., slot]`` per point, NaN where ``slot < 0``."""
    if slot.size == 1:  # one point: its entry by number (take_along_axis costs 7 us)
        index = slot.item()
        return np.full(slot.shape, values.item(index) if index >= 0 else np.nan)
    taken = np.take_along_axis(values, np.maximum(slot, 0)[..., None], axis=-1)[..., 0]
    return np.where(slot >= 0, taken, np.nan)


@dataclass(frozen=True)
class FollowerView:
    """A follower's measurements from one set of detections (arrays of the batch shape).

    Attributes
    ----------
    z, psi : ndarray
        Distance and bearing of the designated target (Eq. 5-2.2), NaN if no robot is seen.
    slot : ndarray of int
        Its detection slot, -1 if none.
    z_obs, psi_obs, x_obs : ndarray
        Distance (``params.obstacle_distance``), bearing and front coordinate
        of the nearest obstacle, NaN if none.
    z_col, psi_col : ndarray
        Centre distance and bearing of the nearest robot other than the
        target, NaN if none.
    target_error : ndarray
        Distance from the designated object's centre to the true target's
        (NaN without ground truth or without a designated object).
    mistaken : ndarray of bool
        The designated object is nearer another robot's true position than the
        target's: the follower has taken the wrong robot (Fig. 5-7b).
    """

    z: np.ndarray
    psi: np.ndarray
    slot: np.ndarray
    z_obs: np.ndarray
    psi_obs: np.ndarray
    x_obs: np.ndarray
    z_col: np.ndarray
    psi_col: np.ndarray
    target_error: np.ndarray
    mistaken: np.ndarray

    @property
    def found(self) -> np.ndarray:
        """Whether a target was designated."""
        return self.slot >= 0


def follower_view(
    detections, z_d: float, psi_d: float, params: FollowerParameters, *, truth=None
) -> FollowerView:
    """Classify detections, designate the target and measure the nearest obstacle and robot.

    Parameters
    ----------
    detections : array_like, shape (..., n_slots, 3)
        Detected circles ``(x~, y~, r)`` in the follower's frame (Eq. 5-2.1);
        no slots (``n_slots = 0``) is a view with nothing detected.
    z_d, psi_d : float
        The expected distance (finite, > 0) and bearing of the target.
    params : FollowerParameters
        ``r_thres``, ``match``, ``obstacle_distance`` and the ranges.
    truth : array_like, shape (..., n_robots, 2), optional
        True centres of the other robots in the follower's frame, the true
        target first: for :attr:`FollowerView.target_error` and
        :attr:`FollowerView.mistaken` only (never used for control).

    Returns
    -------
    FollowerView

    Examples
    --------
    The target expected ahead-left at ``pi/4``; a robot there and one to the
    left, and an obstacle ahead:

    >>> import math
    >>> d = [[1.0, 1.0, 0.12], [0.0, 2.0, 0.12], [3.0, 0.0, 0.5]]
    >>> view = follower_view(d, 1.414, math.pi / 4, FollowerParameters(),
    ...                      truth=[[1.0, 1.0], [0.0, 2.0]])
    >>> int(view.slot), round(float(view.z), 4), float(view.z_obs), float(view.z_col)
    (0, 1.4142, 2.5, 2.0)
    >>> bool(view.mistaken)
    False
    """
    z_d = validate.positive("z_d", z_d)
    d = np.asarray(detections, dtype=float)
    if d.ndim < 2 or d.shape[-1] != 3:
        raise ValueError(f"`detections` must have shape (..., n_slots, 3), got {d.shape}")
    if d.shape[-2] == 0:  # no slots: one empty slot, so that nothing is detected
        d = np.full((*d.shape[:-2], 1, 3), np.nan)
    z_all, psi_all = range_bearing(d[..., :2])
    r = d[..., 2]
    seen = np.isfinite(r)
    robot = seen & (r <= params.r_thres)
    obstacle = seen & (r > params.r_thres)

    bearing_error = _wrap(psi_all - psi_d)
    if params.match == "bearing":
        cost = np.abs(bearing_error)
    else:
        cost = ((z_all - z_d) / params.z_range) ** 2 + (bearing_error / params.psi_range) ** 2
    cost = np.where(robot, cost, np.inf)
    slot = np.where(robot.any(axis=-1), np.argmin(cost, axis=-1), -1)

    reach = z_all - r if params.obstacle_distance == "surface" else z_all
    reach = np.where(obstacle, reach, np.inf)
    obs_slot = np.where(obstacle.any(axis=-1), np.argmin(reach, axis=-1), -1)

    others = robot & (np.arange(d.shape[-2]) != slot[..., None])
    col_slot = np.where(others.any(axis=-1), np.argmin(np.where(others, z_all, np.inf), -1), -1)

    target_error = np.full(slot.shape, np.nan)
    mistaken = np.zeros(slot.shape, dtype=bool)
    if truth is not None:
        truth = np.asarray(truth, dtype=float)
        if truth.ndim < 2 or truth.shape[-1] != 2:
            raise ValueError(f"`truth` must have shape (..., n_robots, 2), got {truth.shape}")
        chosen = np.stack([_pick(d[..., 0], slot), _pick(d[..., 1], slot)], axis=-1)
        gaps = np.linalg.norm(chosen[..., None, :] - truth, axis=-1)
        target_error = gaps[..., 0]
        nearest_other = np.min(gaps[..., 1:], axis=-1, initial=np.inf)
        mistaken = (slot >= 0) & (nearest_other < target_error)

    return FollowerView(
        z=_pick(z_all, slot),
        psi=_pick(psi_all, slot),
        slot=slot,
        z_obs=_pick(reach, obs_slot),
        psi_obs=_pick(psi_all, obs_slot),
        x_obs=_pick(d[..., 0], obs_slot),
        z_col=_pick(z_all, col_slot),
        psi_col=_pick(psi_all, col_slot),
        target_error=target_error,
        mistaken=mistaken,
    )
