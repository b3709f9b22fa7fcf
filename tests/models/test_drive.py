"""Drive dynamics (models.drive): lag, acceleration bound and their combination, exactly."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from models.drive import KINEMATIC, REGULARISATION_TAU, Drive, drive_interval, drive_rates


def _chain(v0, command, drive, T, n):
    """The drive's velocity at t = T, 2T, ..., nT and the distance travelled."""
    v, ends, distance = v0, [], 0.0
    for _ in range(n):
        (v, _), (mean, _) = drive_interval(v, 0.0, command, 0.0, drive, T)
        distance += float(mean) * T
        ends.append(float(v))
    return np.array(ends), distance


def test_validation_names_the_parameter():
    with pytest.raises(ValueError, match=r"`tau` must be >= 0, got -0\.1"):
        Drive(tau=-0.1)
    with pytest.raises(ValueError, match="`angular_accel` must be > 0"):
        Drive(angular_accel=float("nan"))
    with pytest.raises(ValueError, match="`command_rate` must be > 0"):
        Drive(command_rate=0.0)
    assert KINEMATIC.is_kinematic and not Drive(tau=0.1).is_kinematic


@pytest.mark.parametrize("tau", [0.05, 0.2, 1.2])
def test_lag_is_the_analytic_step_response(tau):
    # v(t) = 1 - e^{-t/tau}; distance s(t) = t - tau (1 - e^{-t/tau}); to 1e-12
    T, n = 0.025, 200
    ends, distance = _chain(0.0, 1.0, Drive(tau=tau), T, n)
    t = T * np.arange(1, n + 1)
    np.testing.assert_allclose(ends, 1.0 - np.exp(-t / tau), atol=1e-12)
    t_end = n * T
    assert distance == pytest.approx(t_end - tau * (1.0 - math.exp(-t_end / tau)), abs=1e-12)


def test_rate_limit_is_the_hand_computed_ramp():
    # from 0.2 m/s to 1.0 m/s at 2 m/s^2: ramp for 0.4 s, then constant
    T, n = 0.025, 40
    ends, distance = _chain(0.2, 1.0, Drive(accel=2.0), T, n)
    t = T * np.arange(1, n + 1)
    np.testing.assert_allclose(ends, np.minimum(0.2 + 2.0 * t, 1.0), atol=1e-12)
    # area: ramp 0.4 s * (0.2 + 1.0)/2 = 0.24 m, then 0.6 s at 1 m/s
    assert distance == pytest.approx(0.24 + 0.6, abs=1e-12)
    # a ramp that reaches its command inside one interval: 0.5 -> 0.6 at 10 m/s^2 in 0.025 s
    (v, _), (mean, _) = drive_interval(0.5, 0.0, 0.6, 0.0, Drive(accel=10.0), 0.025)
    assert float(v) == pytest.approx(0.6, abs=1e-15)
    assert float(mean) == pytest.approx((0.01 * 0.55 + 0.015 * 0.6) / 0.025, abs=1e-14)


def test_lag_with_acceleration_bound_equals_an_ode_solver():
    # w' = clip((c - w)/tau, -a, a): ramp while |c - w| > a tau, then the exponential
    drive, T, c = Drive(tau=0.3, accel=1.5, angular_accel=4.0), 0.025, (0.8, -2.0)

    def rhs(t, w):
        return [
            np.clip((c[0] - w[0]) / 0.3, -1.5, 1.5),
            np.clip((c[1] - w[1]) / 0.3, -4.0, 4.0),
            w[0],
        ]

    ref = solve_ivp(rhs, (0.0, 2.0), [-0.4, 1.0, 0.0], rtol=1e-11, atol=1e-13, max_step=0.01)
    v, w, distance = -0.4, 1.0, 0.0
    for _ in range(80):
        (v, w), (mean, _) = drive_interval(v, w, *c, drive, T)
        distance += float(mean) * T
    np.testing.assert_allclose([float(v), float(w), distance], ref.y[:, -1], atol=1e-8)


def test_kinematic_drive_follows_the_command_and_broadcasts():
    v0, c = np.array([0.0, 0.5, -1.0]), np.array([1.0, -0.5, 0.25])
    (v, w), (mv, mw) = drive_interval(v0, v0, c, 2 * c, KINEMATIC, 0.025)
    np.testing.assert_array_equal(v, c)
    np.testing.assert_array_equal(w, 2 * c)
    np.testing.assert_array_equal(mv, c)
    np.testing.assert_array_equal(mw, 2 * c)
    # per-member time constants: 0 (none) beside a lag
    (v, _), _ = drive_interval(0.0, 0.0, 1.0, 0.0, Drive(tau=1.0), 0.5, tau=np.array([0.0, 0.5]))
    np.testing.assert_allclose(v, [1.0, 1.0 - math.exp(-1.0)], atol=1e-15)


def _integrate_rates(v0, w0, commands, drive, T):
    """``drive_rates`` under held commands, integrated with the travelled distance to ``T``."""

    def rhs(t, z):
        v_dot, w_dot = drive_rates(z[0], z[1], *commands, drive)
        return [float(v_dot), float(w_dot), z[0], z[1]]

    ref = solve_ivp(rhs, (0.0, T), [v0, w0, 0.0, 0.0], method="LSODA", rtol=1e-11, atol=1e-13)
    return ref.y[:2, -1], ref.y[2:, -1] / T  # end velocities, mean velocities


_speed = st.floats(-1.0, 1.0)
_turn = st.floats(-7.33, 7.33)


@settings(max_examples=30, deadline=None)
@given(
    start=st.tuples(_speed, _turn),
    commands=st.tuples(_speed, _turn),
    accel=st.tuples(st.floats(0.05, 5.0), st.floats(0.5, 30.0)),
    T=st.floats(0.01, 3.0),
)
def test_continuous_drive_is_the_exact_interval_solution_of_its_lag_and_near_the_pure_ramp(
    start, commands, accel, T
):
    # drive_rates of a pure rate limit is Drive(tau=tau_reg)'s ODE: under held commands the
    # exact interval solution of that lag to the solver's 1e-8, and within a tau_reg of the
    # pure rate limit's ramp (end and mean velocities; tau_reg = 1 ms: 3e-4 m/s at 0.3 m/s^2)
    pure = Drive(accel=accel[0], angular_accel=accel[1])
    ends, means = _integrate_rates(*start, commands, pure, T)
    lagged = Drive(tau=REGULARISATION_TAU, accel=accel[0], angular_accel=accel[1])
    exact_end, exact_mean = drive_interval(*start, *commands, lagged, T)
    np.testing.assert_allclose(ends, exact_end, atol=1e-8)
    np.testing.assert_allclose(means, exact_mean, atol=1e-8)
    ramp_end, ramp_mean = drive_interval(*start, *commands, pure, T)
    bound = np.array(accel) * REGULARISATION_TAU * (1 + 1e-9) + 1e-8
    assert np.all(np.abs(ends - np.array(ramp_end)) <= bound)
    assert np.all(np.abs(means - np.array(ramp_mean)) <= bound)


def test_continuous_drive_keeps_a_longer_lag_and_refuses_a_command_rate():
    # a lag above tau_reg is the drive's own: w' = clip((c - w)/tau, -a, a), by hand
    v_dot, w_dot = drive_rates(0.0, 1.0, 0.1, 0.0, Drive(tau=0.2, tau_omega=0.5, accel=2.0))
    assert (float(v_dot), float(w_dot)) == pytest.approx((0.5, -2.0), abs=1e-15)
    with pytest.raises(ValueError, match="command_rate=10 Hz is a sampled system"):
        drive_rates(0.0, 0.0, 1.0, 0.0, Drive(accel=0.3, command_rate=10.0))
    with pytest.raises(ValueError, match="`tau_reg` must be > 0"):
        drive_rates(0.0, 0.0, 1.0, 0.0, Drive(accel=0.3), tau_reg=0.0)
