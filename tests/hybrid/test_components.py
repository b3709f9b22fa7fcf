"""Components: holds, samplers, LTI blocks from python-control, saturation, moving average,
rate conversion."""

import control
import numpy as np
import pytest

from hybrid import (
    HybridSubsystem,
    gain,
    interconnect,
    lti,
    moving_average,
    periodic_sampler,
    saturation,
    simulate,
    zero_order_hold,
)

TIGHT = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-14}
RAMP = lambda t: np.array([t])  # noqa: E731


def test_zoh_holds_the_input_sampled_at_each_period():
    loop = interconnect([zero_order_hold(0.1)], inputs={"zoh.u": RAMP})
    arc = simulate(loop, loop.initial_state(), (0.0, 0.55), 100)
    held = loop.signal(arc, "zoh.y")[:, 0]
    # the k-th sample (jump j = k + 1) is at t = 0.1 k and takes the ramp's value there;
    # every point until the next sample holds it (before the first, the hold is 0)
    np.testing.assert_allclose(arc.jump_times, 0.1 * np.arange(6), rtol=0, atol=1e-12)
    sampled = arc.j >= 1
    np.testing.assert_allclose(held[sampled], 0.1 * (arc.j[sampled] - 1), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(held[~sampled], 0.0)


def test_sample_instants_do_not_drift():
    # 400 samples at 100 Hz: the k-th is at k T to the event tolerance, for every k
    loop = interconnect([zero_order_hold(0.01)], inputs={"zoh.u": [0.0]})
    arc = simulate(loop, loop.initial_state(), (0.0, 3.995), 1000)
    np.testing.assert_allclose(arc.jump_times, 0.01 * np.arange(400), rtol=0, atol=5e-12)


def test_first_sample_offsets_the_schedule():
    loop = interconnect([zero_order_hold(0.1, first_sample=0.03)], inputs={"zoh.u": [0.0]})
    arc = simulate(loop, loop.initial_state(), (0.0, 0.35), 100)
    np.testing.assert_allclose(arc.jump_times, [0.03, 0.13, 0.23, 0.33], atol=1e-12)


def test_rate_conversion_100hz_sensor_into_40hz_controller():
    # the 40 Hz hold samples a microsecond after the sensor, so it always reads the
    # fresh 100 Hz sample: at t = 0.025 m it holds the ramp sampled at floor(2.5 m) / 100
    sensor = zero_order_hold(0.01, name="sensor", output="measured")
    controller = zero_order_hold(
        0.025, name="controller", input="measured", output="command", first_sample=1e-6
    )
    loop = interconnect([sensor, controller], inputs={"sensor.u": RAMP})
    # t_end just past the 20th sample, which a horizon of exactly 0.2 would leave to rounding
    arc = simulate(loop, loop.initial_state(), (0.0, 0.2 + 1e-9), 1000)
    arcs = loop.split(arc)
    assert arcs["sensor"].n_jumps == 21 and arcs["controller"].n_jumps == 8
    after = arcs["controller"].jump_indices + 1
    m = np.arange(8)
    np.testing.assert_allclose(arc.t[after], 0.025 * m + 1e-6, atol=1e-12)
    np.testing.assert_allclose(
        loop.signal(arc, "controller.command")[after, 0], np.floor(2.5 * m) / 100, atol=1e-12
    )


def test_moving_average_of_a_step_and_of_a_ramp():
    avg = moving_average(4, 0.1)
    step = interconnect([avg], inputs={"average.u": [1.0]})
    arc = simulate(step, step.initial_state(), (0.0, 0.65), 100)
    after = step.split(arc)["average"].jump_indices + 1
    np.testing.assert_allclose(
        step.signal(arc, "average.y")[after, 0], [0.25, 0.5, 0.75, 1.0, 1.0, 1.0, 1.0]
    )
    ramp = interconnect([moving_average(3, 0.1, initial=0.0)], inputs={"average.u": RAMP})
    arc = simulate(ramp, ramp.initial_state(), (0.0, 0.55), 100)
    after = ramp.split(arc)["average"].jump_indices + 1
    # mean of the last three samples 0.1 k: 0.1 (k - 1) once the window is full
    np.testing.assert_allclose(
        ramp.signal(arc, "average.y")[after[2:], 0], 0.1 * (np.arange(2, 6) - 1), atol=1e-11
    )


def test_moving_average_of_a_vector_signal_averages_each_channel():
    avg = moving_average(2, 0.5, 2, initial=[4.0, -4.0])
    loop = interconnect([avg], inputs={"average.u": [2.0, 0.0]})
    arc = simulate(loop, loop.initial_state(), (0.0, 0.1), 10)
    np.testing.assert_allclose(loop.signal(arc, "average.y")[-1], [3.0, -2.0])


def test_saturation_clips_each_channel_and_is_feedthrough():
    sat = saturation(([-1.0, -7.33], [1.0, 7.33]), 2)
    assert sat.feedthrough and sat.n_states == 0
    out = sat.h(np.zeros(0), np.array([0.5, -9.0]), 0.0)
    np.testing.assert_array_equal(out, [0.5, -7.33])
    with pytest.raises(ValueError, match="lower <= upper"):
        saturation((1.0, -1.0))
    with pytest.raises(ValueError, match=r"`limits` must be \(lower, upper\)"):
        saturation(([0.0, 0.0, 0.0], 1.0), 2)


def test_saturated_integrator_reaches_the_limit_linearly():
    integrator = HybridSubsystem(
        lambda x, u: u, name="int", states=1, inputs="v", outputs="x", initial=[0.0]
    )
    loop = interconnect(
        [integrator, saturation((-0.5, 0.5), input="r", output="v")], inputs={"saturation.r": [3.0]}
    )
    arc = simulate(loop, loop.initial_state(), (0.0, 2.0), 0, **TIGHT)
    np.testing.assert_allclose(arc.x_final[0], 1.0, rtol=1e-12)


def test_discrete_lti_from_tf_matches_forced_response():
    sys_d = control.tf([0.2, 0.1], [1.0, -0.7], 0.05)  # a first-order filter at 20 Hz
    block = lti(sys_d, first_sample=0.0)
    u = lambda t: np.array([np.sin(3.0 * t)])  # noqa: E731
    loop = interconnect([block], inputs={"controller.u": u})
    arc = simulate(loop, loop.initial_state(), (0.0, 1.0), 1000)
    after = loop.split(arc)["controller"].jump_indices + 1
    t_k = 0.05 * np.arange(len(after))
    expected = control.forced_response(sys_d, T=t_k, U=np.sin(3.0 * t_k)).outputs
    np.testing.assert_allclose(loop.signal(arc, "controller.y")[after, 0], expected, atol=1e-12)


def test_lti_rejects_unspecified_dt_and_sampled_options_on_a_continuous_system():
    with pytest.raises(ValueError, match=r"`sys\.dt` is True \(discrete, period unspecified\)"):
        lti(control.ss([[0.5]], [[1.0]], [[1.0]], 0, True))
    with pytest.raises(TypeError, match="`sys` must be a python-control StateSpace or Transfer"):
        lti(np.eye(2))
    with pytest.raises(ValueError, match=r"apply to sampled systems \(dt > 0\); .* \(dt=0\)"):
        lti(control.ss([[-1.0]], [[1.0]], [[1.0]], 0), first_sample=0.01)


def test_continuous_lti_blocks():
    plant = lti(control.tf([1.0], [1.0, 1.0]), name="lag")
    assert plant.n_states == 1 and not plant.feedthrough
    direct = lti(control.ss([[-1.0]], [[1.0]], [[1.0]], [[2.0]]))
    assert direct.feedthrough
    loop = interconnect([direct], inputs={"plant.u": [1.0]})
    arc = simulate(loop, loop.initial_state({"plant": [0.0]}), (0.0, 1.5), 0, **TIGHT)
    np.testing.assert_allclose(
        loop.signal(arc, "plant.y")[-1, 0], 1 - np.exp(-1.5) + 2.0, rtol=1e-10
    )


def test_gain_and_sampler_validation():
    with pytest.raises(ValueError, match=r"`K` must be a number or a 2-D matrix"):
        gain(np.ones(3))
    with pytest.raises(ValueError, match=r"`period` must be > 0, got 0\.0"):
        zero_order_hold(0.0)
    with pytest.raises(ValueError, match=r"`first_sample` must be in \[0\.0, 0\.1\], got 0\.2"):
        zero_order_hold(0.1, first_sample=0.2)
    with pytest.raises(ValueError, match=r"`n` must be an integer >= 1"):
        zero_order_hold(0.1, 0)
    with pytest.raises(ValueError, match=r"`initial` of 'sampler' has 2 components"):
        periodic_sampler(0.1, lambda m, u: m, 1, inputs={}, outputs="y", initial=[0.0, 1.0])


# -- lti(): python-control's dt picks a continuous or a sampled block ----------------------
PLANT = control.ss([[0.0, 1.0], [-2.0, -0.5]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]])


def test_lti_of_a_continuous_system_is_a_continuous_block_matching_forced_response():
    block = lti(PLANT, initial=[0.5, 0.0])
    assert block.state_names == ("x0", "x1") and block.jump_set.is_nowhere
    loop = interconnect([block], inputs={"plant.u": [1.0]})
    arc = simulate(loop, loop.initial_state(), (0.0, 4.0), 0, dense_output=True, **TIGHT)
    t = np.linspace(0.0, 4.0, 41)
    # a constant input: forced_response's hold is exact, so both are the exact solution
    expected = control.forced_response(PLANT, T=t, U=np.ones_like(t), X0=[0.5, 0.0]).outputs
    got = np.array([arc.interpolate(s)[0] for s in t])
    np.testing.assert_allclose(got, expected, atol=1e-9)


def test_lti_of_a_sampled_system_matches_c2d_and_the_continuous_block_behind_a_hold():
    T = 0.05
    sampled = control.c2d(PLANT, T, "zoh")
    block = lti(sampled, name="discrete")
    assert block.state_names[0] == "tau" and not block.jump_set.is_nowhere
    u = lambda t: np.array([np.sin(3.0 * t)])  # noqa: E731
    discrete = interconnect([block], inputs={"discrete.u": u})
    arc_d = simulate(discrete, discrete.initial_state(), (0.0, 1.0), 1000, **TIGHT)
    after = discrete.split(arc_d)["discrete"].jump_indices + 1
    t_k = T * np.arange(len(after))
    expected = control.forced_response(sampled, T=t_k, U=np.sin(3.0 * t_k)).outputs
    np.testing.assert_allclose(discrete.signal(arc_d, "discrete.y")[after, 0], expected, atol=1e-12)
    # the continuous block behind a hold at the same instants: y(kT) is y[k] of c2d
    held = interconnect(
        [lti(PLANT), zero_order_hold(T, output="u")],
        {"plant.u": "zoh.u"},
        inputs={"zoh.u": u},
    )
    arc_c = simulate(held, held.initial_state(), (0.0, 1.0), 1000, **TIGHT)
    samples = held.split(arc_c)["zoh"].jump_indices
    y_c = held.signal(arc_c, "plant.y")[samples, 0]
    np.testing.assert_allclose(y_c, expected[: len(y_c)], atol=1e-10)
