"""Chapter 3's compiled seeker (``models._seeker_compiled``) against the NumPy model.

Two readings of the kernel: with libm's cosine and sine (``exact``) it makes the NumPy
model's operations in their order, so it must equal :func:`models.seeker.zoh_seeker` on
the ensemble engine to the bit, at every sample of the whole horizon, chaotic or not;
with its SIMD polynomials it must agree to 1e-12 per sample over the loop's first,
non-chaotic second, and on the ensemble's statistics after that.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hybrid import MemberStreams
from models.drive import Drive
from models.seeker import seeker_backend, simulate_zoh_seeker, zoh_controller_state
from models.source_seeking import SourceSeekingParameters

pytest.importorskip("numba", reason="the compiled backend is the optional extra")

from models._seeker_compiled import cos_sin
from models._seeker_kernel import run_kernel

OSCILLATING = SourceSeekingParameters(
    sensor="oscillating", omega=20, h=1, c=80, alpha=1.8, R=0.1, b=0.0, V_c=0.1
)
FIXED = SourceSeekingParameters(
    sensor="fixed", omega=0.5, h=1, c=80, alpha=1.8, R=0.1, b=0.5, V_c=0.005
)
DRIVES = {
    "kinematic": None,
    "rate-limited": Drive(accel=0.3, angular_accel=3.0),  # the presets' drive
    "lagged": Drive(tau=0.1, accel=0.5),
}
CASES = [
    pytest.param(params, drive, id=f"{params.sensor}-{name}")
    for params in (FIXED, OSCILLATING)
    for name, drive in DRIVES.items()
]


def _poses(n, seed=1):
    rng = np.random.default_rng(seed)
    return np.c_[rng.uniform(4, 8, n), rng.uniform(4, 8, n), rng.uniform(-3, 3, n)]


def _both(params, drive, poses, n_samples, *, exact, streams=None, noise_seed=None):
    c0 = zoh_controller_state(poses, params, drive=drive)
    numpy_streams = None if noise_seed is None else MemberStreams(noise_seed)
    kernel_streams = None if noise_seed is None else MemberStreams(noise_seed)
    ours = simulate_zoh_seeker(
        params, poses, c0, n_samples=n_samples, drive=drive, backend="numpy",
        streams=numpy_streams,
    )  # fmt: skip
    compiled = run_kernel(
        params, drive, poses, c0, n_samples, record_every=1, workers=1,
        streams=kernel_streams, progress=None, exact=exact,
    )  # fmt: skip
    return ours, compiled


@pytest.mark.parametrize(("params", "drive"), CASES)
def test_with_libm_the_kernel_is_the_numpy_model_to_the_bit_at_every_sample(params, drive):
    ours, compiled = _both(params, drive, _poses(40), 2000, exact=True)  # 50 s, chaotic
    np.testing.assert_array_equal(compiled.plant, ours.plant)
    np.testing.assert_array_equal(compiled.controller_final, ours.controller_final)
    np.testing.assert_array_equal(compiled.input_final, ours.input_final)
    np.testing.assert_array_equal(compiled.t, ours.t)


def test_with_libm_the_noisy_kernel_draws_each_members_noise_as_the_model():
    noisy = dataclasses.replace(OSCILLATING, noise_std=0.01)
    ours, compiled = _both(noisy, DRIVES["rate-limited"], _poses(300), 500, exact=True,
                           noise_seed=7)  # fmt: skip
    np.testing.assert_array_equal(compiled.plant, ours.plant)


@pytest.mark.parametrize(("params", "drive"), CASES)
def test_the_simd_kernel_agrees_to_1e_12_per_sample_over_the_first_second(params, drive):
    ours, compiled = _both(params, drive, _poses(100), 40, exact=False)
    assert np.abs(compiled.plant - ours.plant).max() <= 1e-12
    assert np.abs(compiled.controller_final - ours.controller_final).max() <= 1e-11  # J ~ 20


def test_the_simd_kernel_agrees_to_1e_12_over_20_s_of_the_oscillating_sensor():
    # this loop (kinematic, Eq. 3-1.8) is not chaotic over its first tens of seconds
    ours, compiled = _both(OSCILLATING, None, _poses(100), 800, exact=False)
    assert np.abs(compiled.plant - ours.plant).max() <= 1e-12


def test_the_simd_kernel_gives_the_ensembles_statistics_after_300_s():
    poses = _poses(400, seed=12345)
    ours, compiled = _both(OSCILLATING, None, poses, 12000, exact=False)
    d_ours = np.hypot(*ours.plant_final[:, :2].T)
    d_compiled = np.hypot(*compiled.plant_final[:, :2].T)
    # chaotic near the source: members drift apart, their distribution does not
    assert abs(np.median(d_compiled) - np.median(d_ours)) < 0.02
    assert abs(np.mean(d_compiled < 1.0) - np.mean(d_ours < 1.0)) <= 0.02


@settings(max_examples=30, deadline=None)
@given(angle=st.floats(-1.6e6, 1.6e6, allow_nan=False))
def test_the_kernels_cosine_and_sine_are_within_one_ulp_of_libm(angle):
    c, s = cos_sin(angle, False)
    assert abs(c - math.cos(angle)) <= 2.3e-16 * max(1.0, abs(angle) * 1e-10)
    assert abs(s - math.sin(angle)) <= 2.3e-16 * max(1.0, abs(angle) * 1e-10)


@settings(max_examples=15, deadline=None)
@given(
    c=st.floats(1.0, 200.0),
    alpha=st.floats(0.1, 2.0),
    b=st.floats(-1.0, 1.0),
    h=st.floats(0.1, 5.0),
    sensor=st.sampled_from(["fixed", "oscillating"]),
    drive=st.sampled_from(list(DRIVES)),
    seed=st.integers(0, 2**16),
)
def test_the_kernel_is_the_numpy_model_for_any_tuning(c, alpha, b, h, sensor, drive, seed):
    params = SourceSeekingParameters(
        sensor=sensor, omega=20.0 if sensor == "oscillating" else 0.5, h=h, c=c,
        alpha=alpha, R=0.1, b=b, V_c=0.05,
    )  # fmt: skip
    ours, compiled = _both(params, DRIVES[drive], _poses(9, seed), 120, exact=True)
    np.testing.assert_array_equal(compiled.plant, ours.plant)


def test_workers_do_not_change_the_result():
    poses = _poses(1500)
    c0 = zoh_controller_state(poses, OSCILLATING)
    runs = [
        simulate_zoh_seeker(OSCILLATING, poses, c0, n_samples=100, backend="numba",
                            workers=w, record_every=None)
        for w in (1, 2)
    ]  # fmt: skip
    np.testing.assert_array_equal(runs[0].plant_final, runs[1].plant_final)


def test_the_history_keeps_every_record_every_th_sample_and_the_last():
    poses = _poses(5)
    c0 = zoh_controller_state(poses, OSCILLATING)
    for every in (1, 7, 10):
        run = simulate_zoh_seeker(OSCILLATING, poses, c0, n_samples=30, backend="numba",
                                  record_every=every)  # fmt: skip
        ref = simulate_zoh_seeker(OSCILLATING, poses, c0, n_samples=30, backend="numpy",
                                  record_every=every)  # fmt: skip
        np.testing.assert_array_equal(run.t, ref.t)
        assert run.plant.shape == ref.plant.shape
        np.testing.assert_allclose(run.plant, ref.plant, rtol=0, atol=1e-12)


def test_auto_runs_the_kernel_where_it_covers_the_loop():
    assert seeker_backend(OSCILLATING, backend="auto") == "numba"
    field = dataclasses.replace(OSCILLATING, field=_Cone())
    assert seeker_backend(field, backend="auto") == "numpy"
    with pytest.raises(ValueError, match="cannot run this loop: the kernel's field is"):
        seeker_backend(field, backend="numba")
    with pytest.raises(ValueError, match=r"command_rate=10\.0"):
        seeker_backend(OSCILLATING, drive=Drive(command_rate=10.0), backend="numba")
    far = np.array([[0.0, 0.0, 1.7e6]])
    with pytest.raises(ValueError, match="headings could reach"):
        seeker_backend(OSCILLATING, plant0=far, n_samples=10, backend="numba")


def test_bad_arguments_are_refused_before_the_kernel_runs():
    poses = _poses(3)
    c0 = zoh_controller_state(poses, OSCILLATING)
    with pytest.raises(ValueError, match=r"`backend` must be one of \('auto', 'numpy', 'numba'\)"):
        simulate_zoh_seeker(OSCILLATING, poses, c0, n_samples=10, backend="fortran")
    with pytest.raises(ValueError, match="`n_samples` must be an integer >= 0, got -1"):
        simulate_zoh_seeker(OSCILLATING, poses, c0, n_samples=-1, backend="numba")
    with pytest.raises(ValueError, match=r"`controller0` must have shape \(B, 2\)"):
        simulate_zoh_seeker(OSCILLATING, poses, c0[:, :1], n_samples=10, backend="numba")
    with pytest.raises(ValueError, match="All initial states must be finite"):
        simulate_zoh_seeker(OSCILLATING, poses * np.nan, c0, n_samples=10, backend="numba")


@dataclasses.dataclass(frozen=True)
class _Cone:
    """A field the kernel does not have: ``J = -|r - r*|``."""

    source: tuple = (0.0, 0.0)

    def value(self, x, y):
        return -np.hypot(x, y)

    def gradient(self, x, y):
        raise NotImplementedError
