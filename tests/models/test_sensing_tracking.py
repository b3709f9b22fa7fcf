"""Kalman tracking of circles: a second, matrix implementation, convergence, empty slots."""

import numpy as np
import pytest

from models.sensing import CircleTracker


class MatrixKalman:
    """The package's filter written with 5 x 5 matrices (state x, vx, y, vy, r)."""

    def __init__(self, tracker, measurement):
        dt = tracker.dt
        self.A = np.eye(5)
        self.A[0, 1] = self.A[2, 3] = dt
        self.C = np.zeros((3, 5))
        self.C[0, 0] = self.C[1, 2] = self.C[2, 4] = 1.0
        q, qv = tracker.process_variance, tracker.process_rate_variance
        self.Q = np.diag([q, qv, q, qv, q])
        self.R = tracker.measurement_variance * np.eye(3)
        self.P = np.eye(5)
        self.x = np.array([measurement[0], 0.0, measurement[1], 0.0, measurement[2]])

    def step(self, measurement):
        self.x = self.A @ self.x
        self.P = self.A @ self.P @ self.A.T + self.Q
        if measurement is None:
            return
        S = self.C @ self.P @ self.C.T + self.R
        K = self.P @ self.C.T @ np.linalg.inv(S)
        self.x = self.x + K @ (measurement - self.C @ self.x)
        self.P = (np.eye(5) - K @ self.C) @ self.P


def test_the_filter_equals_the_matrix_kalman_filter(rng):
    tracker = CircleTracker(dt=0.05, process_variance=0.02, process_rate_variance=0.3)
    truth = np.array([1.0, -2.0, 0.4])
    reference = MatrixKalman(tracker, truth)
    state = tracker.start([truth])
    for k in range(60):
        measured = truth + np.array([0.1 * k * 0.05, -0.05 * k * 0.05, 0.0]) + rng.normal(0, 0.1, 3)
        missing = k % 7 == 3  # no detection in this scan
        reference.step(None if missing else measured)
        state = tracker.step(state, [[np.nan] * 3 if missing else measured])
        np.testing.assert_allclose(state.mean[0], reference.x, rtol=1e-12, atol=1e-12)
        P = reference.P
        np.testing.assert_allclose(state.cov[0], [P[0, 0], P[0, 1], P[1, 1], P[4, 4]], rtol=1e-12)
        np.testing.assert_allclose(P[2:4, 2:4], P[0:2, 0:2], rtol=1e-12)  # axes share it


@pytest.mark.parametrize("between_scans", ["last_scan", "predict"])
def test_the_tracker_converges_on_a_moving_circle(between_scans, rng):
    """The thesis's filter (R = 1, Q = 0.01, rate variance 0.1) at its 100 Hz loop,
    fed a 10 Hz scan of a circle at 0.3 m/s with 2 cm detection noise; between scans
    it is corrected with the last scan again (the package) or only predicted."""
    tracker = CircleTracker()
    velocity = np.array([0.3, -0.1])
    start = np.array([2.0, 1.0])
    last = np.array([[*start, 0.5]])
    state = tracker.start(last)
    velocities, lags = [], []
    for k in range(1, 3001):  # 30 s
        t = k * tracker.dt
        if k % 10 == 0:
            last = np.array([[*(start + velocity * t), 0.5]]) + rng.normal(0, 0.02, (1, 3))
            state = tracker.step(state, last)
        elif between_scans == "last_scan":
            state = tracker.step(state, last)
        else:
            state = tracker.predict(state)
        if k > 2900:  # the last second
            velocities.append(state.velocities[0])
            lags.append(np.hypot(*(state.circles[0, :2] - (start + velocity * t))))
    # R = 1 against 2 cm noise: a slow filter whose velocity ripples by about 0.03 m/s
    np.testing.assert_allclose(np.mean(velocities, axis=0), velocity, atol=0.02)
    assert max(lags) < 0.1  # a constant-velocity model follows a constant velocity
    assert state.circles[0, 2] == pytest.approx(0.5, abs=0.02)


def test_empty_slots_keep_their_tracks_and_new_detections_start_them():
    tracker = CircleTracker(dt=0.1)
    state = tracker.start([[0.0, 0.0, 0.5], [np.nan] * 3])
    state = tracker.step(state, [[np.nan] * 3, [3.0, 3.0, 0.2]])
    np.testing.assert_array_equal(state.circles[0], [0.0, 0.0, 0.5])  # predicted only
    assert state.cov[0, 0] > 1.0  # and less certain
    np.testing.assert_array_equal(state.mean[1], [3.0, 0.0, 3.0, 0.0, 0.2])
    np.testing.assert_array_equal(state.cov[1], [1.0, 0.0, 1.0, 1.0])


def test_a_batch_of_tracks_is_bit_for_bit_the_same_one_by_one(rng):
    tracker = CircleTracker(dt=0.1)
    measurements = rng.normal(size=(20, 4, 2, 3))  # steps, vehicles, slots
    batch = tracker.start(measurements[0])
    singles = [tracker.start(m) for m in measurements[0]]
    for m in measurements[1:]:
        batch = tracker.step(batch, m)
        singles = [tracker.step(s, one) for s, one in zip(singles, m)]
    assert np.array_equal(batch.mean, np.stack([s.mean for s in singles]))
    assert np.array_equal(batch.cov, np.stack([s.cov for s in singles]))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"dt": 0.0}, "`dt` must be > 0"),
        ({"measurement_variance": 0.0}, "`measurement_variance` must be > 0"),
        ({"process_variance": -1.0}, "`process_variance` must be >= 0"),
    ],
)
def test_bad_tracker_parameters_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        CircleTracker(**kwargs)
