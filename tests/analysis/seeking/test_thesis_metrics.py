"""Mean-trajectory metrics (analysis.seeking.thesis_way_metrics) against hand-computed cases."""

import math

import numpy as np
import pytest

from analysis.metrics import path_length
from analysis.seeking import mean_trajectory, thesis_way_metrics


def _square_wave_runs():
    # two runs that swerve +-d perpendicular to the straight line from (3, 4) to the origin
    t = np.arange(5.0)
    line = np.outer(1.0 - t / 4.0, [3.0, 4.0])
    normal = np.array([0.8, -0.6])
    swerve = np.array([0.0, 0.3, -0.3, 0.3, 0.0])
    return t, [(t, line + np.outer(s * swerve, normal)) for s in (1.0, -1.0)]


def test_mean_path_of_symmetric_swerves_is_the_straight_line():
    _, runs = _square_wave_runs()
    m = thesis_way_metrics(runs, (0.0, 0.0))
    assert m.mean_path_length == pytest.approx(5.0, abs=1e-12)  # |(3, 4)|
    assert m.mean_arrival_time == 4.0
    assert m.consistency == pytest.approx(0.3, abs=1e-12)  # each run 0.3 m off the mean
    # while each run travels farther: 2 * sqrt(1.25^2 + 0.3^2) + 2 * sqrt(1.25^2 + 0.6^2)
    expected = 2 * math.hypot(1.25, 0.3) + 2 * math.hypot(1.25, 0.6)
    assert path_length(runs[0][1]) == pytest.approx(expected, abs=1e-12)


def test_axis_deviation_is_the_larger_coordinate_std():
    _, runs = _square_wave_runs()
    m = thesis_way_metrics(runs, (0.0, 0.0), deviation="axis")
    assert m.consistency == pytest.approx(0.3 * 0.8, abs=1e-12)  # the x part of 0.3 (0.8, -0.6)


def test_span_ends_at_the_mean_entry_or_at_the_mean_arrival_time():
    # one run arrives at t = 2 (straight, 1 m/s), the other stays at (2, 0): the mean
    # reaches x = 1 at t = 2 and never enters the disc
    t = np.arange(6.0)
    fast = np.c_[np.maximum(2.0 - t, 0.0), 0 * t]
    still = np.c_[2.0 + 0 * t, 0 * t]
    runs = [(t, fast), (t, still)]
    entry = thesis_way_metrics(runs, (0.0, 0.0))
    assert entry.mean_arrival_time is None
    assert entry.mean_path_length == pytest.approx(1.0, abs=1e-12)  # mean from 2 to 1
    # mean arrival time: (1.9 + 5)/2 = 3.45 s (the still run counts with the horizon, 5 s)
    by_time = thesis_way_metrics(runs, (0.0, 0.0), until="mean-time")
    assert by_time.mean_path_length == pytest.approx(1.0, abs=1e-12)  # samples 0..3
    assert by_time.consistency == pytest.approx(1.0, abs=1e-12)  # std of {0, 2} at t >= 2


def test_mean_trajectory_checks_its_runs():
    t = np.arange(3.0)
    with pytest.raises(ValueError, match="share their sample times"):
        mean_trajectory([(t, np.zeros((3, 2))), (t + 1, np.zeros((3, 2)))])
    with pytest.raises(ValueError, match="at least one"):
        mean_trajectory([])
    with pytest.raises(ValueError, match="until must be"):
        thesis_way_metrics([(t, np.zeros((3, 2)))], (0.0, 0.0), until="end")
