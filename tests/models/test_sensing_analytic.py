"""The analytic scan model against ray casting + extraction; perfect sensing; the Sensing front.

Agreement is checked where the analytic model claims it: every circle's
nearest point at least ``range_min`` away (plus a margin), and circles far
enough apart that their points never form one group. There, noise-free, both
compute the circle of Eq. (4-2.4) from the same two end points, so the
tolerance is rounding: 1e-9 m.
"""

import math

import numpy as np
import pytest

from models.sensing import (
    ROSBOT_GAZEBO,
    RPLIDAR_A2,
    Extraction,
    Lidar,
    Sensing,
    analytic_detections,
    detections_to_world,
    perfect_detections,
    visible_arcs,
)

CIRCLES = np.array([[0.0, 0.0, 0.5], [3.0, 3.0, 0.3], [-3.0, 2.0, 0.15]])
LIDARS = {
    "rplidar_a2": Lidar(noise_std=0.0),
    "rosbot_gazebo": Lidar(n_rays=400, range_min=0.2, range_max=16.0, noise_std=0.0),
    "half_circle_coarse": Lidar(n_rays=100, fov=math.pi, noise_std=0.0),
    "short_range_fine": Lidar(n_rays=1000, range_max=3.0, noise_std=0.0, mount=(0.05, 0.0)),
}


def _sorted(detections):
    d = detections[np.isfinite(detections[:, 2])]
    return d[np.argsort(np.hypot(d[:, 0], d[:, 1]), kind="stable")]


def _random_poses(rng, n):
    poses = np.column_stack([rng.uniform(-6, 6, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    clearance = np.hypot(*(poses[:, None, :2] - CIRCLES[None, :, :2]).transpose(2, 0, 1))
    clearance -= CIRCLES[:, 2]
    return poses[(clearance > 0.3).all(axis=1)]  # beyond range_min + mount of every lidar


@pytest.mark.parametrize("name", list(LIDARS))
def test_analytic_model_matches_ray_casting_and_extraction(name, rng):
    lidar = LIDARS[name]
    poses = _random_poses(rng, 600)
    analytic = analytic_detections(lidar, poses, CIRCLES)
    pipeline = Extraction().extract(lidar, lidar.scan(poses, CIRCLES))
    assert np.isfinite(analytic[..., 2]).sum() > 300
    for a, p in zip(analytic, pipeline):
        a, p = _sorted(a), _sorted(p)
        assert a.shape == p.shape
        np.testing.assert_allclose(a, p, rtol=0, atol=1e-9)


def test_analytic_model_matches_at_the_scan_seam_and_with_parameters():
    lidar = Lidar(noise_std=0.0)
    extraction = Extraction(min_group_points=3, max_group_distance=0.05, radius_enlargement=0.1)
    headings = np.linspace(-np.pi, np.pi, 721)  # the obstacle crosses the +-pi seam
    poses = np.column_stack([np.full(721, 2.0), np.full(721, 1.0), headings])
    analytic = analytic_detections(lidar, poses, CIRCLES, extraction=extraction)
    pipeline = extraction.extract(lidar, lidar.scan(poses, CIRCLES))
    for a, p in zip(analytic, pipeline):
        np.testing.assert_allclose(_sorted(a), _sorted(p), rtol=0, atol=1e-9)


def test_analytic_model_drops_a_partly_hidden_circle_like_the_pipeline():
    lidar = Lidar(noise_std=0.0)
    circles = [[4.0, 0.0, 1.0], [2.0, 0.35, 0.15]]
    analytic = analytic_detections(lidar, [0.0, 0.0, 0.0], circles)
    pipeline = Extraction().extract(lidar, lidar.scan([0.0, 0.0, 0.0], circles))
    assert np.isnan(analytic[0]).all()  # slot 0, the obstacle, is hidden
    np.testing.assert_allclose(_sorted(analytic), _sorted(pipeline), atol=1e-9)


def test_with_noise_the_two_agree_in_distribution():
    poses = np.tile([6.0, 6.0, 0.3], (400, 1))
    circle = [[3.0, 3.0, 0.5]]
    analytic = analytic_detections(RPLIDAR_A2, poses, circle, rng=np.random.default_rng(1))[:, 0]
    pipeline = Sensing().detect(poses, circle, rng=np.random.default_rng(2))[:, 0]
    for column in range(3):
        a, p = analytic[:, column], pipeline[:, column]
        se = math.hypot(a.std(), p.std()) / math.sqrt(400)
        assert abs(a.mean() - p.mean()) < 5 * se + 1e-3
    # at the thesis's noise, the spread of the radius agrees within a factor 2 (the
    # pipeline's noisy interior can also move which points join the group)
    assert 0.5 < analytic[:, 2].std() / pipeline[:, 2].std() < 2.0


def test_analytic_model_refuses_what_it_cannot_know():
    with pytest.raises(ValueError, match=r"extraction\.segment_fit must be 'endpoints'"):
        analytic_detections(
            RPLIDAR_A2, [0.0, 0.0, 0.0], CIRCLES, extraction=Extraction(segment_fit="regression")
        )
    with pytest.raises(ValueError, match="merge False"):
        analytic_detections(RPLIDAR_A2, [0.0, 0.0, 0.0], CIRCLES, extraction=Extraction(merge=True))
    with pytest.raises(ValueError, match="`poses` must be finite"):
        analytic_detections(RPLIDAR_A2, [np.nan, 0.0, 0.0], CIRCLES)


def test_perfect_sensing_returns_the_true_circles_in_range():
    poses = np.array([[6.0, 6.0, -2.0], [0.0, 0.0, 0.0], [20.0, 0.0, 1.0]])
    detected = perfect_detections(ROSBOT_GAZEBO, poses, CIRCLES)
    world = detections_to_world(detected, poses)
    seen = np.isfinite(world[..., 2])
    expected = np.broadcast_to(CIRCLES, world.shape)
    np.testing.assert_allclose(world[seen], expected[seen], atol=1e-12)
    assert not seen[1, 0]  # the robot inside circle 0 does not see it
    distance = np.hypot(*(poses[:, None, :2] - CIRCLES[None, :, :2]).transpose(2, 0, 1))
    assert np.array_equal(seen[2], distance[2] - CIRCLES[:, 2] <= 16.0)


@pytest.mark.parametrize("model", ["raycast", "analytic", "perfect"])
def test_each_model_is_bit_for_bit_the_same_in_a_batch(model):
    rng = np.random.default_rng(8)
    poses = _random_poses(rng, 12)
    sensing = Sensing(model=model)
    batch = sensing.detect(poses, CIRCLES, rng=np.random.default_rng(5))
    one_rng = np.random.default_rng(5)
    single = np.stack([sensing.detect(p, CIRCLES, rng=one_rng) for p in poses])
    assert np.array_equal(batch, single, equal_nan=True)
    assert batch.shape[:-2] == (len(poses),) and batch.shape[-1] == 3


def test_the_sensing_front_validates_its_options():
    with pytest.raises(ValueError, match="`model` must be one of"):
        Sensing(model="sonar")
    with pytest.raises(TypeError, match="`lidar` must be a Lidar"):
        Sensing(lidar="rplidar")
    with pytest.raises(TypeError, match="`extraction` must be an Extraction"):
        Sensing(extraction={})


@pytest.mark.parametrize("name", list(LIDARS))
def test_visible_arcs_are_the_first_and_last_hitting_rays(name, rng):
    lidar = LIDARS[name]
    poses = _random_poses(rng, 300)
    for k, circle in enumerate(CIRCLES):
        arcs = visible_arcs(lidar, poses, CIRCLES)
        ranges = lidar.scan(poses, circle[None])
        mx = lidar.mount[0]  # on the heading axis in these lidars
        at = poses[:, :2] + mx * np.column_stack([np.cos(poses[:, 2]), np.sin(poses[:, 2])])
        D = np.hypot(*(circle[:2] - at).T)
        np.testing.assert_allclose(arcs.half_angle[:, k], np.arcsin(circle[2] / D), rtol=1e-12)
        for i, scan in enumerate(ranges):
            hits = np.flatnonzero(np.isfinite(scan))
            if len(hits) == 0:
                assert arcs.first_ray[i, k] == arcs.last_ray[i, k] == -1
                continue
            gaps = np.flatnonzero(np.diff(hits) > 1)  # a 360 deg arc across the seam
            first, last = (hits[gaps[0] + 1], hits[gaps[0]]) if len(gaps) else (hits[0], hits[-1])
            assert (arcs.first_ray[i, k], arcs.last_ray[i, k]) == (first, last)


def test_visible_arcs_of_a_circle_out_of_range_or_around_the_lidar():
    arcs = visible_arcs(RPLIDAR_A2, [0.0, 0.0, 0.0], [[20.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    assert arcs.first_ray.tolist() == arcs.last_ray.tolist() == [-1, -1]
    assert np.isnan(arcs.half_angle[1])
