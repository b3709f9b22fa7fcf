"""Detected objects: one array layout shared by sensing, avoidance and formation control.

Layout. Detections are a float array of shape ``(..., n_slots, 3)``: for each
vehicle (leading axes) up to ``n_slots`` objects, each ``(x, y, r)``: the
centre in the robot frame (x forward, y to the left, origin at the robot's
centre; Eq. (5-2.1)'s ``(x~, y~)``) and the radius, Eq. (4-2.3). Unused slots
are NaN in all three columns; ``np.isfinite(d[..., 2])`` is the mask of real
objects. Slot order: the analytic and perfect models keep slot ``k`` for
circle ``k``; the extraction from a scan puts the nearest centre first.

Consumers:

* avoidance laws take world-frame circles: :func:`detections_to_world`, and
  :func:`nearest_detection` for the one closest to the robot's surface;
* followers (Chapter 5) take distance ``z`` and bearing ``psi`` of Eq. (5-2.2):
  ``models.formation.range_bearing(d[..., :2])``.
"""

from __future__ import annotations

import numpy as np

from models._trig import cos_sin
from models.sensing._checks import check_circles, check_poses
from models.sensing._lidar import Lidar, sensor_frame

__all__ = ["detections_to_world", "nearest_detection", "perfect_detections"]


def _check_detections(detections) -> np.ndarray:
    detections = np.asarray(detections, dtype=float)
    if detections.ndim < 2 or detections.shape[-1] != 3:
        raise ValueError(
            f"`detections` must have shape (..., n_slots, 3) = (x, y, r), got {detections.shape}"
        )
    return detections


def detections_to_world(detections, poses) -> np.ndarray:
    """Detections as world-frame circles ``(cx, cy, r)``, NaN slots kept NaN.

    The inverse of Eq. (5-2.1): ``c = p + R(theta) (x~, y~)``.

    Parameters
    ----------
    detections : array_like, shape (..., n_slots, 3)
        Robot-frame detections (the module's layout).
    poses : array_like, shape (..., 3)
        The observing robots' poses ``(x, y, theta)``.

    Returns
    -------
    ndarray, shape (..., n_slots, 3)

    Examples
    --------
    >>> detections_to_world([[2.0, 0.0, 0.5]], [1.0, 1.0, np.pi / 2]).round(12)
    array([[1. , 3. , 0.5]])
    """
    detections = _check_detections(detections)
    poses = check_poses(poses)
    c, s = (np.asarray(v)[..., None] for v in cos_sin(poses[..., 2]))
    x, y = detections[..., 0], detections[..., 1]
    cx = poses[..., 0, None] + (c * x - s * y)
    cy = poses[..., 1, None] + (s * x + c * y)
    cx, cy = np.broadcast_arrays(cx, cy)
    r = np.broadcast_to(detections[..., 2], cx.shape)
    return np.stack((cx, cy, r), axis=-1)


def nearest_detection(detections) -> np.ndarray:
    """The detection whose surface is nearest the robot's centre (``hypot(x, y) - r``).

    Parameters
    ----------
    detections : array_like, shape (..., n_slots, 3)
        Robot-frame detections (the module's layout): the distance is measured
        from the frame's origin, the robot's centre.

    Returns
    -------
    ndarray, shape (..., 3)
        One row per vehicle, NaN where it detects nothing (and for no slots at all).

    Examples
    --------
    >>> nearest_detection([[3.0, 0.0, 0.5], [np.nan, np.nan, np.nan], [0.0, 2.0, 0.2]])
    array([0. , 2. , 0.2])
    """
    detections = _check_detections(detections)
    if detections.shape[-2] == 0:  # no slots: nothing detected
        return np.full((*detections.shape[:-2], 3), np.nan)
    clearance = np.hypot(detections[..., 0], detections[..., 1]) - detections[..., 2]
    clearance = np.where(np.isnan(clearance), np.inf, clearance)
    k = np.argmin(clearance, axis=-1)
    return np.take_along_axis(detections, k[..., None, None], axis=-2)[..., 0, :]


def perfect_detections(lidar: Lidar, poses, circles) -> np.ndarray:
    """The true circles a LiDAR could see: sensing without sensing errors.

    A circle is reported, with its true centre (robot frame) and radius, when
    its nearest point is within ``range_max`` of the LiDAR and the LiDAR is not
    inside it. Occlusion, ``range_min`` and the ray spacing are ignored: this
    separates the control law from the sensing.

    Parameters
    ----------
    lidar : Lidar
        Supplies ``range_max`` and ``mount``.
    poses : array_like, shape (..., 3)
        Robot poses ``(x, y, theta)``.
    circles : array_like, shape (n_circles, 3) or (..., n_circles, 3)
        World-frame circles ``(cx, cy, r)``.

    Returns
    -------
    ndarray, shape (..., n_circles, 3)
        Slot ``k`` is circle ``k``, NaN where out of range.

    Examples
    --------
    >>> from models.sensing import RPLIDAR_A2
    >>> circles = [[-2.0, 0.0, 0.5], [20.0, 0.0, 1.0]]
    >>> perfect_detections(RPLIDAR_A2, [0.0, 0.0, np.pi], circles).round(12) + 0.0
    array([[2. , 0. , 0.5],
           [nan, nan, nan]])
    """
    poses = check_poses(poses)
    circles = check_circles(circles)
    dx, dy, q = sensor_frame(lidar, poses, circles)
    r = np.broadcast_to(circles[..., 2], dx.shape)
    seen = (q > 0.0) & (np.hypot(dx, dy) - r <= lidar.range_max)
    mx, my = lidar.mount
    out = np.stack((dx + mx, dy + my, r), axis=-1)
    return np.where(seen[..., None], out + 0.0, np.nan)
