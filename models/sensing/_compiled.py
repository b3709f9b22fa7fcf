"""The end of a circle's group in the analytic scan model, compiled with numba.

``analytic_detections(..., backend="numba")``: the walk of
:func:`models.sensing._analytic._group_end` for one circle and vehicle at a
time, stopping at the first joined pair of rays instead of ranging the whole
window. Each ray's range is :func:`~models.sensing._lidar.hit_range` with the
noise added and :meth:`~models.sensing.Lidar.clip` applied, the gap of a pair
``hypot`` of the points' differences, in the NumPy path's order of
operations: IEEE arithmetic and libm's ``sqrt`` and ``hypot``, so the two
backends give the same bits (tested on the frozen batches).
"""

from __future__ import annotations

import math

import numba

__all__ = ["group_ends"]

jit = numba.njit(cache=True)


@jit
def _range(dx, dy, q, c, s, k, n_rays, full_circle, noise, range_min, range_max):
    """In-range hit range of ray ``k`` (direction ``(c, s)``) with ``noise`` added, or inf."""
    b = c * dx + s * dy
    disc = b * b - q
    t = q / (b + math.sqrt(disc)) if disc >= 0.0 and b > 0.0 and q > 0.0 else math.inf
    if not full_circle and not (0 <= k < n_rays):
        t = math.inf
    t = t + noise
    return t if range_min <= t <= range_max else math.inf


@jit
def group_ends(dx, dy, q, k_outer, direction, noise, lidar, threshold, proportion, out):
    """First (``direction=+1``) or last (``-1``) point of each circle's group.

    Parameters
    ----------
    dx, dy, q : ndarray, shape (n,)
        Circles in the LiDAR frame (``sensor_frame``), one per vehicle and circle.
    k_outer : ndarray of int, shape (n,)
        The ray outside the arc the walk starts from.
    direction : int
        +1 (walking up) or -1.
    noise : ndarray, shape (n, window)
        Range noise of the window's rays (zeros without noise).
    lidar : tuple
        ``(cos_a, sin_a, full_circle, range_min, range_max)``.
    threshold, proportion : float
        The grouping distance ``threshold + range * proportion``.
    out : (ndarray, ndarray, ndarray)
        Unwrapped ray number (int), range (NaN if none) and existence (bool).
    """
    cos_a, sin_a, full_circle, range_min, range_max = lidar
    n_rays = cos_a.size
    ray_out, rho_out, has_out = out
    window = noise.shape[1]
    for e in range(dx.size):
        ray_out[e], rho_out[e], has_out[e] = k_outer[e], math.nan, False
        previous = math.inf  # the range and point of the ray before, in walking order
        px = py = 0.0
        for j in range(window):
            k = k_outer[e] + direction * j
            index = k % n_rays if full_circle else min(max(k, 0), n_rays - 1)
            c, s = cos_a[index], sin_a[index]
            t = _range(dx[e], dy[e], q[e], c, s, k, n_rays, full_circle, noise[e, j],
                       range_min, range_max)  # fmt: skip
            x, y = t * c, t * s
            if j > 0 and math.isfinite(previous) and math.isfinite(t):
                gap = math.hypot(x - px, y - py)  # the pair's threshold uses its later point
                later = t if direction > 0 else previous
                if gap < threshold + later * proportion:
                    ray_out[e], rho_out[e], has_out[e] = k - direction, previous, True
                    break
            previous, px, py = t, x, y
