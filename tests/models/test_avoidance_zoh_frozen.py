"""The 40 Hz HAF leader against frozen outputs of its first implementation.

``haf_zoh_frozen.npz`` holds what the controller and a 200-step ensemble run
returned, before the leader's hot path was optimised, on random batches drawn
here from fixed seeds (vehicles within 0.6-4 m of the obstacle, so every branch
of Algorithm 1 and of the clearances is taken). Optimisations of the NumPy path
must keep these outputs, to the rounding of NumPy's transcendental functions:
their last bit depends on the CPU (NumPy dispatches ``sin``, ``arctan2``, ...
to SIMD kernels by the instruction sets it finds, AVX2 or AVX-512), so one
sample is held to ``SAMPLE_RTOL`` and a run to ``RUN_ATOL``, the modes exactly.
The moving average's ring of ``phi`` is read and written here in the frozen
layout, oldest first. Regenerate only for a deliberate change of results:
``python -m tests.models.test_avoidance_zoh_frozen``.
"""

from pathlib import Path

import numpy as np
import pytest

from hybrid import simulate_ensemble
from models.avoidance import (
    HafParameters,
    haf_zoh_controller_state,
    haf_zoh_leader,
    phi_window_order,
)
from models.source_seeking import SourceSeekingParameters

FROZEN = Path(__file__).with_name("haf_zoh_frozen.npz")
CENTER, RADIUS = (3.0, 3.0), 0.5

#: (phi_filter, evaluate_at, rotate, ratio_costs, noise_std): every option at least once.
CONFIGS = {
    "first_sensor_lines_positive": ("first-order", "sensor", "lines", "positive", 0.0),
    "average_sensor_lines_positive": ("moving-average", "sensor", "lines", "positive", 0.0),
    "first_centre_figure_printed": ("first-order", "centre", "figure", "printed", 0.0),
    "average_centre_lines_printed": ("moving-average", "centre", "lines", "printed", 0.0),
    "first_sensor_figure_noise": ("first-order", "sensor", "figure", "positive", 0.05),
}


def _leader(name: str, seed: int):
    phi_filter, evaluate_at, rotate, ratio_costs, noise_std = CONFIGS[name]
    seeking = SourceSeekingParameters(
        sensor="oscillating", omega=20, h=1, c=80, alpha=1.8, R=0.1, b=0.0, V_c=0.1,
        noise_std=noise_std,
    )  # fmt: skip
    haf = HafParameters(
        kappa=3.0, mu=1e4 + 0.5, lam=0.5, phi_samples=40, phi_filter=phi_filter,
        evaluate_at=evaluate_at, rotate=rotate, ratio_costs=ratio_costs,
    )  # fmt: skip
    rng = np.random.default_rng(seed) if noise_std > 0 else None
    return haf_zoh_leader(seeking, haf, CENTER, RADIUS, rng=rng), seeking, haf


def _batch(n: int, seed: int):
    """Poses around the obstacle, random controller states, a sample number."""
    rng = np.random.default_rng(seed)
    angle, distance = rng.uniform(0, 2 * np.pi, n), rng.uniform(0.6, 4.0, n)
    poses = np.stack(
        [3 + distance * np.cos(angle), 3 + distance * np.sin(angle), rng.uniform(-9, 9, n)],
        axis=-1,
    )
    return poses, rng


def _ring(xc: np.ndarray, k: int) -> np.ndarray:
    """The frozen layout ``(y_prev, s_prev, q, phi_1..phi_N)`` (window oldest first, as
    at sample ``k``) in the leader's ``(y_prev, s_prev, q, phi_sum, ring)``."""
    window = xc[:, 3:]
    ring = np.empty_like(window)
    ring[:, phi_window_order(k, window.shape[1])] = window
    return np.column_stack([xc[:, :3], window.sum(axis=1), ring])


def _frozen_layout(memory: np.ndarray, k: int) -> np.ndarray:
    """The leader's state as found at sample ``k`` in the frozen layout (no sum)."""
    ring = memory[:, 4:]
    return np.column_stack([memory[:, :3], ring[:, phi_window_order(k, ring.shape[1])]])


def _outputs(name: str) -> dict[str, np.ndarray]:
    """The controller on a random batch (its state drawn at random), and a short run.

    The moving average's states are written and read in the frozen layout
    (:func:`_ring`, :func:`_frozen_layout`)."""
    leader, seeking, haf = _leader(name, 1)
    ring = haf.phi_filter == "moving-average"
    poses, rng = _batch(128, 2)
    xc = haf_zoh_controller_state(poses, seeking, haf, CENTER)
    if ring:
        xc = np.delete(xc, 3, axis=1)
    xc[:, 0:2] = rng.normal(size=(len(poses), 2))
    xc[:, 2] = rng.integers(0, 3, len(poses))
    xc[:, 3:] += rng.normal(scale=0.3, size=xc[:, 3:].shape)
    at = {k: _ring(xc, k) if ring else xc for k in (0, 7)}
    memory, u = leader.controller(at[7], poses, 7 * seeking.T, 7)
    first_memory, first_u = leader.controller(at[0], poses, 0.0, 0)
    leader, _, _ = _leader(name, 1)  # a fresh noise stream for the run
    run = simulate_ensemble(
        leader, poses, haf_zoh_controller_state(poses, seeking, haf, CENTER), n_samples=200,
        record_every=None,
    )  # fmt: skip
    final = run.controller_final
    if ring:
        memory, first_memory = _frozen_layout(memory, 8), _frozen_layout(first_memory, 1)
        final = _frozen_layout(final, 200)
    return {
        "memory": memory,
        "u": u,
        "first_memory": first_memory,
        "first_u": first_u,
        "plant_final": run.plant_final,
        "controller_final": final,
    }


#: One sample (the ``memory`` and ``u`` keys): a few ulps of the states (|x| <= 500)
#: from the last bit of ``sin``/``cos``/``arctan2`` (measured: 2.2e-15 relative
#: between NumPy's AVX2 and AVX-512 kernels).
SAMPLE_RTOL = 1e-13
#: A 200-sample run: those ulps, and the moving average's running sum (which rounds
#: differently from the first implementation's sum of the whole window, by
#: <= 2 N eps max|phi|), grow through the filters and the plant; measured 2.5e-7 with
#: noise (its draws move the oscillation) and 3e-9 without. Modes stay equal.
RUN_ATOL = 1e-5


@pytest.mark.boundary
@pytest.mark.parametrize("name", CONFIGS)
def test_the_leader_gives_its_frozen_outputs(name):
    frozen = np.load(FROZEN)
    for key, value in _outputs(name).items():
        expected, message = frozen[f"{name}.{key}"], f"{name}.{key}"
        if key in ("plant_final", "controller_final"):
            np.testing.assert_allclose(value, expected, rtol=0, atol=RUN_ATOL, err_msg=message)
        else:
            scale = np.maximum(np.abs(expected), 1.0)
            np.testing.assert_array_less(np.abs(value - expected), SAMPLE_RTOL * scale, message)
        if key in ("memory", "first_memory", "controller_final"):
            np.testing.assert_array_equal(value[:, 2], expected[:, 2], err_msg=f"{message} modes")


def freeze() -> None:
    """Write the current implementation's outputs to ``haf_zoh_frozen.npz``."""
    arrays = {f"{n}.{k}": v for n in CONFIGS for k, v in _outputs(n).items()}
    np.savez_compressed(FROZEN, **arrays)


if __name__ == "__main__":
    freeze()
