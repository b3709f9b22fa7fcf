"""The Kalman ticks of a one-slot :class:`~models.sensing.CircleTracker`, compiled with numba.

``Sensing(backend="numba", tracking=...)`` in a 40 Hz leader: the ticks
:class:`~models.avoidance._sensed.SensedObstacle` takes at each sample
(:meth:`CircleTracker.step` with the held scan), one vehicle at a time, on
the nine controller states ``(x, vx, y, vy, r, P_pp, P_pv, P_vv, P_rr)``
(radius 0: no track). The predict and the correction are those of
:mod:`models.sensing._tracking` in the same order of operations (IEEE
``+``, ``*`` and ``/`` only), so both backends give the same bits (tested).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["tracked_memory"]


@numba.njit(cache=True)
def _ticks(track, held, n_ticks, dt, q, qv, m, out):
    for i in range(track.shape[0]):
        x, vx, y, vy, r, pp, pv, vv, rr = track[i]
        tracked = r != 0.0
        measured = held[i, 2] > 0.0
        dx, dy, dr = held[i, 0], held[i, 1], held[i, 2]
        for _ in range(n_ticks):
            if tracked:  # predict: x += dt vx, P = A P A^T + Q
                x, y = x + dt * vx, y + dt * vy
                pp, pv, vv, rr = pp + dt * (2.0 * pv + dt * vv) + q, pv + dt * vv, vv + qv, rr + q
            if measured and tracked:  # correct
                s = pp + m
                kp, kv, kr = pp / s, pv / s, rr / (rr + m)
                ex, ey, er = dx - x, dy - y, dr - r
                x, vx, y, vy, r = x + kp * ex, vx + kv * ex, y + kp * ey, vy + kv * ey, r + kr * er
                pp, pv, vv, rr = (1.0 - kp) * pp, (1.0 - kp) * pv, vv - kv * pv, (1.0 - kr) * rr
            elif measured:  # start: zero velocity, P = I
                x, vx, y, vy, r, pp, pv, vv, rr = dx, 0.0, dy, 0.0, dr, 1.0, 0.0, 1.0, 1.0
                tracked = True
        values = (x, vx, y, vy, r, pp, pv, vv, rr) if tracked else (0.0,) * 9
        for j in range(9):
            out[i, j] = values[j] if math.isfinite(values[j]) else 0.0


def tracked_memory(tracker, track, held, n_ticks: int) -> np.ndarray:
    """The nine track states after ``n_ticks`` ticks of ``tracker`` with the scan ``held``.

    Parameters
    ----------
    tracker : CircleTracker
        Its ``dt`` and variances.
    track : ndarray, shape (..., 9)
        The track states before the ticks (radius 0: no track).
    held : ndarray, shape (..., 3)
        The latest scan's ``(cx, cy, r)``, radius 0 where nothing was detected.
    n_ticks : int
        Ticks to take.
    """
    shape = np.shape(track)
    out = np.empty((math.prod(shape[:-1]), 9))
    _ticks(
        np.ascontiguousarray(track, dtype=float).reshape(-1, 9),
        np.ascontiguousarray(held, dtype=float).reshape(-1, 3),
        int(n_ticks),
        tracker.dt,
        tracker.process_variance,
        tracker.process_rate_variance,
        tracker.measurement_variance,
        out,
    )
    return out.reshape(shape)
