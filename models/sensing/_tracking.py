"""Kalman tracking of detected circles, as the obstacle_detector's tracker (Section 4-2-1).

Each track has the state ``(x, vx, y, vy, r)``: a constant-velocity model for
the centre and a random walk for the radius, measured ``(x, y, r)``
(``A`` with the sampling time ``dt`` on the position-velocity couplings,
``Q = diag(q, q_rate, q, q_rate, q)``, ``R = m I``, initial ``P = I``, as the
package). The thesis uses ``R = 1``, ``Q = 0.01``, a rate variance 0.1 and a
100 Hz loop (Section 4-3). These matrices are block-diagonal and the two
axes share their covariance, so the filter is three independent ones: one
``(position, velocity)`` covariance ``(P_pp, P_pv, P_vv)`` for x and y alike,
and the radius variance ``P_rr``; the state is held explicitly in
:class:`TrackState` and every method returns a new one.

Tracks and detections are matched slot by slot (slot ``k`` corrects track
``k``); the analytic and perfect models keep one slot per circle. Track in the
world frame (:func:`detections_to_world`), where a still obstacle is still.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hybrid import validate

__all__ = ["CircleTracker", "TrackState"]


@dataclass(frozen=True)
class TrackState:
    """Tracks of circles: estimates and covariances, NaN for empty slots.

    Parameters
    ----------
    mean : ndarray, shape (..., n_slots, 5)
        ``(x, vx, y, vy, r)``.
    cov : ndarray, shape (..., n_slots, 4)
        ``(P_pp, P_pv, P_vv, P_rr)``: the position-velocity covariance of
        either axis and the radius variance.
    """

    mean: np.ndarray
    cov: np.ndarray

    @property
    def circles(self) -> np.ndarray:
        """Estimated circles ``(x, y, r)``, shape ``(..., n_slots, 3)``."""
        return self.mean[..., [0, 2, 4]]

    @property
    def velocities(self) -> np.ndarray:
        """Estimated centre velocities ``(vx, vy)``, shape ``(..., n_slots, 2)``."""
        return self.mean[..., [1, 3]]


@dataclass(frozen=True)
class CircleTracker:
    """A constant-velocity Kalman filter per detection slot.

    Parameters
    ----------
    dt : float
        Time between :meth:`predict` calls [s] (the package's loop; the
        thesis's 100 Hz gives 0.01).
    process_variance : float
        ``Q`` of position and radius (thesis 0.01).
    process_rate_variance : float
        ``Q`` of velocity (thesis 0.1).
    measurement_variance : float
        ``R`` of each measured component (thesis 1).

    Examples
    --------
    >>> tracker = CircleTracker(dt=0.1)
    >>> state = tracker.start([[0.0, 0.0, 0.5]])
    >>> for k in range(1, 200):  # a circle moving at 0.2 m/s along x
    ...     state = tracker.step(state, [[0.2 * 0.1 * k, 0.0, 0.5]])
    >>> state.velocities.round(2) + 0.0
    array([[0.2, 0. ]])
    """

    dt: float = 0.01
    process_variance: float = 0.01
    process_rate_variance: float = 0.1
    measurement_variance: float = 1.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "dt", validate.positive("dt", self.dt))
        set_(
            self,
            "process_variance",
            validate.nonnegative("process_variance", self.process_variance),
        )
        set_(
            self,
            "process_rate_variance",
            validate.nonnegative("process_rate_variance", self.process_rate_variance),
        )
        set_(
            self,
            "measurement_variance",
            validate.positive("measurement_variance", self.measurement_variance),
        )

    def start(self, detections) -> TrackState:
        """Tracks started at ``detections`` with zero velocity and ``P = I``.

        Parameters
        ----------
        detections : array_like, shape (..., n_slots, 3)
            Circles ``(x, y, r)``, NaN for empty slots.
        """
        d = _check(detections)
        zero = np.where(np.isnan(d[..., 0]), np.nan, 0.0)
        mean = np.stack((d[..., 0], zero, d[..., 1], zero, d[..., 2]), axis=-1)
        one = np.where(np.isnan(d[..., 0]), np.nan, 1.0)
        cov = np.stack((one, zero, one, one), axis=-1)
        return TrackState(mean, cov)

    def predict(self, state: TrackState) -> TrackState:
        """One step of the model: ``x += dt vx``, ``P = A P A^T + Q``.

        Parameters
        ----------
        state : TrackState
            The tracks before the step.
        """
        dt, q, qv = self.dt, self.process_variance, self.process_rate_variance
        x, vx, y, vy, r = np.moveaxis(state.mean, -1, 0)
        pp, pv, vv, rr = np.moveaxis(state.cov, -1, 0)
        mean = np.stack((x + dt * vx, vx, y + dt * vy, vy, r), axis=-1)
        cov = np.stack((pp + dt * (2.0 * pv + dt * vv) + q, pv + dt * vv, vv + qv, rr + q), axis=-1)
        return TrackState(mean, cov)

    def correct(self, state: TrackState, detections) -> TrackState:
        """Correct each track with the detection in its slot.

        A NaN slot leaves its track as it is; a detection in the slot of an
        empty track starts one there.

        Parameters
        ----------
        state : TrackState
            Predicted tracks.
        detections : array_like, shape (..., n_slots, 3)
            Measured circles ``(x, y, r)``.
        """
        d = _check(detections)
        m = self.measurement_variance
        x, vx, y, vy, r = np.moveaxis(state.mean, -1, 0)
        pp, pv, vv, rr = np.moveaxis(state.cov, -1, 0)
        s = pp + m
        kp, kv, kr = pp / s, pv / s, rr / (rr + m)
        ex, ey, er = d[..., 0] - x, d[..., 1] - y, d[..., 2] - r
        mean = np.stack(
            (x + kp * ex, vx + kv * ex, y + kp * ey, vy + kv * ey, r + kr * er), axis=-1
        )
        cov = np.stack(((1.0 - kp) * pp, (1.0 - kp) * pv, vv - kv * pv, (1.0 - kr) * rr), axis=-1)
        measured = ~np.isnan(d[..., 0])
        tracked = ~np.isnan(x)
        new = self.start(d)
        mean = np.where((measured & tracked)[..., None], mean, state.mean)
        cov = np.where((measured & tracked)[..., None], cov, state.cov)
        fresh = (measured & ~tracked)[..., None]
        return TrackState(np.where(fresh, new.mean, mean), np.where(fresh, new.cov, cov))

    def step(self, state: TrackState, detections) -> TrackState:
        """:meth:`predict` then :meth:`correct`.

        Parameters
        ----------
        state : TrackState
            The tracks after the previous step.
        detections : array_like, shape (..., n_slots, 3)
            This step's detections (the package corrects with the latest scan
            at every loop tick, so between scans pass the last one again).
        """
        return self.correct(self.predict(state), detections)


def _check(detections) -> np.ndarray:
    d = np.asarray(detections, dtype=float)
    if d.ndim < 2 or d.shape[-1] != 3:
        raise ValueError(f"`detections` must have shape (..., n_slots, 3), got {d.shape}")
    return d
