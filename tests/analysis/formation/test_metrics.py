"""Formation metrics on hand-built runs: ISE (Eq. 5-4.1), events, regions, outcomes."""

import math

import numpy as np
import pytest

from analysis.formation import FormationRun, formation_metrics, formation_preset, ise_history
from models.formation import VIEW_NAMES, Region

T = 0.025


def _run(preset_name, poses, views=None):
    """A FormationRun of the given poses (K, 3, 3) and views (K - 1, 2, nv)."""
    preset = formation_preset(preset_name)
    k = len(poses)
    if views is None:
        views = np.zeros((k - 1, 2, len(VIEW_NAMES)))
        views[..., VIEW_NAMES.index("found")] = 1.0
    t = np.arange(k) * T
    return FormationRun(
        preset=preset,
        index=0,
        group=preset.group(),
        t=t,
        poses=np.asarray(poses, float),
        view_t=t[:-1],
        views=views,
        leader_mode=np.full(k - 1, np.nan),
        leader_phi=np.full(k - 1, np.nan),
        end_time=float(t[-1]),
        stopped=False,
    )


def _triangle(z, k=401, leader=(10.0, 10.0)):
    """Leader at rest facing +x; both followers at distance z, bearings +-pi/4."""
    lx, ly = leader
    poses = np.zeros((k, 3, 3))
    poses[:, 0] = [lx, ly, 0.0]
    # follower i sees the leader at bearing psi_i when it sits at leader - z (cos, sin)(psi_i)
    for i, psi in ((1, math.pi / 4), (2, -math.pi / 4)):
        poses[:, i] = [lx - z * math.cos(psi), ly - z * math.sin(psi), 0.0]
    return poses


def test_ise_of_a_constant_distance_error_is_its_square_times_the_time():
    # z = 2 for 10 s, bearing exact: ISE = (2 - 1.414)^2 * 10
    run = _run("fig6-1", _triangle(2.0))
    for f in (1, 2):
        assert ise_history(run, f)[-1] == pytest.approx((2.0 - 1.414) ** 2 * 10.0, rel=1e-12)


def test_ise_of_a_bearing_error_wraps_the_angle():
    # follower 1 turned by 0.3 rad sees the leader 0.3 rad off psi_d; turning it by a
    # further 2 pi leaves the ISE unchanged
    poses = _triangle(1.414)
    poses[:, 1, 2] = 0.3
    turned = poses.copy()
    turned[:, 1, 2] += 2 * math.pi
    a, b = ise_history(_run("fig6-1", poses), 1), ise_history(_run("fig6-1", turned), 1)
    assert a[-1] == pytest.approx(0.3**2 * 10.0, rel=1e-9)
    np.testing.assert_allclose(a, b, rtol=1e-12)


def test_at_the_desired_slot_the_ise_is_zero_and_nothing_touches():
    m = formation_metrics(_run("fig6-1", _triangle(1.414)))
    assert [f.ise for f in m.followers] == pytest.approx([0.0, 0.0], abs=1e-20)
    assert m.collisions == () and m.min_inter_robot_distance == pytest.approx(1.414)
    assert m.robot_outcomes == ("timeout", "timeout", "timeout")  # the leader is not at the source


def test_a_follower_overlapping_the_obstacle_crashed_and_one_touching_a_robot_collided():
    poses = _triangle(1.414)
    poses[-1, 1, :2] = [3.0, 3.0 + 0.5 + 0.1]  # body (0.155) overlaps the 0.5 m obstacle
    m = formation_metrics(_run("fig6-1", poses))
    assert m.robot_outcomes[1] == "crashed" and m.outcome == "crashed"
    assert m.followers[0].min_obstacle_clearance == pytest.approx(0.1 - 0.155)
    poses = _triangle(1.414)
    poses[-1, 2, :2] = poses[-1, 0, :2] + [0.2, 0.0]  # 0.2 m apart, < 2 x 0.155
    m = formation_metrics(_run("fig6-1", poses))
    assert m.robot_outcomes[0] == m.robot_outcomes[2] == "collided" and m.outcome == "collided"
    assert m.collisions == ("leader", "follower 2")


def test_lost_and_mistaken_events_are_counted_as_rising_edges():
    poses = _triangle(1.414, k=11)
    views = np.zeros((10, 2, len(VIEW_NAMES)))
    found, mistaken = VIEW_NAMES.index("found"), VIEW_NAMES.index("mistaken")
    views[:, 0, found] = [1, 0, 0, 1, 1, 0, 1, 1, 1, 1]  # lost twice, 3 samples
    views[:, 1, found] = 1
    views[:, 1, mistaken] = [0, 1, 1, 0, 1, 0, 0, 0, 0, 1]  # mistaken 3 times, ending mistaken
    views[:, 0, VIEW_NAMES.index("region")] = [0, 1, 1, 1, 3, 3, 0, 0, 0, 0]
    m = formation_metrics(_run("fig6-1", poses, views))
    f1, f2 = m.followers
    assert (f1.leader_lost_events, f1.leader_lost_time) == (2, pytest.approx(3 * T))
    assert (f2.leader_mistaken_events, f2.leader_mistaken_time) == (3, pytest.approx(4 * T))
    assert f1.region_time == pytest.approx(
        {"FREE": 5 * T, "TF": 3 * T, "TB": 0.0, "SF": 2 * T, "SB": 0.0}
    )
    assert set(f1.region_time) == {r.name for r in Region}
    assert f1.outcome == "timeout" and f2.outcome == "lost" and m.outcome == "lost"


def test_a_leader_at_the_source_reached_it_and_so_did_the_followers_tracking_it():
    m = formation_metrics(_run("fig6-1", _triangle(1.414, leader=(0.0, 0.0))))
    assert m.leader_time_to_source == 0.0
    assert m.robot_outcomes == ("reached", "reached", "reached") and m.outcome == "reached"
