"""Options shared by the avoidance laws (private)."""

from __future__ import annotations

import numpy as np

from ..source_seeking import sensor_position

__all__ = ["EVALUATION_POINTS", "LIDAR_OFFSET", "barrier_point", "check_choice"]

#: Where a closed loop evaluates a barrier: at the signal sensor, at the robot's centre, or
#: at the ROSbot's LiDAR (:data:`LIDAR_OFFSET` ahead of the centre).
EVALUATION_POINTS = ("sensor", "centre", "lidar")

#: The RPLIDAR's mounting on the ROSbot 2.0 [m ahead of ``base_link``]: ``rplidar_joint``'s
#: origin ``xyz="0.02 0 0.086"`` in husarion/rosbot_ros, ``rosbot_description/urdf/rosbot.xacro``.
LIDAR_OFFSET = 0.02


def check_choice(name: str, value, allowed: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``allowed``; raise naming the parameter otherwise."""
    if value not in allowed:
        raise ValueError(f"`{name}` must be one of {allowed}, got {value!r}")
    return value


def barrier_point(pose, t, seeking, params):
    """Where a closed loop evaluates its barrier: ``r_c + beta (r_s - r_c)``, the LiDAR, or None.

    ``r_c`` is the robot's centre, ``r_s`` the signal sensor (Eq. 3-1.3,
    3-1.6/3-1.7) and ``beta = params.sensor_fraction`` (``evaluate_at ==
    "sensor"``; ``beta = 1`` is the sensor itself); ``evaluate_at == "lidar"``
    is the point :data:`LIDAR_OFFSET` ahead of the centre along the heading;
    None stands for the centre (``evaluate_at == "centre"``), which the
    callers read from their own state.

    Examples
    --------
    >>> from models.avoidance import ApfParameters
    >>> from models.source_seeking import SourceSeekingParameters
    >>> s = SourceSeekingParameters(sensor="fixed", omega=0.5, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.5, V_c=0.005)
    >>> barrier_point([1.0, 2.0, 0.0], 0.0, s, ApfParameters(sensor_fraction=0.25)).tolist()
    [1.025, 2.0]
    >>> barrier_point([1.0, 2.0, 0.0], 0.0, s, ApfParameters(evaluate_at="lidar")).tolist()
    [1.02, 2.0]
    >>> barrier_point([1.0, 2.0, 0.0], 0.0, s, ApfParameters(evaluate_at="centre")) is None
    True
    """
    if params.evaluate_at == "centre":
        return None
    if params.evaluate_at == "lidar":
        pose = np.asarray(pose, dtype=float)
        heading = pose[..., 2]
        return pose[..., :2] + LIDAR_OFFSET * np.stack([np.cos(heading), np.sin(heading)], -1)
    sensor = sensor_position(pose, t, seeking)
    if params.sensor_fraction == 1.0:
        return sensor
    centre = np.asarray(pose, dtype=float)[..., :2]
    return centre + params.sensor_fraction * (sensor - centre)
