"""Tests of models.source_seeking: sensors (Eq. 3-1.3, 3-1.6/7), controller (Eq. 3-1.4, 3-1.8),
the continuous and discrete high-pass filters (Fig. 3-2, Eq. 3-2.1) and the closed loop."""

import dataclasses
import importlib.util
import math
import sys
from pathlib import Path

import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.special import j1

from models.fields import QuadraticField
from models.source_seeking import (
    SourceSeekingParameters,
    closed_loop_state_labels,
    continuous_closed_loop_rhs,
    continuous_hpf,
    discrete_hpf_coefficients,
    discrete_hpf_step,
    es_inputs,
    initial_filter_state,
    measure,
    sensor_position,
)
from models.unicycle import ActuatorLag, saturate, unicycle_arc

# the reference implementations, in shared/bench beside the repository
BENCH = Path(__file__).resolve().parents[3] / "shared" / "bench"

# The benchmark's oscillating-sensor configuration (bench/README.md).
BENCH_PARAMS = SourceSeekingParameters(
    sensor="oscillating", omega=20.0, h=1.0, c=80.0, alpha=1.8, R=0.1, b=0.0, V_c=0.1
)
FIXED = SourceSeekingParameters(
    sensor="fixed", omega=0.5, h=1.0, c=80.0, alpha=1.8, R=0.1, b=0.5, V_c=0.005
)


def _load_bench():
    """Import bench/models.py and bench/zoh_numpy.py without clashing with our `models`."""
    if not (BENCH / "models.py").exists():
        pytest.skip(f"the reference folder {BENCH} is absent")
    modules = {}
    saved = sys.modules.get("models")
    try:
        for name, alias in (("models", "models"), ("zoh_numpy", "bench_zoh_numpy")):
            spec = importlib.util.spec_from_file_location(f"bench_{name}", BENCH / f"{name}.py")
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            sys.modules[alias] = module  # zoh_numpy does `import models as M`
            modules[name] = module
    finally:
        sys.modules["models"] = saved
        sys.modules.pop("bench_zoh_numpy", None)
    return modules["models"], modules["zoh_numpy"]


# ---------------------------------------------------------------- parameters


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"R": -0.1}, r"`R` must be >= 0, got -0.1"),
        ({"h": -1.0}, r"`h` must be > 0, got -1.0"),
        ({"h": 0.0}, r"`h` must be > 0, got 0.0"),
        ({"T": 0.0}, r"`T` must be > 0, got 0.0"),
        ({"T": -0.025}, r"`T` must be > 0, got -0.025"),
        ({"omega": 0.0}, r"`omega` must be > 0, got 0.0"),
        ({"omega": -20.0}, r"`omega` must be > 0, got -20.0"),
        ({"noise_std": -1.0}, r"`noise_std` must be >= 0"),
        ({"c": math.inf}, r"`c` must be finite"),
        ({"sensor": "rotating"}, r"`sensor` must be one of .*, got 'rotating'"),
        ({"discrete_filter_sign": "minus"}, r"`discrete_filter_sign` must be one of"),
    ],
)
def test_bad_parameters_raise_clear_errors(change, message):
    with pytest.raises(ValueError, match=message):
        dataclasses.replace(BENCH_PARAMS, **change)


def test_bad_parameter_types():
    with pytest.raises(TypeError, match=r"`alpha` must be a real number, got '1\.8' of type str"):
        dataclasses.replace(BENCH_PARAMS, alpha="1.8")
    with pytest.raises(TypeError, match="`field` must have value"):
        dataclasses.replace(BENCH_PARAMS, field=None)
    with pytest.raises(TypeError, match="`actuator_lag` must be an ActuatorLag"):
        dataclasses.replace(BENCH_PARAMS, actuator_lag=0.1)


def test_parameters_are_keyword_only_and_immutable():
    with pytest.raises(TypeError):
        SourceSeekingParameters("fixed", 0.5, 1.0, 80.0, 1.8, 0.1, 0.5, 0.005)
    with pytest.raises(dataclasses.FrozenInstanceError):
        FIXED.h = 2.0


# ---------------------------------------------------------------- sensor and controller


def test_sensor_positions():
    pose = np.array([1.0, 2.0, np.pi / 2])
    np.testing.assert_allclose(sensor_position(pose, 0.3, FIXED), [1.0, 2.1], atol=1e-15)
    t = math.pi / 2 / BENCH_PARAMS.omega  # sin(omega t) = 1: theta_s = alpha
    expected = [1.0 + 0.1 * math.cos(np.pi / 2 + 1.8), 2.0 + 0.1 * math.sin(np.pi / 2 + 1.8)]
    np.testing.assert_allclose(sensor_position(pose, t, BENCH_PARAMS), expected, atol=1e-15)
    assert sensor_position(np.zeros((7, 3)), 0.0, FIXED).shape == (7, 2)


def test_measure_is_field_at_sensor_and_noise_needs_generator():
    pose = np.array([[3.0, 3.0, -3 * np.pi / 4], [1.0, 0.0, 0.0]])
    np.testing.assert_allclose(
        measure(pose, 0.0, FIXED), [1 - 2 * (3 - 0.1 / 2**0.5) ** 2, 1 - 1.1**2], rtol=1e-14
    )
    noisy = dataclasses.replace(FIXED, noise_std=0.2)
    with pytest.raises(ValueError, match=r"pass rng=numpy\.random\.default_rng"):
        measure(pose, 0.0, noisy)
    draws = measure(np.zeros((20000, 3)), 0.0, noisy, np.random.default_rng(5))
    clean = measure(np.zeros(3), 0.0, FIXED)
    assert abs(np.std(draws) - 0.2) < 0.006  # 20000 draws: standard error 0.001
    assert abs(np.mean(draws) - clean) < 0.006
    same = measure(np.zeros((5, 3)), 0.0, noisy, np.random.default_rng(5))
    np.testing.assert_array_equal(same, draws[:5])


def test_es_inputs_eq_3_1_4_and_3_1_8():
    t, xi = 0.7, np.array([0.3, -0.2])
    v, om = es_inputs(xi, t, FIXED)
    np.testing.assert_allclose(v, 0.005 + 0.5 * xi, rtol=1e-15)
    np.testing.assert_allclose(
        om, 1.8 * 0.5 * math.cos(0.5 * t) + 80 * xi * math.sin(0.5 * t), rtol=1e-15
    )
    v, om = es_inputs(xi, t, BENCH_PARAMS)
    np.testing.assert_allclose(om, 80 * xi * math.sin(20 * t), rtol=1e-15)
    np.testing.assert_allclose(v, 0.1 + 0.0 * xi)


# ---------------------------------------------------------------- high-pass filters


@pytest.mark.parametrize(("h", "T"), [(1.0, 1 / 40), (5.0, 1 / 40), (0.5, 0.1), (2.0, 1e-3)])
def test_discrete_filter_equals_c2d_of_continuous(h, T):
    """Eq. 3-2.1 (c2d sign) == control.c2d(s/(s+h), T, 'zoh'), coefficients to 1e-12."""
    params = dataclasses.replace(FIXED, h=h, T=T)
    sysd = control.c2d(control.tf([1.0, 0.0], [1.0, h]), T, method="zoh")
    num, den = np.ravel(sysd.num[0][0]), np.ravel(sysd.den[0][0])
    num, den = num / den[0], den / den[0]
    ours_num, ours_den = discrete_hpf_coefficients(params)
    np.testing.assert_allclose(num, ours_num, rtol=0, atol=1e-12)
    np.testing.assert_allclose(den, ours_den, rtol=0, atol=1e-12)
    # the difference equation has the response of the transfer function (from rest:
    # y(-1) = 0, x(-1) = 0)
    x = np.random.default_rng(2).normal(size=200)
    y_ref = control.forced_response(sysd, T=np.arange(200) * T, U=x).outputs
    y = np.empty(200)
    for n in range(200):
        y[n] = discrete_hpf_step(y[n - 1] if n else 0.0, x[n], x[n - 1] if n else 0.0, params)
    np.testing.assert_allclose(y, y_ref, rtol=0, atol=1e-12)


def test_thesis_printed_sign_is_not_the_discretised_filter():
    """The printed -e^{-hT}: pole at -e^{-hT}, |pole| < 1 but gain far from |s/(s+h)|."""
    h, T = 1.0, 1 / 40
    exact = dataclasses.replace(FIXED, h=h, T=T)
    printed = dataclasses.replace(exact, discrete_filter_sign="thesis-printed")
    assert printed.filter_pole == -exact.filter_pole == -math.exp(-h * T)

    def gain(params, w):
        z = np.exp(1j * w * T)
        num, den = discrete_hpf_coefficients(params)
        return abs(np.polyval(num, z) / np.polyval(den, z))

    for w in (0.5 * h, h, 5 * h):
        continuous = w / math.hypot(w, h)
        assert gain(exact, w) == pytest.approx(continuous, rel=0.02)
        assert gain(printed, w) < 0.2 * continuous
    assert gain(printed, math.pi / T) == pytest.approx(2 / (1 - math.exp(-h * T)), rel=1e-9)
    assert discrete_hpf_step(1.0, 0.0, 0.0, printed) == -math.exp(-h * T)


def test_continuous_filter_state_form():
    xi, eta_dot = continuous_hpf(np.array([2.0, 1.0]), np.array([0.5, 1.5]), FIXED)
    np.testing.assert_array_equal(xi, [1.5, -0.5])
    np.testing.assert_array_equal(eta_dot, FIXED.h * xi)
    pose = np.array([3.0, 3.0, -3 * np.pi / 4])
    assert initial_filter_state(pose, FIXED) == measure(pose, 0.0, FIXED)


# ---------------------------------------------------------------- gradient estimation


@pytest.mark.parametrize("theta", np.linspace(-3, 3, 7))
def test_averaged_heading_rate_is_analytic_with_ideal_filter(theta):
    """Frozen pose, ideal DC removal, isotropic quadratic field: over one dither period

        mean(c xi sin wt) = c R J1(alpha) grad J . (-sin theta, cos theta)

    exactly (J is linear in the sensor offset up to a constant R^2 term), so the heading
    turns toward the gradient.  Trapezoid rule on a periodic integrand: error < 1e-12."""
    params = dataclasses.replace(BENCH_PARAMS, field=QuadraticField(source=(0.4, -0.3)))
    pose = np.array([2.0, 1.0, theta])
    t = np.arange(4096) * (2 * np.pi / params.omega / 4096)
    J = measure(np.broadcast_to(pose, (t.size, 3)), t, params)
    _, omega = es_inputs(J - J.mean(), t, params)
    grad = params.field.gradient(pose[0], pose[1])
    e_perp = np.array([-np.sin(theta), np.cos(theta)])
    expected = params.c * params.R * j1(params.alpha) * grad @ e_perp
    assert omega.mean() == pytest.approx(expected, rel=1e-12, abs=1e-12)
    assert np.sign(omega.mean()) == np.sign(np.sin(np.arctan2(grad[1], grad[0]) - theta))


@pytest.mark.parametrize("sensor", ["fixed", "oscillating"])
def test_averaged_heading_rate_with_continuous_filter(sensor):
    """Closed loop with v = 0 and a small gain c: the heading drifts at the averaged rate
    c R J1(alpha) Re(H(j omega)) grad J . e_perp, H(s) = s/(s+h).  Relative error < 1.5 %
    (the neglected terms are O(c) and O(transient e^{-h t}))."""
    omega, h, alpha, c = 10.0, 2.0, 0.5, 0.1
    params = SourceSeekingParameters(
        sensor=sensor, omega=omega, h=h, c=c, alpha=alpha, R=0.1, b=0.0, V_c=0.0
    )
    pose = np.array([2.0, 1.0, 0.0])
    z0 = np.append(pose, initial_filter_state(pose, params))
    period = 2 * np.pi / omega
    t1, t2 = 5 * period * 4, 5 * period * 8  # skip 4 time constants of the filter
    sol = solve_ivp(
        continuous_closed_loop_rhs,
        (0.0, t2),
        z0,
        args=(params,),
        rtol=1e-10,
        atol=1e-12,
        t_eval=[t1, t2],
    )
    th1, th2 = sol.y[2]
    rate = (th2 - th1) / (t2 - t1)
    theta_mean = 0.5 * (th1 + th2)
    grad = params.field.gradient(2.0, 1.0)
    e_perp = np.array([-np.sin(theta_mean), np.cos(theta_mean)])
    re_h = omega**2 / (omega**2 + h**2)
    expected = c * params.R * j1(alpha) * re_h * grad @ e_perp
    assert rate == pytest.approx(expected, rel=0.015)
    np.testing.assert_allclose(sol.y[:2, -1], [2.0, 1.0], atol=0)  # v = 0: no motion


# ---------------------------------------------------------------- closed loop


def test_continuous_rhs_equals_bench_rhs_b():
    bench, _ = _load_bench()
    rng = np.random.default_rng(7)
    z = np.column_stack(
        [rng.uniform(-6, 6, (40, 2)), rng.uniform(-4, 4, 40), rng.uniform(-40, 1, 40)]
    )
    t = rng.uniform(0, 300, 40)
    ours = np.array([continuous_closed_loop_rhs(ti, zi, BENCH_PARAMS) for ti, zi in zip(t, z)])
    ref = np.array([bench.rhs_B(ti, zi) for ti, zi in zip(t, z)])
    np.testing.assert_allclose(ours, ref, rtol=1e-12, atol=1e-12)
    # batched over a leading axis at one time
    batched = continuous_closed_loop_rhs(t[0], z, BENCH_PARAMS)
    np.testing.assert_allclose(batched, [bench.rhs_B(t[0], zi) for zi in z], rtol=1e-12, atol=1e-12)
    assert initial_filter_state([6.0, 6.0, bench.TH0], BENCH_PARAMS) == pytest.approx(
        bench.eta0(), rel=1e-15
    )


def test_zoh_loop_of_model_functions_equals_bench():
    """measure -> Eq. 3-2.1 -> Eq. 3-1.4/3-1.8 -> saturation -> exact arc, 40 Hz, vs the
    benchmark's lock-step NumPy loop over 20 s. The operations differ only in how sin(u)/u
    and cos/sin of the heading are evaluated (series, range reduction), each within a few
    ulp of the reference's, so the poses agree to 1e-12 (1.8e-15 measured: the loop is not
    yet chaotic this far from the source)."""
    _, zoh = _load_bench()
    x0, y0, th0 = zoh.make_init(16)
    n_steps = 800
    ref = np.column_stack(zoh.simulate(x0, y0, th0, nsteps=n_steps))
    pose = np.column_stack([x0, y0, th0])
    y = np.zeros(16)
    J_prev = measure(pose, 0.0, BENCH_PARAMS)
    for n in range(n_steps):
        t = n * BENCH_PARAMS.T
        J = measure(pose, t, BENCH_PARAMS)
        discrete_hpf_step(y, J, J_prev, BENCH_PARAMS, out=y)
        J_prev = J
        v, om = saturate(*es_inputs(y, t, BENCH_PARAMS), BENCH_PARAMS.limits)
        unicycle_arc(pose, v, om, BENCH_PARAMS.T, out=pose)
    np.testing.assert_allclose(pose, ref, rtol=0, atol=1e-12)


def test_rhs_with_actuator_lag_and_labels():
    lagged = dataclasses.replace(BENCH_PARAMS, actuator_lag=ActuatorLag(0.1))
    assert closed_loop_state_labels(BENCH_PARAMS) == ("x", "y", "theta", "eta")
    assert closed_loop_state_labels(lagged) == ("x", "y", "theta", "v_a", "omega_a", "eta")
    z = np.array([1.0, 1.0, 0.0, 0.2, 0.0, -1.0])
    rates = continuous_closed_loop_rhs(0.0, z, lagged)
    assert rates.shape == (6,)
    assert rates[0] == 0.2  # moves with the actual velocity, not the command
    assert rates[3] == pytest.approx((0.1 - 0.2) / 0.1)  # v_cmd = V_c (sin 0 = 0, b = 0)
    with pytest.raises(ValueError, match="noise_std must be 0"):
        continuous_closed_loop_rhs(0.0, z[:4], dataclasses.replace(BENCH_PARAMS, noise_std=0.1))


@pytest.mark.parametrize("sensor", ["fixed", "oscillating"])
def test_one_vehicle_in_floats_is_its_row_of_a_batch_to_the_bit(sensor):
    """The model functions run one vehicle's numbers as Python floats and a batch as
    arrays, with the same IEEE operations: each row of the batch is the single run."""
    params = dataclasses.replace(BENCH_PARAMS, sensor=sensor, b=0.5)
    rng = np.random.default_rng(11)
    z = np.column_stack(
        [rng.uniform(-6, 6, (50, 2)), rng.uniform(-20, 20, 50), rng.uniform(-40, 1, 50)]
    )
    z[:5, 3] = 3.0  # a large filter output: both inputs saturate
    t = 123.456
    batched = continuous_closed_loop_rhs(t, z, params)
    for row, zi in zip(batched, z):
        np.testing.assert_array_equal(continuous_closed_loop_rhs(t, zi, params), row)
    J = measure(z[:, :3], t, params)
    v, omega = saturate(*es_inputs(J, t, params), params.limits)
    for k, zi in enumerate(z):
        Jk = measure(zi[:3], t, params)
        assert isinstance(Jk, float) and Jk == J[k]
        assert saturate(*es_inputs(Jk, t, params), params.limits) == (v[k], omega[k])
