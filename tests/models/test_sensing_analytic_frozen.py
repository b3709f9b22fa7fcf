"""The analytic scan model against frozen outputs of its first implementation.

``sensing_analytic_frozen.npz`` holds the detections :func:`analytic_detections`
returned, before its hot path was optimised, for random poses among three
circles (some within ``range_min``, some touching, some beyond range), with
and without noise, for a full and a partial field of view and a mounted
LiDAR. Optimisations must keep them to the bit. Regenerate only for a
deliberate change of results: ``python -m tests.models.test_sensing_analytic_frozen``.
"""

import math
from pathlib import Path

import numpy as np
import pytest

from models.sensing import Extraction, Lidar, analytic_detections

FROZEN = Path(__file__).with_name("sensing_analytic_frozen.npz")
CIRCLES = np.array([[0.0, 0.0, 0.5], [3.0, 3.0, 0.3], [-3.0, 2.0, 0.15]])
LIDARS = {
    "rplidar_a2": Lidar(),
    "half_circle_coarse": Lidar(n_rays=100, fov=math.pi),
    "mounted_fine": Lidar(n_rays=1000, range_max=3.0, mount=(0.05, 0.0)),
}
EXTRACTIONS = {"default": Extraction(), "no_visibility": Extraction(circles_from_visibles=False)}


def _detections(lidar: str, extraction: str, noise: bool) -> np.ndarray:
    rng = np.random.default_rng(5)
    poses = np.column_stack([rng.uniform(-6, 6, (600, 2)), rng.uniform(-9, 9, 600)])
    noise_rng = np.random.default_rng(6) if noise else None
    return analytic_detections(
        LIDARS[lidar], poses, CIRCLES, extraction=EXTRACTIONS[extraction], rng=noise_rng
    )


CASES = [(lidar, extraction, noise) for lidar in LIDARS for extraction in EXTRACTIONS
         for noise in (False, True)]  # fmt: skip


@pytest.mark.parametrize(("lidar", "extraction", "noise"), CASES)
def test_the_analytic_model_gives_its_frozen_detections_to_the_bit(lidar, extraction, noise):
    frozen = np.load(FROZEN)[f"{lidar}.{extraction}.{noise}"]
    np.testing.assert_array_equal(_detections(lidar, extraction, noise), frozen)


def freeze() -> None:
    """Write the current implementation's detections to ``sensing_analytic_frozen.npz``."""
    arrays = {f"{a}.{b}.{c}": _detections(a, b, c) for a, b, c in CASES}
    np.savez_compressed(FROZEN, **arrays)


if __name__ == "__main__":
    freeze()
