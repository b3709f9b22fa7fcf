"""Tests of analysis.metrics (thesis Section 3-3) on trajectories with known answers."""

import math

import numpy as np
import pytest

from analysis.metrics import (
    Outcome,
    classify_outcome,
    convergence,
    distance_to_source,
    ensemble_metrics,
    final_distance,
    path_consistency,
    path_length,
    path_length_to_source,
    run_metrics,
    time_to_source,
)

SOURCE = (0.0, 0.0)
D0 = 3 * math.sqrt(2)  # thesis start (3, 3)


def straight_run(speed, t_end=300.0, dt=0.025, start=(3.0, 3.0), target=SOURCE):
    """Constant speed along the line from `start` toward `target`, stopping there."""
    t = np.arange(0.0, t_end + dt / 2, dt)
    start, target = np.asarray(start), np.asarray(target)
    length = np.linalg.norm(target - start)
    s = np.minimum(speed * t, length)
    return t, start + np.outer(s / length, target - start)


@pytest.mark.parametrize("speed", [0.05, 0.0317, 1.0])
def test_straight_line_time_and_path_length_are_exact(speed):
    """Arrival at distance 0.1 is (D0 - 0.1)/speed s and D0 - 0.1 m: relative error 1e-12,
    also when the arrival falls between samples."""
    t, p = straight_run(speed)
    assert time_to_source(t, p, SOURCE) == pytest.approx((D0 - 0.1) / speed, rel=1e-12)
    assert path_length_to_source(t, p, SOURCE) == pytest.approx(D0 - 0.1, rel=1e-12)
    assert convergence(t, p, SOURCE) == 0.1  # stays inside after arrival
    assert final_distance(p, SOURCE) == pytest.approx(0.0, abs=1e-12)


def test_chord_entry_is_exact():
    """A line at closest distance 0.06 enters the 0.1 disc at x = -0.08 (chord geometry)."""
    t = np.linspace(0.0, 10.0, 7)  # coarse: entry falls inside a long segment
    p = np.c_[-2.0 + 0.4 * t, np.full_like(t, 0.06)]
    assert time_to_source(t, p, SOURCE) == pytest.approx((2.0 - 0.08) / 0.4, rel=1e-12)
    assert path_length_to_source(t, p, SOURCE) == pytest.approx(2.0 - 0.08, rel=1e-12)


def test_start_inside_and_radius_option():
    t, p = straight_run(0.5, t_end=2.0, start=(0.05, 0.0))
    assert time_to_source(t, p, SOURCE) == 0.0
    assert path_length_to_source(t, p, SOURCE) == 0.0
    t, p = straight_run(0.5)
    assert time_to_source(t, p, SOURCE, radius=1.0) == pytest.approx((D0 - 1.0) / 0.5, rel=1e-12)


def test_convergence_is_max_distance_after_arrival():
    """Enter at 0.1 m, overshoot to 0.3 m, come back: convergence 0.3 (exact sample)."""
    x = np.concatenate(
        [np.linspace(1.0, 0.0, 101), np.linspace(0.0, -0.3, 31), np.linspace(-0.3, 0.0, 31)]
    )
    p, t = np.c_[x, np.zeros_like(x)], np.arange(x.size) * 0.1
    assert convergence(t, p, SOURCE) == pytest.approx(0.3, rel=1e-15)
    assert final_distance(p, SOURCE) == pytest.approx(0.0, abs=1e-15)
    assert run_metrics(t, p, SOURCE).outcome is Outcome.REACHED


def test_never_arriving_gives_none_and_timeout_or_stuck():
    t, p = straight_run(0.01)  # 3 m in 300 s: still on its way
    assert time_to_source(t, p, SOURCE) is None
    assert path_length_to_source(t, p, SOURCE) is None
    assert convergence(t, p, SOURCE) is None
    assert classify_outcome(t, p, SOURCE) is Outcome.TIMEOUT
    # circling at 1 m from the source: no progress in the last 30 s
    circle = np.c_[np.cos(0.2 * t), np.sin(0.2 * t)]
    assert classify_outcome(t, circle, SOURCE) is Outcome.STUCK
    # halted after 100 s
    halted = straight_run(0.02, t_end=100.0)[1][-1]
    assert classify_outcome(t, np.broadcast_to(halted, (t.size, 2)), SOURCE) is Outcome.STUCK
    # shorter than the window: no verdict of stuck
    assert classify_outcome(t[:100], circle[:100], SOURCE) is Outcome.TIMEOUT
    m = run_metrics(t, p, SOURCE)
    assert m.outcome is Outcome.TIMEOUT
    assert m.total_path_length == pytest.approx(3.0, rel=1e-12)
    assert m.final_distance == pytest.approx(D0 - 3.0, rel=1e-12)


def test_path_length_and_distance():
    assert path_length([[0.0, 0.0], [3.0, 4.0], [3.0, 0.0]]) == 9.0
    np.testing.assert_allclose(
        distance_to_source([[3.0, 4.0], [1.0, 1.0]], (1.0, 0.0)), [math.hypot(2, 4), 1.0]
    )
    # poses (n, 3) are accepted, heading ignored
    t, p = straight_run(0.5)
    poses = np.c_[p, np.full(len(p), 7.0)]
    assert time_to_source(t, poses, SOURCE) == time_to_source(t, p, SOURCE)


def test_path_consistency_of_parallel_lines():
    """Runs offset by +-a from a common line: the std across runs is a (population) or
    a sqrt(2) (ddof=1) at every sample; identical runs give 0."""
    t = np.linspace(0.0, 10.0, 101)
    runs = [(t, np.c_[t, np.full_like(t, dy)]) for dy in (-0.25, 0.25)]
    for alignment in ("arc-length", "time-fraction", "time"):
        assert path_consistency(runs, (50.0, 50.0), alignment=alignment) == pytest.approx(0.25)
    assert path_consistency(runs, (50.0, 50.0), ddof=1) == pytest.approx(0.25 * math.sqrt(2))
    assert path_consistency([runs[0]] * 3, (50.0, 50.0)) == pytest.approx(0.0, abs=1e-12)


def test_path_consistency_alignment_choices_differ_as_documented():
    """Same straight path at two speeds: identical by arc length or time fraction, apart by
    time.  At t = 14.0 (end of the shorter run) they are (0.3 - 0.15) * 14 m apart, std half."""
    slow, fast = straight_run(0.15, t_end=30.0), straight_run(0.3, t_end=30.0)
    runs = [slow, fast]
    assert path_consistency(runs, SOURCE, alignment="arc-length") == pytest.approx(0, abs=1e-12)
    assert path_consistency(runs, SOURCE, alignment="time-fraction") == pytest.approx(0, abs=1e-12)
    t_fast = (D0 - 0.1) / 0.3
    gap = (0.3 - 0.15) * t_fast
    assert path_consistency(runs, SOURCE, alignment="time") == pytest.approx(gap / 2, rel=1e-9)


def test_ensemble_metrics_means_and_convergence_aggregate():
    speeds = [0.05, 0.1, 0.2]
    runs = [straight_run(s) for s in speeds]
    m = ensemble_metrics(runs, SOURCE)
    assert m.n_reached == 3
    assert m.time_to_source == pytest.approx(np.mean([(D0 - 0.1) / s for s in speeds]), rel=1e-12)
    assert m.path_length == pytest.approx(D0 - 0.1, rel=1e-12)
    assert m.convergence == 0.1
    assert m.path_consistency == pytest.approx(0.0, abs=1e-12)
    assert [r.outcome for r in m.runs] == [Outcome.REACHED] * 3
    overshoot = np.concatenate([np.linspace(1.0, 0.0, 11), np.linspace(0.0, 0.5, 6)])
    with_overshoot = (np.arange(17.0), np.c_[overshoot, 0 * overshoot])
    mixed = [runs[0], with_overshoot, straight_run(0.001)]
    m = ensemble_metrics(mixed, SOURCE)
    assert m.n_reached == 2 and m.convergence == pytest.approx(0.5)
    assert ensemble_metrics(mixed, SOURCE, convergence_aggregate="mean").convergence == (
        pytest.approx(0.3)
    )
    none = ensemble_metrics([straight_run(0.001)], SOURCE)
    assert none.time_to_source is none.path_length is none.convergence is None
    assert none.path_consistency is None


def test_bad_arguments():
    t, p = straight_run(0.5)
    with pytest.raises(ValueError, match=r"`positions` must have shape \(12001, 2\)"):
        time_to_source(t, p[:-1], SOURCE)
    with pytest.raises(ValueError, match="`t` must be non-decreasing"):
        time_to_source(t[::-1], p, SOURCE)
    with pytest.raises(ValueError, match="at least 2 runs"):
        path_consistency([(t, p)], SOURCE)
    with pytest.raises(ValueError, match="alignment must be"):
        path_consistency([(t, p)] * 2, SOURCE, alignment="index")
    with pytest.raises(ValueError, match="convergence_aggregate must be"):
        ensemble_metrics([(t, p)] * 2, SOURCE, convergence_aggregate="median")
    with pytest.raises(ValueError, match="stuck_window must be > 0"):
        classify_outcome(t, p, SOURCE, stuck_window=0.0)
