"""The circle of a scan segment, Eq. (4-2.3)/(4-2.4), and the segment itself (private)."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["circle_from_segment", "regression_segment"]

_SQRT3_OVER_3 = math.sqrt(3.0) / 3.0


def circle_from_segment(p1, p2):
    """Circle ``(x0, y0, r)`` from the segment ``p1 -> p2`` seen by a scanner at the origin.

    Eq. (4-2.4): ``r = (sqrt(3)/3) |l|`` with ``l = p2 - p1``, the radius of the
    circle circumscribed on the equilateral triangle over ``l``, and
    ``p0 = (p1 + p2 - r n) / 2`` with ``n`` the unit normal of ``l`` pointing to
    the scanner: the centre lies ``r/2`` behind the segment's midpoint. The end
    points are first put counter-clockwise (``p1 x p2 > 0``), as the
    obstacle_detector package does, so that ``n = perp(p2 - p1) / |l|`` (``perp``
    a quarter turn counter-clockwise) faces the scanner.

    ``p1``, ``p2`` : arrays ``(..., 2)``; returns ``(..., 3)``. A zero-length
    segment gives ``r = 0`` at the point.
    """
    p1 = np.asarray(p1, dtype=float)
    p2 = np.asarray(p2, dtype=float)
    swap = (p1[..., 0] * p2[..., 1] - p1[..., 1] * p2[..., 0]) < 0.0
    a = np.where(swap[..., None], p2, p1)
    b = np.where(swap[..., None], p1, p2)
    lx, ly = b[..., 0] - a[..., 0], b[..., 1] - a[..., 1]
    length = np.hypot(lx, ly)
    r = _SQRT3_OVER_3 * length
    with np.errstate(divide="ignore", invalid="ignore"):
        nx = np.where(length > 0.0, -ly / length, 0.0)
        ny = np.where(length > 0.0, lx / length, 0.0)
    x0 = 0.5 * (a[..., 0] + b[..., 0] - r * nx)
    y0 = 0.5 * (a[..., 1] + b[..., 1] - r * ny)
    return np.stack((x0, y0, r), axis=-1)


def regression_segment(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """End points of the least-squares segment through ``points`` ``(n, 2)``, n >= 2.

    The line ``A x + B y = 1`` is fitted by least squares (the obstacle_detector
    package's fit; a line through the scanner cannot be represented, and a scan
    of a circle never lies on one), and the first and last points are projected
    on it orthogonally.
    """
    (a, b), *_ = np.linalg.lstsq(points, np.ones(len(points)), rcond=None)
    norm2 = a * a + b * b
    if not norm2 > 0.0:
        return points[0], points[-1]

    def project(p):
        excess = (a * p[0] + b * p[1] - 1.0) / norm2
        return np.array([p[0] - a * excess, p[1] - b * excess])

    return project(points[0]), project(points[-1])
