"""The analytic scan model against frozen outputs of its first implementation.

``sensing_analytic_frozen.npz`` holds the detections :func:`analytic_detections`
returned, before its hot path was optimised, for random poses among three
circles (some within ``range_min``, some touching, some beyond range), with
and without noise, for a full and a partial field of view and a mounted
LiDAR. Optimisations must keep them to the bit. Regenerate only for a
deliberate change of results: ``python -m tests.models.test_sensing_analytic_frozen``.
"""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from models.sensing import Extraction, Lidar, Sensing, analytic_detections

FROZEN = Path(__file__).with_name("sensing_analytic_frozen.npz")
CIRCLES = np.array([[0.0, 0.0, 0.5], [3.0, 3.0, 0.3], [-3.0, 2.0, 0.15]])
LIDARS = {
    "rplidar_a2": Lidar(),
    "half_circle_coarse": Lidar(n_rays=100, fov=math.pi),
    "mounted_fine": Lidar(n_rays=1000, range_max=3.0, mount=(0.05, 0.0)),
}
EXTRACTIONS = {"default": Extraction(), "no_visibility": Extraction(circles_from_visibles=False)}


def _detections(lidar: str, extraction: str, noise: bool, backend="numpy") -> np.ndarray:
    rng = np.random.default_rng(5)
    poses = np.column_stack([rng.uniform(-6, 6, (600, 2)), rng.uniform(-9, 9, 600)])
    noise_rng = np.random.default_rng(6) if noise else None
    return analytic_detections(
        LIDARS[lidar], poses, CIRCLES, extraction=EXTRACTIONS[extraction], rng=noise_rng,
        backend=backend,
    )  # fmt: skip


CASES = [(lidar, extraction, noise) for lidar in LIDARS for extraction in EXTRACTIONS
         for noise in (False, True)]  # fmt: skip


@pytest.mark.boundary
@pytest.mark.parametrize("backend", ["numpy", "numba"])
@pytest.mark.parametrize(("lidar", "extraction", "noise"), CASES)
def test_the_analytic_model_gives_its_frozen_detections_to_the_bit(
    lidar, extraction, noise, backend
):
    if backend == "numba":
        pytest.importorskip("numba", reason="the compiled backend is the extra hybridkit[numba]")
    frozen = np.load(FROZEN)[f"{lidar}.{extraction}.{noise}"]
    np.testing.assert_array_equal(_detections(lidar, extraction, noise, backend), frozen)


def test_an_unknown_backend_is_refused_by_name():
    with pytest.raises(ValueError, match=r"`backend` must be one of \('numpy', 'numba'\)"):
        analytic_detections(LIDARS["rplidar_a2"], [0.0, 0.0, 0.0], CIRCLES, backend="cuda")
    with pytest.raises(ValueError, match=r"`backend` must be one of .*, got 'cuda'"):
        Sensing(model="analytic", backend="cuda")


def test_sensing_passes_its_backend_to_the_analytic_model():
    pytest.importorskip("numba", reason="the compiled backend is the extra hybridkit[numba]")
    poses = np.column_stack(
        [np.linspace(-5, 5, 50), np.linspace(5, -4, 50), np.linspace(-3, 3, 50)]
    )
    compiled = Sensing(model="analytic", backend="numba").detect(poses, CIRCLES)
    np.testing.assert_array_equal(compiled, Sensing(model="analytic").detect(poses, CIRCLES))
    assert np.isfinite(compiled[..., 2]).sum() > 50


def test_without_numba_the_compiled_backend_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba raises ModuleNotFoundError
    monkeypatch.delitem(sys.modules, "models.sensing._compiled", raising=False)
    with pytest.raises(ImportError, match=r"hybridkit\[numba\]"):
        analytic_detections(LIDARS["rplidar_a2"], [0.0, 0.0, 0.0], CIRCLES, backend="numba")


def freeze() -> None:
    """Write the current implementation's detections to ``sensing_analytic_frozen.npz``."""
    arrays = {f"{a}.{b}.{c}": _detections(a, b, c) for a, b, c in CASES}
    np.savez_compressed(FROZEN, **arrays)


if __name__ == "__main__":
    freeze()
