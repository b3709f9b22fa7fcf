"""Outcomes of obstacle runs: the ROSbot footprint's contact, the safety region, the modes."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from analysis.avoidance import (
    avoidance_metrics,
    failed,
    mode_switches,
    safety_clearance,
    summary,
    time_in_mode,
)
from analysis.metrics import ROSBOT_FOOTPRINT, Outcome, first_contact, footprint_clearance
from models.avoidance import get_avoidance_preset

LENGTH, WIDTH = ROSBOT_FOOTPRINT


def _sampled_rectangle(pose, n=236):
    """Points filling the footprint (an independent rendering of the rectangle)."""
    u, v = np.meshgrid(
        np.linspace(-LENGTH / 2, LENGTH / 2, n), np.linspace(-WIDTH / 2, WIDTH / 2, n)
    )
    c, s = np.cos(pose[2]), np.sin(pose[2])
    return np.c_[pose[0] + c * u.ravel() - s * v.ravel(), pose[1] + s * u.ravel() + c * v.ravel()]


@settings(max_examples=40, deadline=None)
@given(
    x=st.floats(-1.0, 1.0),
    y=st.floats(-1.0, 1.0),
    theta=st.floats(-np.pi, np.pi),
    radius=st.floats(0.05, 0.6),
)
def test_footprint_clearance_is_the_gap_to_a_densely_sampled_rectangle(x, y, theta, radius):
    # the filled rectangle sampled every 1 mm: the nearest sample is within 0.71 mm of the
    # nearest point of the rectangle, so the gap (or contact) agrees to that
    pose = np.array([x, y, theta])
    points = _sampled_rectangle(pose)
    gap = np.hypot(points[:, 0], points[:, 1]).min() - radius  # obstacle at the origin
    clearance = float(footprint_clearance(pose, (0.0, 0.0), radius))
    if gap > 0:
        assert clearance == pytest.approx(gap, abs=7.1e-4)
    else:
        assert clearance <= 7.1e-4


def test_footprint_is_long_along_the_heading():
    # obstacle of radius 0.5 centred 1 m ahead, then 1 m to the side
    ahead = footprint_clearance([0.0, 0.0, 0.0], (1.0, 0.0), 0.5)
    side = footprint_clearance([0.0, 0.0, 0.0], (0.0, 1.0), 0.5)
    assert ahead == pytest.approx(0.5 - LENGTH / 2, abs=1e-15)
    assert side == pytest.approx(0.5 - WIDTH / 2, abs=1e-15)
    # a corner at 45 degrees
    corner = np.hypot(LENGTH / 2, WIDTH / 2)
    d = 1.0 + corner
    at = (d * LENGTH / 2 / corner, d * WIDTH / 2 / corner)
    assert footprint_clearance([0.0, 0.0, 0.0], at, 1.0) == pytest.approx(0.0, abs=1e-12)


def test_footprint_clearance_rejects_bad_shapes():
    with pytest.raises(ValueError, match=r"`poses` must have shape \(\.\.\., 3\)"):
        footprint_clearance([0.0, 0.0], (1.0, 0.0), 0.5)
    with pytest.raises(ValueError, match="`footprint` must be two lengths > 0"):
        footprint_clearance([0.0, 0.0, 0.0], (1.0, 0.0), 0.5, footprint=(0.2, 0.0))


def test_first_contact_is_the_first_non_positive_clearance():
    assert first_contact([0.2, 0.0, -0.1]) == 1
    assert first_contact(np.ones(5)) is None


def _straight(t, start, heading, speed=0.1):
    return np.c_[
        start[0] + speed * t * np.cos(heading),
        start[1] + speed * t * np.sin(heading),
        np.full_like(t, heading),
    ]


def test_a_run_into_the_obstacle_is_cut_at_contact_and_classed_crashed():
    preset = get_avoidance_preset("figB-1")
    t = np.linspace(0.0, 100.0, 4001)
    m = avoidance_metrics(preset, t, _straight(t, (6.0, 6.0), -3 * np.pi / 4))
    contact = (3 * np.sqrt(2) - 0.5 - LENGTH / 2) / 0.1
    assert m.outcome is Outcome.CRASHED
    assert contact <= m.crash_time < contact + 0.025 + 1e-12
    assert m.samples == np.searchsorted(t, m.crash_time) + 1
    assert -0.1 * 0.025 <= m.min_clearance <= 0.0
    assert m.seeking.time_to_source is None  # the cut run never reaches the source
    assert m.safety_clearance is None and m.mode_switches is None


def test_a_run_past_the_obstacle_reaches_and_keeps_its_clearance():
    preset = get_avoidance_preset("figB-3")
    t = np.linspace(0.0, 100.0, 4001)
    poses = _straight(t, (6.0, 0.0), np.pi)  # along y = 0: 3 m from the centre at closest
    m = avoidance_metrics(preset, t, poses)
    assert m.outcome is Outcome.REACHED
    assert m.min_clearance == pytest.approx(3.0 - 0.5 - WIDTH / 2, abs=1e-12)
    assert m.safety_clearance == pytest.approx(3.0 - 1.0, abs=1e-12)  # disc of r + h_apf = 1
    assert m.entered_safety_region is False


def test_safety_region_of_the_haf_is_the_virtual_box_with_its_corner_towards_the_robot():
    preset = get_avoidance_preset("figB-5")
    # on line M, 0.1 m beyond the box corner at (4, 4)
    point = np.array([[4.0, 4.0]]) + 0.1 / np.sqrt(2)
    assert safety_clearance(preset, point)[0] == pytest.approx(0.1, abs=1e-12)
    assert safety_clearance(get_avoidance_preset("figB-1"), point) is None


def test_modes_switches_and_time_in_mode():
    assert mode_switches([0, 2, 1, 2, 0]) == 4
    assert mode_switches([0]) == 0
    assert time_in_mode([0.0, 2.0, 2.5, 3.0], [1, 1, 0, 2]) == {"0": 0.5, "1": 2.5, "2": 0.0}


def test_failure_and_summary_follow_the_thesis_count():
    t = np.linspace(0.0, 100.0, 4001)
    crash = avoidance_metrics(get_avoidance_preset("figB-4"), t, _straight(t, (6.0, 6.0), -2.356))
    past = avoidance_metrics(get_avoidance_preset("figB-4"), t, _straight(t, (6.0, 0.0), np.pi))
    preset = get_avoidance_preset("figB-4")  # counts runs that enter the safety region
    assert failed(preset, crash) and not failed(preset, past)
    counts = summary(preset, [crash, past])
    assert counts["n_crashed"] == 1 and counts["n_reached"] == 1
    assert counts["n_entered_safety_region"] == 1 and counts["n_failed"] == 1
    assert counts["failure"] == "entered safety region"
