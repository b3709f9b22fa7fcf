"""The avoidance figure: what it draws, checked on hand-made runs (no simulation).

The partition lines of Fig. 4-7 are evaluated by hand: obstacle (3, 3), r = 0.5,
h = 0.5 and the source at the origin put the box's corner towards the robot at
(4, 4); the lines at pi/4 to line M there are x = 4 and y = 4, and they meet the
perimeter kappa = 3 at 3 + sqrt(9 - 1).
"""

import dataclasses

import numpy as np
import pytest

from analysis.avoidance import (
    MAX_MODE_RUNS,
    AvoidanceRuns,
    avoidance_figure,
    avoidance_metrics,
    run_context,
)
from models.avoidance import get_avoidance_preset

END = 3.0 + np.sqrt(8.0)


def _runs(name, n_runs, **how):
    """Straight runs from (6, 6) towards the source at 0.1 m/s: the first drives into
    the obstacle, the others pass beside it; q is 0 outside kappa and 2 within."""
    preset = dataclasses.replace(get_avoidance_preset(name), n_runs=n_runs)
    t = np.arange(0.0, 60.0, 0.025)
    runs = []
    for i in range(n_runs):
        start = np.array([6.0, 6.0 + 0.8 * i])
        direction = -start / np.hypot(*start)
        xy = start + 0.1 * t[:, None] * direction
        poses = np.c_[xy, np.full(len(t), np.arctan2(direction[1], direction[0]))]
        inside = np.hypot(*(xy - 3.0).T) <= 3.0
        q = np.where(inside, 2.0, 0.0) if preset.law == "haf" else None
        runs.append((t, poses, q))
    settings = {"model": "zoh", "engine": "ensemble", "sensing": "analytic"} | how
    return AvoidanceRuns(preset, runs=tuple(runs), **settings)


def _figure(runs):
    metrics = [avoidance_metrics(runs.preset, t, p, q) for t, p, q in runs.runs]
    return avoidance_figure(runs, metrics), metrics


def test_the_title_says_how_the_runs_were_made():
    runs = _runs("fig4-13", 1, tracking=True, plant="drive")
    fig, _ = _figure(runs)
    title = fig.get_suptitle()
    assert title.startswith("Figure 4-13 (fig4-13): ")
    expected = "zoh model, ensemble engine, sensing: analytic, tracked, ROSbot drive"
    assert title.endswith("\n" + expected) and runs.context == expected
    assert run_context("zoh", "simulate", "perfect", False, "kinematic") == (
        "zoh model, simulate engine, sensing: perfect"
    )


def test_the_partition_lines_are_those_of_fig_4_7_evaluated_by_hand():
    fig, _ = _figure(_runs("fig4-13", 1))
    paths = fig.axes[0]
    lines = {line.get_label(): line.get_xydata() for line in paths.get_lines()}
    np.testing.assert_allclose(lines["line of O1 (phi = 0)"], [[4.0, 4.0], [4.0, END]], atol=1e-12)
    np.testing.assert_allclose(lines["line of O2 (phi = 0)"], [[4.0, 4.0], [END, 4.0]], atol=1e-12)


def test_a_crash_is_marked_where_the_run_was_cut():
    runs = _runs("figB-1", 2)
    fig, metrics = _figure(runs)
    crash = metrics[0]
    assert crash.outcome.value == "crashed"
    _, poses, _ = runs.runs[0]
    markers = [ln for ln in fig.axes[0].get_lines() if ln.get_marker() == "x"]
    assert len(markers) == sum(m.outcome.value == "crashed" for m in metrics)
    np.testing.assert_array_equal(markers[0].get_xydata()[0], poses[crash.samples - 1, :2])
    # the path stops at the crash: a kinematic model would drive on through the obstacle
    path = fig.axes[0].get_lines()[0].get_xydata()
    assert len(path) == crash.samples


@pytest.mark.parametrize("n_runs", [1, MAX_MODE_RUNS + 2])
def test_the_modes_panel_draws_q_of_the_first_runs(n_runs):
    runs = _runs("figB-5", n_runs)
    fig, _ = _figure(runs)
    modes = fig.axes[1]
    steps = modes.get_lines()
    assert len(steps) == min(n_runs, MAX_MODE_RUNS)
    for line, (_, _, q) in zip(steps, runs.runs, strict=False):
        np.testing.assert_array_equal(line.get_xydata()[:, 1], q)
    assert ("of" in modes.get_title()) == (n_runs > MAX_MODE_RUNS)


def test_a_law_without_modes_shows_the_distance_to_the_source():
    runs = _runs("figB-3", 1)
    fig, _ = _figure(runs)
    _, poses, _ = runs.runs[0]
    (line,) = fig.axes[1].get_lines()
    np.testing.assert_allclose(line.get_xydata()[:, 1], np.hypot(*poses[:, :2].T), rtol=1e-12)
