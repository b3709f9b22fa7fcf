"""The implementation options of the Chapter 3 calibration: each changes what it claims."""

import dataclasses
import math

import control
import numpy as np
import pytest

from hybrid import simulate_ensemble
from models.drive import Drive
from models.seeker import zoh_controller_names, zoh_controller_state, zoh_seeker
from models.source_seeking import (
    SourceSeekingParameters,
    discrete_hpf_coefficients,
    discrete_hpf_step,
    es_inputs,
    sensor_angle,
)
from models.unicycle import UnicycleLimits, saturate

FIXED = SourceSeekingParameters(
    sensor="fixed", omega=0.5, h=1.0, c=80, alpha=1.8, R=0.1, b=0.5, V_c=0.005
)
OSCILLATING = SourceSeekingParameters(
    sensor="oscillating", omega=20, h=1.0, c=80, alpha=1.8, R=0.1, b=-0.25, V_c=0.05
)
POSES = np.array([[3.0, 3.0, -2.356], [-2.0, 4.0, 0.3], [4.0, -1.0, 3.0]])


def _run(loop, params, n=400, **kwargs):
    drive = kwargs.pop("drive", None)
    x0 = zoh_controller_state(POSES, params, drive=drive)
    return simulate_ensemble(loop, POSES, x0, n_samples=n, record_every=None, **kwargs)


@pytest.mark.parametrize(("h", "T_f"), [(1.0, 0.01), (5.0, 0.01), (0.5, 0.0125)])
def test_filter_period_gives_c2d_of_the_filter_at_that_period(h, T_f):
    # (z - 1)/(z - e^{-h T_f}) is c2d(s/(s+h), T_f): the 40 Hz loop iterates the T_f filter
    p = dataclasses.replace(FIXED, h=h, filter_period=T_f)
    c2d = control.c2d(control.tf([1, 0], [1, h]), T_f, "zoh")
    num, den = discrete_hpf_coefficients(p)
    np.testing.assert_allclose(num, np.ravel(c2d.num[0][0]), atol=1e-12)
    np.testing.assert_allclose(den, np.ravel(c2d.den[0][0]), atol=1e-12)
    # its response to a ramp J = k T settles at (T)/(1 - e^{-h T_f}), the T/T_f scale
    y = 0.0
    for k in range(1, 4000):
        y = discrete_hpf_step(y, k * p.T, (k - 1) * p.T, p)
    assert y == pytest.approx(p.T / (1.0 - math.exp(-h * T_f)), rel=1e-9)


def test_filter_period_none_is_the_sample_period():
    assert dataclasses.replace(FIXED, filter_period=FIXED.T).filter_pole == FIXED.filter_pole
    with pytest.raises(ValueError, match="`filter_period` must be > 0"):
        dataclasses.replace(FIXED, filter_period=0.0)


@pytest.mark.parametrize("params", [FIXED, OSCILLATING], ids=["fixed", "oscillating"])
def test_xi_scale_multiplies_xi_in_both_laws(params):
    scaled = dataclasses.replace(params, xi_scale=2.5)
    xi, t = np.array([-0.3, 0.01, 0.2]), np.array([0.0, 1.3, 7.0])
    np.testing.assert_allclose(es_inputs(xi, t, scaled), es_inputs(2.5 * xi, t, params), rtol=1e-15)
    with pytest.raises(ValueError, match="`xi_scale` must be > 0"):
        dataclasses.replace(params, xi_scale=0.0)


def test_dither_origin_shifts_the_dither_and_the_arm():
    t0 = 0.37
    shifted = dataclasses.replace(OSCILLATING, dither_t0=t0)
    t = np.linspace(0.0, 1.0, 7)
    np.testing.assert_allclose(sensor_angle(t, shifted), sensor_angle(t + t0, OSCILLATING))
    f = dataclasses.replace(FIXED, dither_t0=t0)
    for shifted_u, u in zip(es_inputs(0.1, t, f), es_inputs(0.1, t + t0, FIXED), strict=True):
        np.testing.assert_allclose(shifted_u, u, rtol=1e-15)
    # Eq. 3-1.4a by hand at t = 0 with the origin: alpha omega cos(omega t0) + c xi sin(omega t0)
    _, omega = es_inputs(0.1, 0.0, f)
    assert omega == pytest.approx(1.8 * 0.5 * math.cos(0.5 * t0) + 80 * 0.1 * math.sin(0.5 * t0))


def test_no_reverse_clips_v_at_zero_only():
    limits = UnicycleLimits(reverse=False)
    v, omega = saturate(np.array([-0.4, 0.3, 2.0]), np.array([-9.0, 1.0, 9.0]), limits)
    np.testing.assert_array_equal(v, [0.0, 0.3, 1.0])
    np.testing.assert_array_equal(omega, [-7.33, 1.0, 7.33])
    with pytest.raises(TypeError, match="`reverse` must be a bool"):
        UnicycleLimits(reverse="no")
    # in the loop: the oscillating sensor's b < 0 commands reversals; without reverse v >= 0
    params = dataclasses.replace(OSCILLATING, limits=limits)
    run = _run(zoh_seeker(params), params, n=200)
    assert np.all(run.input_final[:, 0] >= 0.0)
    free = _run(zoh_seeker(OSCILLATING), OSCILLATING, n=200)
    assert not np.allclose(free.plant_final, run.plant_final, atol=1e-3)


@pytest.mark.parametrize("name", ["h", "c", "xi_scale", "dither_t0", "filter_period"])
def test_vary_equals_separate_runs_to_rounding(name):
    values = {"h": (0.5, 5.0), "c": (40.0, 160.0), "xi_scale": (0.5, 2.0)}
    values |= {"dither_t0": (0.0, 0.3), "filter_period": (0.01, 0.025)}
    a, b = values[name]
    P = np.array([[a], [b], [a]])
    batch = _run(zoh_seeker(OSCILLATING, vary=(name,)), OSCILLATING, parameters=P)
    for i, value in enumerate(P[:, 0]):
        params = dataclasses.replace(OSCILLATING, **{name: value})
        alone = _run(zoh_seeker(params), params)
        np.testing.assert_allclose(batch.plant_final[i], alone.plant_final[i], atol=1e-12)


def test_vary_refuses_unknown_names_and_drive_names_without_a_drive():
    with pytest.raises(ValueError, match="`vary` must name distinct entries"):
        zoh_seeker(FIXED, vary=("gain",))
    with pytest.raises(ValueError, match="drive is None"):
        zoh_seeker(FIXED, vary=("tau",))


def test_kinematic_drive_is_the_plain_loop():
    # Drive() passes the commands through: same bits as no drive
    plain = _run(zoh_seeker(FIXED), FIXED)
    driven = _run(zoh_seeker(FIXED, drive=Drive()), FIXED, drive=Drive())
    np.testing.assert_array_equal(plain.plant_final, driven.plant_final)


def test_a_10_hz_drive_holds_each_command_for_four_samples():
    drive = Drive(command_rate=10.0)
    names = zoh_controller_names(drive=drive)
    assert names == ("y_prev", "J_prev", "v_a", "Omega_a", "v_cmd", "Omega_cmd")
    latched = []  # the command the drive holds after sample k - 1, seen at sample k

    def observe(k, t, xp, xc, members):
        if k > 0:
            latched.append(xc[:, 4].copy())

    _run(zoh_seeker(FIXED, drive=drive), FIXED, n=41, drive=drive, observe=observe)
    blocks = np.array(latched[:40]).reshape(10, 4, len(POSES))  # samples 0-3, 4-7, ...
    np.testing.assert_array_equal(blocks, np.repeat(blocks[:, :1], 4, axis=1))
    assert not np.allclose(blocks[0], blocks[1])  # and it does read new commands


def test_lagged_loop_moves_less_in_its_first_second():
    # a lag of 0.5 s on v: from rest the vehicle covers at most s(1) = 1 - 0.5 (1 - e^{-2}) m
    # per m/s of command, so less than the kinematic loop under the same commands
    drive = Drive(tau=0.5)
    lagged = _run(zoh_seeker(FIXED, drive=drive), FIXED, n=40, drive=drive)
    plain = _run(zoh_seeker(FIXED), FIXED, n=40)
    moved = np.hypot(*(lagged.plant_final[:, :2] - POSES[:, :2]).T)
    assert np.all(moved <= 1.0 - 0.5 * (1 - math.exp(-2.0)) + 1e-12)
    assert not np.allclose(lagged.plant_final, plain.plant_final)
