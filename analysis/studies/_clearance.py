"""Clearance between a vehicle and a circular obstacle, batched."""

from __future__ import annotations

import numpy as np

from analysis.metrics import footprint_clearance
from hybrid import validate

__all__ = ["clearance"]


def clearance(poses, center, radius: float, footprint: tuple[float, float] | None = None):
    """Distance [m] between the vehicle and the obstacle's surface; <= 0 when they touch.

    A point vehicle (``footprint`` None) is at ``poses[..., :2]``. A rectangular
    footprint ``(length, width)`` is centred on the pose with its length along
    the heading ``poses[..., 2]`` (the ROSbot's,
    :data:`analysis.metrics.ROSBOT_FOOTPRINT`), measured by
    :func:`analysis.metrics.footprint_clearance`.

    Parameters
    ----------
    poses : array_like, shape (..., 2) or (..., 3)
        Positions, or poses ``(x, y, theta)`` with a footprint.
    center : (float, float)
        Obstacle centre [m].
    radius : float
        Obstacle radius [m], >= 0 (else a ValueError).
    footprint : (float, float) or None
        Vehicle length and width [m]; default None (a point).

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> float(clearance([4.0, 3.0], (0.0, 3.0), 0.5))
    3.5
    >>> float(clearance([4.0, 3.0, np.pi], (0.0, 3.0), 0.5, (1.0, 0.2)))  # nose 3.5 m away
    3.0
    """
    validate.nonnegative("radius", radius)
    poses = np.asarray(poses, dtype=float)
    dx, dy = center[0] - poses[..., 0], center[1] - poses[..., 1]
    if footprint is None:
        return np.hypot(dx, dy) - radius
    return footprint_clearance(poses, center, radius, footprint=footprint)
