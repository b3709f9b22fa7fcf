"""The detections layout: frames, the nearest object, and the followers' distance and bearing."""

import math

import numpy as np
import pytest

from models.formation import range_bearing, relative_position
from models.sensing import (
    RPLIDAR_A2,
    Lidar,
    Sensing,
    detections_to_world,
    nearest_detection,
    perfect_detections,
)


def test_to_world_inverts_the_robot_frame_of_eq_5_2_1(rng):
    poses = np.column_stack([rng.uniform(-5, 5, (50, 2)), rng.uniform(-10, 10, 50)])
    circles = np.column_stack([rng.uniform(-5, 5, (4, 2)), rng.uniform(0.1, 0.6, 4)])
    robot = perfect_detections(Lidar(range_max=100.0), poses, circles)
    inside = np.isnan(robot[..., 2])
    # the robot-frame centre is Eq. (5-2.1)'s relative position
    expected = relative_position(poses[:, None, :], circles[None, :, :2])
    np.testing.assert_allclose(robot[..., :2][~inside], expected[~inside], atol=1e-12)
    world = detections_to_world(robot, poses)
    np.testing.assert_allclose(
        world[~inside], np.broadcast_to(circles, world.shape)[~inside], atol=1e-12
    )
    assert np.isnan(world[inside]).all()


def test_a_mounted_lidar_reports_from_the_robot_centre():
    mounted = Lidar(mount=(0.1, 0.05), noise_std=0.0)
    centred = Lidar(noise_std=0.0)
    pose = [1.0, 2.0, 0.4]
    circle = [[4.0, 3.0, 0.5]]
    np.testing.assert_allclose(
        perfect_detections(mounted, pose, circle),
        perfect_detections(centred, pose, circle),
        atol=1e-12,
    )
    # ray casting from the mount: the scan of a centred LiDAR at the mount's place,
    # shifted by the mount into the robot frame
    c, s = math.cos(0.4), math.sin(0.4)
    at_mount = [1.0 + 0.1 * c - 0.05 * s, 2.0 + 0.1 * s + 0.05 * c, 0.4]
    a = Sensing(lidar=mounted).detect(pose, circle)[0]
    b = Sensing(lidar=centred).detect(at_mount, circle)[0]
    np.testing.assert_allclose(a, b + np.array([0.1, 0.05, 0.0]), atol=1e-9)


def test_nearest_detection_is_the_nearest_surface_and_nan_when_none():
    detections = np.array(
        [
            [[3.0, 0.0, 1.5], [0.0, 2.0, 0.2], [np.nan] * 3],  # surfaces at 1.5 and 1.8
            [[np.nan] * 3] * 3,
        ]
    )
    nearest = nearest_detection(detections)
    np.testing.assert_array_equal(nearest[0], [3.0, 0.0, 1.5])
    assert np.isnan(nearest[1]).all()


def test_followers_get_distance_and_bearing_from_the_layout():
    # Appendix D: a follower at (6, 7.4142) heading to the source sees the leader at (6, 6)
    theta = -3 * math.pi / 4
    follower = [6.0, 6.0 + math.sqrt(2), theta]
    leader = [[6.0, 6.0, 0.15]]
    detected = perfect_detections(RPLIDAR_A2, follower, leader)
    z, psi = range_bearing(detected[..., :2])
    assert z[0] == pytest.approx(math.sqrt(2), abs=1e-12)
    assert psi[0] == pytest.approx(math.pi / 4, abs=1e-12)
    # the same from the ray-cast pipeline, within the fit's bias for a small circle
    z_scan, psi_scan = range_bearing(Sensing().detect(follower, leader)[:1, :2])
    assert abs(z_scan[0] - math.sqrt(2)) < 0.05 and abs(psi_scan[0] - math.pi / 4) < 0.02


def test_layout_errors_name_the_argument():
    with pytest.raises(ValueError, match=r"`detections` must have shape \(..., n_slots, 3\)"):
        nearest_detection([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="`poses` must be finite"):
        detections_to_world([[1.0, 2.0, 3.0]], [0.0, np.inf, 0.0])
